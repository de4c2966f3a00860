"""`python -m benchmarks compare`: a tiny shear-wave comparison and a tiny kh_jet one, end to end."""

import json
import os

import pytest

from benchmarks.__main__ import main


@pytest.fixture(scope="module")
def shear_report(tmp_path_factory):
    """Run the tiny shear-wave comparison once (both methods, N = 12, a few steps)."""
    out = tmp_path_factory.mktemp("cmp_shear")
    rc = main(["compare", "shear_wave", "--methods", "mfm,sph", "--N", "12", "--tmax", "0.06",
               "--out", str(out), "--no-estimate"])
    return rc, out


def test_report_files_and_both_methods(shear_report):
    """report.md, report.html and comparison.json exist and hold both methods' runs and metrics."""
    rc, out = shear_report
    assert rc == 0
    md = (out / "report.md").read_text()
    page = (out / "report.html").read_text()
    for text in (md, page):
        assert "MFM N=12^2 h/dx=1.5" in text and "SPH N=12^2 h/dx=1.5" in text
        assert "decay_rate" in text and "updates per core-second" in text
        assert "HYDRO_MESHLESS_FINITE_MASS" in text and "HYDRO_SPH" in text
        assert "git revision" in text
    assert "data:image/png;base64," in page  # self-contained figures
    record = json.loads((out / "comparison.json").read_text())
    runs = record["blocks"][0]["runs"]
    assert [r["method"] for r in runs] == ["mfm", "sph"]
    assert all(r["status"] == "ok" and r["metrics"]["decay_rate"] > 0 for r in runs)


def test_both_methods_read_the_same_ic(shear_report):
    """Every run's InitCondFile is the one shared IC of its (N, h/dx)."""
    _, out = shear_report
    record = json.loads((out / "comparison.json").read_text())
    block = record["blocks"][0]
    assert len(block["ics"]) == 1
    ic = block["ics"][0]["path"]
    for run in block["runs"]:
        assert f"InitCondFile {ic}" in " ".join(run["params_text"].split())


def test_report_names_no_machine_paths(shear_report):
    """comparison.json, report.md, report.html and the kept run files name no absolute path: the
    repository's paths read relative to its root, the work folder's (here DIR/runs, the report
    lying outside the repository) relative to DIR."""
    from benchmarks.paths import absolute_paths

    _, out = shear_report
    kept = [p for p in out.rglob("*") if p.is_file() and p.suffix != ".png" and "runs" in p.relative_to(out).parts[1:2]
            or p.name in ("comparison.json", "report.md", "report.html")]
    assert any(p.name == "metrics.json" for p in kept) and any(p.name == "comparison.json" for p in kept)
    for path in kept:
        assert not absolute_paths(path.read_text()), path
    record = json.loads((out / "comparison.json").read_text())
    assert record["work_dir"] == "runs" and record["blocks"][0]["ics"][0]["path"].startswith("runs/")


def test_report_folder_holds_no_snapshots(shear_report):
    """The snapshots stay in the work folder; the report folder keeps small text files and PNGs."""
    _, out = shear_report
    report_files = []
    for root, dirs, files in os.walk(out):
        if os.path.basename(root) == "runs" and root == str(out / "runs"):
            dirs[:] = []  # the work folder (default out/runs outside benchmarks/results)
            continue
        report_files += files
    assert "metrics.json" in report_files and "params.txt" in report_files and "Config.sh" in report_files
    assert not [f for f in report_files if f.endswith(".hdf5")]


def test_rerender_from_comparison_json(shear_report):
    """python -m benchmarks.report DIR rewrites the same report from comparison.json."""
    from benchmarks import report

    _, out = shear_report
    before = (out / "report.md").read_text()
    assert report.main([str(out)]) == 0
    assert (out / "report.md").read_text() == before


