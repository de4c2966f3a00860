"""The Python tools refuse a run folder that holds an earlier run unless told --reuse or --force
(issue 17): `benchmarks run --out DIR` used to delete DIR/output and overwrite DIR/params.txt."""

import socket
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


def test_reuse_never_replaces_a_run_of_other_parameters(tmp_path):
    """--reuse keeps runs: a run folder holding a run cut short (restart files) whose parameters
    differ from this invocation's is refused with the differing tags named, its restart files,
    snapshots and parameters untouched (it used to be wiped and started afresh)."""
    run_dir = tmp_path / "run"
    proc = run_tool("run", "shear_wave", "--method", "sph", "--N", "8", "--tmax", "0.01", "--out", str(run_dir))
    assert proc.returncode == 0, proc.stderr
    (run_dir / "params.done").unlink()  # as if cut short: restart files and params.started stay
    restart = run_dir / "output" / "restartfiles" / "restart.0"
    restart.parent.mkdir(exist_ok=True)
    restart.write_bytes(b"a long run's restart file")
    before = {p: p.read_bytes() for p in run_dir.rglob("*") if p.is_file()}
    proc = run_tool("run", "shear_wave", "--method", "sph", "--N", "8", "--tmax", "0.02", "--out", str(run_dir),
                    "--reuse")
    assert proc.returncode == 1
    assert "other parameters" in proc.stderr and "TimeMax: 0.01 -> 0.02" in proc.stderr and "--force" in proc.stderr
    assert {p: p.read_bytes() for p in run_dir.rglob("*") if p.is_file()} == before


def test_same_run_through_another_path_is_the_same_run(tmp_path):
    """The parameter files of one run written through two paths of the same folder (a symbolic
    link) are the same run; a changed value or a different folder is not."""
    from benchmarks.params import params_differences, same_params

    real = tmp_path / "main" / "runs"
    real.mkdir(parents=True)
    link = tmp_path / "link"
    link.symlink_to(real)
    a = f"InitCondFile {real}/ic.hdf5\nOutputDir    {real}/output\nTimeMax 0.002\n"
    b = f"InitCondFile {link}/ic.hdf5\nOutputDir {link}/output\nTimeMax      0.002\n"
    assert same_params(a, b) and params_differences(a, b) == []
    assert not same_params(a, b.replace("0.002", "0.003"))
    other = f"InitCondFile {tmp_path}/ic.hdf5\nOutputDir {real}/output\nTimeMax 0.002\n"
    assert params_differences(a, other) == [f"InitCondFile: {real}/ic.hdf5 -> {tmp_path}/ic.hdf5"]
    assert not same_params(None, a)


def test_reuse_reruns_the_same_run_that_left_no_restart(tmp_path):
    """--reuse with the parameters a folder's run started with, which left neither a finished run
    nor restart files (it failed or was killed early), runs it again instead of refusing it."""
    run_dir = tmp_path / "run"
    args = ("run", "shear_wave", "--method", "sph", "--N", "8", "--tmax", "0.01", "--out", str(run_dir))
    assert run_tool(*args).returncode == 0
    (run_dir / "params.done").unlink()  # as if it had failed early: no params.done, summary or restart files
    (run_dir / "output" / "run_summary.json").unlink()
    proc = run_tool(*args, "--reuse")
    assert proc.returncode == 0, proc.stderr
    assert "finished earlier" not in proc.stdout
    assert (run_dir / "params.done").read_text() == (run_dir / "params.started").read_text()


def test_reuse_keeps_a_run_whose_runner_stopped_after_the_engine_finished(tmp_path):
    """The engine finished (its summary says ok) but the command that ran it was stopped before it
    recorded params.done: --reuse takes the run as finished and analyses it, its snapshots untouched,
    instead of starting it again from t = 0."""
    run_dir = tmp_path / "run"
    args = ("run", "shear_wave", "--method", "sph", "--N", "8", "--tmax", "0.01", "--out", str(run_dir))
    assert run_tool(*args).returncode == 0
    (run_dir / "params.done").unlink()
    snapshots = {p: p.read_bytes() for p in (run_dir / "output").glob("snapshot_*.hdf5")}
    proc = run_tool(*args, "--reuse")
    assert proc.returncode == 0, proc.stderr
    assert "finished earlier" in proc.stdout
    assert snapshots and {p: p.read_bytes() for p in (run_dir / "output").glob("snapshot_*.hdf5")} == snapshots
    assert (run_dir / "params.done").read_text() == (run_dir / "params.started").read_text()


def test_a_run_folder_in_use_is_not_run_twice(tmp_path):
    """A run folder whose running.lock names a live process (another command running that run, as two
    `compare --reuse` on one work folder would) is refused, naming the process, with nothing in it
    touched; a lock whose process is gone is stale: the run goes ahead and leaves no lock behind."""
    holder = subprocess.Popen(["sleep", "60"])
    try:
        lock = tmp_path / "running.lock"
        lock.write_text(f"{holder.pid} {socket.gethostname()} 2026-12-24 20:00:00\n")
        proc = run_tool("run", "shear_wave", "--method", "sph", "--N", "8", "--tmax", "0.01", "--out", str(tmp_path),
                        "--reuse")
        assert proc.returncode == 1
        assert "is in use" in proc.stderr and f"process {holder.pid}" in proc.stderr, proc.stderr
        assert sorted(p.name for p in tmp_path.iterdir()) == ["running.lock"]
        assert lock.read_text().startswith(str(holder.pid))
    finally:
        holder.kill()
        holder.wait()
    proc = run_tool("run", "shear_wave", "--method", "sph", "--N", "8", "--tmax", "0.01", "--out", str(tmp_path),
                    "--reuse")
    assert proc.returncode == 0, proc.stderr
    assert not lock.exists() and (tmp_path / "output" / "run_summary.json").exists()
