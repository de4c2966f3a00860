"""The Python tools refuse a run folder that holds an earlier run unless told --reuse or --force
(issue 17): `benchmarks run --out DIR` used to delete DIR/output and overwrite DIR/params.txt."""

import subprocess
import sys

from tests.cbuild import REPO


def run_tool(*args):
    return subprocess.run([sys.executable, "-m", "benchmarks", *args], cwd=REPO, capture_output=True, text=True,
                          timeout=120)


def test_run_refuses_an_earlier_run_folder(tmp_path):
    (tmp_path / "output").mkdir()
    (tmp_path / "output" / "snapshot_000.hdf5").write_text("an earlier run's snapshot")
    (tmp_path / "params.txt").write_text("an earlier run's parameters")
    proc = run_tool("run", "shear_wave", "--method", "sph", "--N", "8", "--out", str(tmp_path))
    assert proc.returncode == 1
    assert "holds an earlier run" in proc.stderr and "--force" in proc.stderr and "--reuse" in proc.stderr
    assert (tmp_path / "output" / "snapshot_000.hdf5").read_text() == "an earlier run's snapshot"
    assert (tmp_path / "params.txt").read_text() == "an earlier run's parameters"


def test_compare_refuses_earlier_runs_in_its_work_folder(tmp_path):
    held = tmp_path / "work" / "shear_wave_2d" / "sph_N8" / "output"
    held.mkdir(parents=True)
    (held / "snapshot_000.hdf5").write_text("earlier")
    proc = run_tool("compare", "shear_wave", "--methods", "sph", "--N", "8", "--out", str(tmp_path / "report"),
                    "--work", str(tmp_path / "work"), "--no-estimate")
    assert proc.returncode == 1 and "--force" in proc.stderr and "--reuse" in proc.stderr, proc.stderr
    assert (held / "snapshot_000.hdf5").read_text() == "earlier"