def test_tiny_kh_jet_comparison(tmp_path):
    """kh_jet at N = 20 for a few steps, SPH at two h/dx: the scene's figures and tables come out."""
    rc = main(["compare", "kh_jet", "--N", "20", "--tmax", "3e-7", "--hdx", "mfm:1.5", "--hdx", "sph:1.5,2",
               "--out", str(tmp_path), "--no-estimate"])
    assert rc == 0
    record = json.loads((tmp_path / "comparison.json").read_text())
    block = record["blocks"][0]
    assert [(r["method"], r["hdx"]) for r in block["runs"]] == [("mfm", 1.5), ("sph", 1.5), ("sph", 2.0)]
    assert len(block["ics"]) == 2 and block["ics"][1]["same_as_first_but_h"] is True
    names = {os.path.basename(p) for _, p in block["figures"] if p}
    assert {"fig4_fluid_distribution.png", "fig5_velocity_y.png", "velocity_noise.png", "energy.png",
            "interface.png", "fragments.png"} <= names
    md = (tmp_path / "report.md").read_text()
    assert "Jet metrics at the end" in md and "gas u_y noise RMS" in md
    for run in block["runs"]:
        assert run["metrics"]["fragments_final"] == 1


def test_cut_short_comparison_run_resumes_bitwise(tmp_path):
    """With reuse, the runner resumes a run of the same parameters from its restart files
    (here cut short again and again by TimeLimitCPU, after every step: a limit of a quarter of the
    whole run's wall time could come after the end on a loaded machine) and ends where an
    uninterrupted run ends."""
    import numpy as np

    from analysis.snapshot import read_snapshot
    from benchmarks.build import build, config_text
    from benchmarks.compare_plan import Block, make_setup
    from benchmarks.runner import make_ic, run, run_flags
    from ics.gizmo_hdf5 import write_particles

    block = Block(scene="shear_wave", dims=2, tmax=0.05, runs=[("sph", 24, 1.5)])
    finals = {}
    ic = str(tmp_path / "ic.hdf5")
    for name in ("whole", "cut"):
        setup = make_setup(block, "sph", 24, 1.5, tmp_path / name, ic_file=ic)
        if name == "cut":
            setup = setup.replace(restart_every=1e-6, set_params={"TimeLimitCPU": 1e-6})
        else:
            setup = setup.replace(restart_every=0.0)
            write_particles(ic, make_ic(setup))
        exe = build(config_text(run_flags(setup)))
        outcome = run(setup, executable=exe, reuse=True, analyse=False)
        parts = 1
        while outcome.status != "ok":  # a part stopped by the time limit is cut short, restart written
            assert outcome.status == "timeout" and outcome.failure["kind"] == "stopped", outcome
            outcome = run(setup, executable=exe, reuse=True, analyse=False)
            assert outcome.resumed and outcome.command[-1] == "1"
            parts += 1
            assert parts < 100
        if name == "cut":
            assert parts > 1  # it really was cut short and resumed
        finals[name] = read_snapshot(sorted((tmp_path / name / "output").glob("snapshot_*.hdf5"))[-1])
    for key in ("Coordinates", "Velocities"):
        assert np.array_equal(finals["whole"][key], finals["cut"][key]), key


def test_resumed_runs_keep_the_binary_they_started_with(tmp_path):
    """With reuse, a block whose runs of a method are all finished or resumable uses the pinned
    binary again (a resumed run goes on with its own code, whose restart files the checkout's new
    code may not even read); one fresh run among them, or no pinned binary, builds anew."""
    from types import SimpleNamespace

    from benchmarks.compare_run import kept_binary

    exe = tmp_path / "bin" / "sph" / "mfmsph"
    specs = [SimpleNamespace(slug=f"sph_{k}", method="sph") for k in range(2)] + \
        [SimpleNamespace(slug="mfm_0", method="mfm")]
    states = {"sph_0": "finished", "sph_1": "resumable", "mfm_0": "fresh"}
    assert kept_binary(specs, states, "sph", str(exe)) == ""  # nothing pinned yet
    exe.parent.mkdir(parents=True)
    exe.write_text("#!/bin/sh\n")
    exe.chmod(0o755)
    assert "resuming with the binary its runs started with" in kept_binary(specs, states, "sph", str(exe))
    assert kept_binary(specs, dict(states, sph_1="finished"), "sph", str(exe)) == "reusing its binary"
    assert kept_binary(specs, dict(states, sph_0="fresh"), "sph", str(exe)) == ""
    assert kept_binary(specs, states, "mfm", str(exe)) == ""
