"""Restarts: a run stopped by SIGTERM, by TimeLimitCPU, or killed outright after a
periodic restart file, and then resumed with `mfmsph params.txt 1`, ends bit for bit
where the uninterrupted run ends, at the same rank count."""

import os
import signal
import subprocess
import time

import json

import numpy as np
import pytest

from tests.cbuild import mpirun
from tests.engine_run import binary, read_sorted, run_case, set_param
from tests.test_engine_ranks import PHASES, disordered_flow

TMAX = 0.06  # about 100 steps of the disordered two-phase flow


def setup_case(tmp, nranks, **extra):
    pos, vel, mass, phase, H = disordered_flow(n_side=40)
    return run_case(tmp, "sph2d", pos, vel, mass, phase, H, nranks=nranks, tmax=TMAX, dt_snap=0.02,
                    phases=PHASES, BackgroundPressure=10.0, **extra)


def final_state(out):
    snaps = sorted(out.glob("snapshot_0*.hdf5"))
    return snaps, read_sorted(snaps[-1])


def assert_same(a, b):
    for key in a:
        assert np.array_equal(a[key], b[key]), key


def resume(tmp, nranks):
    """Resume until the run is done, as a chain of jobs would (a time limit stops each part)."""
    for _ in range(200):
        proc = mpirun(nranks, binary("sph2d"), tmp / "params.txt", 1, timeout=600)
        assert proc.returncode == 0, proc.stderr + proc.stdout
        assert "resumed" in proc.stdout
        if "stopped at step" not in proc.stdout:
            return proc
    raise AssertionError("the run never finished")


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("ref")
    proc, out = setup_case(tmp, 2)
    assert proc.returncode == 0, proc.stderr
    return final_state(out)


@pytest.fixture(scope="module")
def time_limit(reference, tmp_path_factory):
    """A third of what the whole reference run took here, so that the limit stops it part-way
    on a fast machine and on a loaded one alike."""
    out = reference[0][0].parent
    wall = json.loads((out / "run_summary.json").read_text())["wall_seconds"]
    return max(0.02, wall / 3.0)


def test_time_limit_then_resume_is_bitwise(tmp_path, reference, time_limit):
    # a limit a quarter as long again where the run ended first (the reference slowed by a load
    # that this run did not meet)
    for attempt in range(4):
        tmp = tmp_path / f"limit{attempt}"
        proc, out = setup_case(tmp, 2, TimeLimitCPU=max(1e-3, time_limit / 4**attempt))
        assert proc.returncode == 0, proc.stderr
        if "stopped at step" in proc.stdout:
            break
    assert "stopped at step" in proc.stdout and "TimeLimitCPU" in proc.stdout
    assert (out / "restartfiles" / "restart.0").exists() and (out / "restartfiles" / "restart.1").exists()
    first = json.loads((out / "run_summary.json").read_text())
    resume(tmp, 2)
    snaps, state = final_state(out)
    assert [s.name for s in snaps] == [s.name for s in reference[0]]
    assert_same(reference[1], state)
    # the summary's cost is the whole run's, over all its parts, not the last part's
    whole = json.loads((out / "run_summary.json").read_text())
    assert whole["status"] == "ok" and whole["part_from_step"] >= first["steps"] > first["part_from_step"] == 0
    for cost in ("cpu_seconds", "wall_seconds"):
        assert first[cost] == first["part_" + cost]
        # the first part's summary also counts the writing of its restart files, which those files
        # cannot carry (their cost so far is taken just before): allow that a quarter of the part (5 %
        # failed once at a load of 4.5, a write of a few ms stretched to ~25 ms); a whole run that
        # left out the first part still fails
        assert whole[cost] >= 0.75 * first[cost] + whole["part_" + cost]
        assert whole[cost] > whole["part_" + cost]
    phases = lambda summary: sum(summary["phase_seconds"].values())  # noqa: E731
    assert phases(first) < phases(whole) <= whole["wall_seconds"]
    cons = np.loadtxt(out / "conservation.txt")
    assert np.array_equal(cons[:, 0], np.arange(len(cons)))  # one row per step, none twice


SIGTERM_TMAX = 3.0
"""End of the SIGTERM test's run: ~5000 steps, several seconds on 2 ranks, so that the signal (sent once
the log, flushed every 0.5 s, shows 30 steps) lands well before the end (to 1.0 the run had become fast
enough, after the batched force's row gathers, to end first in fresh-clone CI runs)."""


