"""benchmarks.timestep, the Python side's one statement of the time-step criterion, against the
engine: `mfmsph params.txt --dry-run` prints each limit's smallest value over the particles after
the first force computation; the same limits computed in Python from snapshot_000 (written from
that very state) must agree to round-off, limit by limit. The estimates built on the criterion
(the presets' cost, the stability sweep's floors) come within 1 % of the engine's first step."""

import json
import os
import shutil
import subprocess

import pytest

from analysis.snapshot import list_snapshots, read_snapshot
from benchmarks import presets, stability_plan, timestep
from benchmarks.launch import MPI_ENV
from benchmarks.runner import make_setup, prepare, run_params
from benchmarks.scenes import kh_jet

pytestmark = pytest.mark.skipif(shutil.which("mpicc") is None, reason="mpicc not found")


def mpirun(exe, params, *extra):
    """Run the engine on one rank; return its stdout (raises on failure)."""
    done = subprocess.run(["mpirun", "--oversubscribe", "--bind-to", "none", "-np", "1", exe, params, *extra],
                          capture_output=True, text=True, env=dict(os.environ, **MPI_ENV), timeout=300)
    assert done.returncode == 0, done.stderr[-2000:]
    return done.stdout


def dry_run(spec, exe=None):
    """Prepare the spec and return (executable, the dry run's JSON)."""
    exe, params = prepare(spec, exe)
    return exe, json.loads(mpirun(exe, params, "--dry-run"))


CASES = [("oscillating_droplet", "mfm", 16), ("kh_jet", "sph", 24)]
"""Scenes with all four limits: two phases, viscosity, surface tension (the jet moving)."""


@pytest.mark.parametrize("scene,method,N", CASES)
def test_python_limits_are_the_engines(tmp_path, scene, method, N):
    """Every limit of the dry run equals benchmarks.timestep's on the first snapshot's particles."""
    spec = make_setup(scene, method, N=N, dims=2, run_dir=str(tmp_path / "run"))
    exe, dry = dry_run(spec)
    one = 1.5 * dry["dt"]  # one step; snapshot_000 holds the state the first step was chosen from
    spec = spec.replace(tmax=one, set_params={"TimeBetSnapshot": one, "MaxSizeTimestep": one, "MinSizeTimestep": 0.0})
    prepare(spec, exe, write_ic=False)
    mpirun(exe, os.path.join(spec.run_dir, "params.txt"))
    snap = read_snapshot(list_snapshots(spec.output_dir)[0])
    assert snap["time"] == 0.0
    limits = timestep.particle_limits(run_params(spec), 2, snap["Masses"], snap["Density"], snap["Velocities"],
                                      snap["CompositionType"], snap["Acceleration"])
    assert set(limits) == set(timestep.LIMITS)
    for name in timestep.LIMITS:
        assert float(limits[name].min()) == pytest.approx(dry["dt_limits"][name], rel=1e-12), name
    assert timestep.smallest(limits, run_params(spec)["MaxSizeTimestep"]) == (pytest.approx(dry["dt"], rel=1e-12),
                                                                              dry["dt_limit"])


def test_estimates_come_within_a_percent_of_the_first_step(tmp_path):
    """The presets' estimate (reference densities, spacing L/N), the KH jet's acoustic step (its
    MinSizeTimestep scale) and the stability sweep's drop estimate (its MinSizeTimestep and wall
    cap) against the engine's first step; the jet's bound lies below it, as a bound should."""
    jet = make_setup("kh_jet", "sph", N=24, dims=2, run_dir=str(tmp_path / "jet"))
    _, dry = dry_run(jet)
    dt, which, _ = presets.time_step(jet)
    assert which == dry["dt_limit"] == "acoustic" and dt == pytest.approx(dry["dt"], rel=1e-2)
    assert 0.99 * dry["dt"] < kh_jet.acoustic_step(24, 2) <= dry["dt_limits"]["acoustic"]
    knobs = dict(stability_plan.QUICK_DROP_BASE)
    _, dry = dry_run(stability_plan.drop_setup("mfm", knobs, str(tmp_path / "drop")))
    assert stability_plan.drop_timestep_estimate(knobs) == pytest.approx(dry["dt"], rel=1e-2)


def test_capillary_coefficients_pair_the_phases_as_the_engine_reads_them():
    """One sigma for every pair, or one per pair (0-1, 0-2, 1-2); a phase without an interface has none."""
    c = timestep.capillary_coefficients([1000.0, 1.0, 500.0], [2.0, 0.0, 8.0])
    assert c[0] == pytest.approx(0.25 * (500.5 / (2 * 3.141592653589793 * 2.0)) ** 0.5)
    assert c[1] == pytest.approx(0.25 * (250.5 / (2 * 3.141592653589793 * 8.0)) ** 0.5)
    assert c[2] == c[1]  # its only interface is the 1-2 one
    assert timestep.capillary_coefficients([1.0], 1.0)[0] == float("inf")


@pytest.mark.parametrize("scene,N", [("dam_break", 72), ("poiseuille", 96), ("kh_jet", 96)])
def test_estimate_step_matches_the_full_ic(scene, N):
    """The cost estimate builds a small IC and scales its spacing to the full N: its first step is
    the criterion's on the full IC's own particles (N counts particles per box side for the KH jet,
    rows across the channel for poiseuille, particles across the column for the dam break: the
    estimate took the spacing as box / N, 3.6 times too coarse for the dam break, before)."""
    import numpy as np

    from benchmarks import timestep
    from benchmarks.presets import ESTIMATE_IC_N, time_step
    from benchmarks.runner import make_setup, run_params
    from benchmarks.scenes import scene_module

    setup = make_setup(scene, "mfm", N=N, run_dir="/tmp/estimate_check")
    assert N > ESTIMATE_IC_N  # the estimate scales a smaller IC
    dt, which, n = time_step(setup)
    full = scene_module(scene).make_ic(setup)
    params = run_params(setup)
    rho = np.asarray(params["PhaseReferenceDensity"], float)[full.phase]
    mass = rho * full.box_size**2 / full.n
    limits = timestep.particle_limits(params, 2, mass, rho, full.vel, full.phase)
    dt_full, which_full = timestep.smallest(limits, params["MaxSizeTimestep"])
    print(f"{scene} N = {N}: estimate {dt:.5g} ({which}, {n} particles), full IC {dt_full:.5g} ({full.n})")
    assert which == which_full and abs(dt / dt_full - 1.0) < 0.01
    assert abs(n / full.n - 1.0) < 0.1  # the walls' layers do not scale with N (measured 0.3 %, 7 %)
