"""The benchmark runner's pieces that need no binary: flags, parameters, builds, failures."""

import os

import pytest

from benchmarks.build import build_dir, config_text
from benchmarks.launch import run_logged
from benchmarks.params import params_text
from benchmarks.runner import make_setup, run_flags, run_params


def test_shear_wave_flags_and_params(tmp_path):
    """The shear wave asks for SPH/VISCOSITY in 2D and the brief's parameter values."""
    setup = make_setup("shear_wave", "sph", N=32, dims=2, run_dir=tmp_path)
    assert run_flags(setup) == ["HYDRO_SPH", "BOX_SPATIAL_DIMENSION=2", "BOX_PERIODIC",
                                "KERNEL_FUNCTION=7", "VISCOSITY"]
    params = run_params(setup)
    assert params["OutputDir"] == os.path.join(str(tmp_path), "output")
    assert params["InitCondFile"] == os.path.join(str(tmp_path), "ic.hdf5")
    text = params_text(params)
    lines = dict(line.split(None, 1) for line in text.splitlines())
    assert lines["PhaseDynamicViscosity"] == "0.01" and lines["PhaseReferenceDensity"] == "1.0"
    assert lines["TimeMax"] == "1.0" and lines["TimeBetSnapshot"] == "0.05"
    assert lines["PhaseSoundSpeed"] == "10.0" and lines["BackgroundPressure"] == "0.0"


def test_sound_wave_is_inviscid(tmp_path):
    """No VISCOSITY flag and no PhaseDynamicViscosity tag (the binary rejects unknown tags)."""
    setup = make_setup("sound_wave", "mfm", dims=3, run_dir=tmp_path)
    assert run_flags(setup)[0] == "HYDRO_MESHLESS_FINITE_MASS"
    assert "VISCOSITY" not in run_flags(setup)
    assert "PhaseDynamicViscosity" not in run_params(setup)
    assert setup.N == 64 and setup.tmax == 1.0


def test_params_lists_comma_separated():
    """Phase lists are written as comma-separated values."""
    assert params_text({"PhaseSoundSpeed": [30.0, 359.0]}) == "PhaseSoundSpeed 30.0,359.0\n"


def test_build_dir_is_content_keyed(tmp_path):
    """Equal Config.sh texts share one build folder; different texts do not."""
    a = config_text(["HYDRO_SPH", "BOX_PERIODIC"])
    assert a == "HYDRO_SPH\nBOX_PERIODIC\n"
    assert build_dir(a, str(tmp_path)) == build_dir(str(a), str(tmp_path))
    assert build_dir(a, str(tmp_path)) != build_dir(a + "VISCOSITY\n", str(tmp_path))
    assert len(os.path.basename(build_dir(a, str(tmp_path)))) == 40


def test_failed_command_raises_with_log_tail(tmp_path):
    """A failing command raises RuntimeError with its exit status and the log's last lines."""
    log = tmp_path / "run.log"
    with pytest.raises(RuntimeError, match=r"(?s)exit 3.*boom"):
        run_logged(["sh", "-c", "echo boom; exit 3"], str(log))
    assert log.read_text() == "boom\n"


def test_cut_short_run_resumes_to_the_same_state(tmp_path):
    """A run stopped part-way (here by TimeLimitCPU after its first step, as a session end or
    kill would; a limit of a third of the whole run's wall time could come after the end on a
    loaded machine) is resumed by run_scene(resume=True) from its restart files and ends bit for
    bit where the uninterrupted run ends."""
    import json
    import re

    import numpy as np

    from analysis.snapshot import read_snapshot
    from benchmarks.launch import mpirun_command
    from benchmarks.runner import prepare, run_scene

    whole = make_setup("shear_wave", "sph", N=24, dims=2, tmax=0.05, run_dir=tmp_path / "whole")
    run_scene(whole)
    cut = make_setup("shear_wave", "sph", N=24, dims=2, tmax=0.05, run_dir=tmp_path / "cut", restart_every=1e-6)
    exe, params = prepare(cut)
    text = open(params).read()
    limited, n = re.subn(r"(?m)^TimeLimitCPU\s+0$", "TimeLimitCPU 1e-6", text)
    assert n == 1
    open(params, "w").write(limited)
    run_logged(mpirun_command(exe, params, 1), str(tmp_path / "cut" / "run.log"), cwd=str(tmp_path / "cut"))
    status = json.loads((tmp_path / "cut" / "output" / "run_summary.json").read_text())["status"]
    assert status != "ok" and "restart" in status
    open(params, "w").write(text)
    metrics = run_scene(cut, resume=True)
    assert "resumed" in (tmp_path / "cut" / "run.log").read_text()
    a = read_snapshot(sorted((tmp_path / "whole" / "output").glob("snapshot_*.hdf5"))[-1])
    b = read_snapshot(sorted((tmp_path / "cut" / "output").glob("snapshot_*.hdf5"))[-1])
    for key in ("Coordinates", "Velocities"):  # read_snapshot sorts by ParticleIDs
        assert np.array_equal(a[key], b[key]), key
    assert metrics["decay_rate_rel_error"] == json.loads((tmp_path / "whole" / "metrics.json").read_text())[
        "decay_rate_rel_error"]
    # a finished run whose analysis never ran (its driver was stopped) is analysed, not rerun
    log = (tmp_path / "cut" / "run.log").read_text()
    (tmp_path / "cut" / "metrics.json").unlink()
    again = run_scene(cut, resume=True)
    assert (tmp_path / "cut" / "run.log").read_text() == log
    assert again["decay_rate_rel_error"] == metrics["decay_rate_rel_error"]


def test_two_rank_launch_turns_single_copy_off_and_runs(tmp_path):
    """mpirun_command gives runs of several ranks Open MPI's shared-memory transport without its
    single-copy path (benchmarks.launch.SINGLE_COPY_OFF), one rank none; the 2-rank run it starts
    completes, its log without an MCA complaint, and ends where the one-rank run ends (to the
    round-off of the reordered sums)."""
    import numpy as np

    from analysis.snapshot import read_snapshot
    from benchmarks.launch import SINGLE_COPY_OFF, mpirun_command
    from benchmarks.runner import prepare

    assert "btl_vader_single_copy_mechanism" not in mpirun_command("exe", "p", 1)
    ends = {}
    for nranks in (1, 2):
        setup = make_setup("shear_wave", "sph", N=24, dims=2, tmax=0.02, run_dir=tmp_path / f"np{nranks}")
        exe, params = prepare(setup)
        cmd = mpirun_command(exe, params, nranks)
        assert (" ".join(SINGLE_COPY_OFF) in " ".join(cmd)) == (nranks > 1)
        log = tmp_path / f"np{nranks}" / "run.log"
        run_logged(cmd, str(log), cwd=str(tmp_path / f"np{nranks}"))
        text = log.read_text().lower()
        assert "mca" not in text and "invalid value" not in text, text  # Open MPI's complaints
        ends[nranks] = read_snapshot(sorted((tmp_path / f"np{nranks}" / "output").glob("snapshot_*.hdf5"))[-1])
    assert np.abs(ends[2]["Velocities"] - ends[1]["Velocities"]).max() < 1e-10 * np.abs(ends[1]["Velocities"]).max()