def test_sigterm_then_resume_is_bitwise(tmp_path):
    ref_proc, ref_out = setup_case(tmp_path / "ref", 2, TimeMax=SIGTERM_TMAX)
    assert ref_proc.returncode == 0
    # the same case again, in the background, interrupted once it is under way
    setup_case(tmp_path / "run", 2, TimeMax=1e-9)  # writes ic.hdf5 and params.txt
    par = tmp_path / "run" / "params.txt"
    set_param(par, "TimeMax", SIGTERM_TMAX)
    out = tmp_path / "run" / "out"
    for f in out.glob("*.*"):
        f.unlink()
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    p = subprocess.Popen(["mpirun", "--oversubscribe", "-np", "2", str(binary("sph2d")), str(par)], env=env,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    log = out / "conservation.txt"
    deadline = time.time() + 60
    while time.time() < deadline and (not log.exists() or len(log.read_text().splitlines()) < 30):
        time.sleep(0.05)
    p.send_signal(signal.SIGTERM)
    stdout, stderr = p.communicate(timeout=120)
    if "stopped at step" not in stdout:
        pytest.skip("the run ended before the signal arrived on this machine")
    # mpirun itself exits non-zero once signalled; the ranks stopped cleanly
    assert '"status": "interrupted (restart written)"' in (out / "run_summary.json").read_text()
    assert (out / "restartfiles" / "restart.1").exists()
    resume(tmp_path / "run", 2)
    assert_same(final_state(ref_out)[1], final_state(out)[1])


def test_resume_cuts_the_domains_on_the_measured_work(tmp_path):
    """The decomposition weighs each particle by its work in the last density pass (its pairs), and
    the restart files carry those weights: here the particles of the quadrant x, y < 0.5 have 1.5
    times the smoothing length (2.25 times the pairs; a quadrant, so that a cut along either axis
    splits the work unevenly), so a resumed run that balanced particle counts instead
    would cut the domains elsewhere at its first step and sum in another order (a SIGTERM test
    failed so about one stop in twelve on the even flow, where the two measures rarely disagree).
    The first part writes a restart file after every step and ends at a snapshot time, t = 0.04;
    the resumed part redoes the last step and goes on to 0.06, ending bit for bit where one
    uninterrupted run ends."""
    pos, vel, mass, phase, H = disordered_flow(n_side=40)
    H = np.where((pos[:, 0] < 0.5) & (pos[:, 1] < 0.5), 1.5 * H, H)
    kw = dict(nranks=2, dt_snap=0.02, phases=PHASES, BackgroundPressure=10.0)
    proc, ref_out = run_case(tmp_path / "ref", "sph2d", pos, vel, mass, phase, H, tmax=TMAX, **kw)
    assert proc.returncode == 0, proc.stderr
    proc, out = run_case(tmp_path / "run", "sph2d", pos, vel, mass, phase, H, tmax=0.04,
                         CpuTimeBetRestartFile=1e-9, **kw)
    assert proc.returncode == 0, proc.stderr
    set_param(tmp_path / "run" / "params.txt", "TimeMax", TMAX)
    summary = json.loads((ref_out / "run_summary.json").read_text())
    assert summary["decompositions"] > 1 and summary["work_imbalance"]["max"] > 1.02  # the work is uneven
    resume(tmp_path / "run", 2)
    assert_same(final_state(ref_out)[1], final_state(out)[1])


def test_kill_after_periodic_restart_then_resume_is_bitwise(tmp_path, reference):
    # restart files a sixth of the reference run's wall time apart, so that some are written before
    # the end on any machine (a fixed 0.05 s was longer than the whole run on a Zen 5 VM)
    out = reference[0][0].parent
    interval = max(0.002, json.loads((out / "run_summary.json").read_text())["wall_seconds"] / 6.0)
    proc, out = setup_case(tmp_path, 2, CpuTimeBetRestartFile=interval)
    assert proc.returncode == 0
    assert (out / "restartfiles" / "restart.0").exists(), f"no restart file {interval:.3g} s into the run"
    # as if the run had died after its last restart file: resuming redoes the rest
    resume(tmp_path, 2)
    assert_same(reference[1], final_state(out)[1])
    cons = np.loadtxt(out / "conservation.txt")
    assert np.array_equal(cons[:, 0], np.arange(len(cons)))


EARLY_STOP = 1e-6
"""TimeLimitCPU that stops a run after its first step whatever the machine's speed (tests that
need restart files but not a resume part-way, so they cannot miss them on a loaded machine)."""


def test_restart_needs_same_rank_count(tmp_path):
    proc, out = setup_case(tmp_path, 2, TimeLimitCPU=EARLY_STOP)
    assert proc.returncode == 0 and (out / "restartfiles" / "restart.1").exists()
    proc = mpirun(3, binary("sph2d"), tmp_path / "params.txt", 1, timeout=600)
    assert proc.returncode == 1
    assert "restart" in proc.stderr


def test_restart_of_another_format_is_refused(tmp_path):
    """A restart file of an older layout (its magic's format digit differs) is refused
    naming both formats, instead of being read into the wrong fields."""
    proc, out = setup_case(tmp_path, 2, TimeLimitCPU=EARLY_STOP)
    assert proc.returncode == 0
    for rank in (0, 1):
        path = out / "restartfiles" / f"restart.{rank}"
        data = bytearray(path.read_bytes())
        assert data[:15] == b"MFMSPH-RESTART-"
        data[15:16] = b"1"
        path.write_bytes(bytes(data))
    proc = mpirun(2, binary("sph2d"), tmp_path / "params.txt", 1, timeout=600)
    assert proc.returncode == 1
    assert "has format 1, this build reads format 6" in proc.stderr, proc.stderr
