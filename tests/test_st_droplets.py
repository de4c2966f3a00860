"""Surface tension end to end: the square droplet and the oscillating drop at reduced resolution.

Each run builds the scene's binary (benchmarks.build) and runs it on one rank; the methods
whose hydro folder builds are tested (MFM is skipped while hydro/mfm/hydro_mfm.h is absent).
  - square droplet (N = 40): it rounds, and the Laplace jump sigma/R is met within 5 %;
  - without SURFACE_TENSION (a build without the flag, a parameter file without
    SurfaceTensionCoeff) the square stays a square and no jump builds up;
  - 1 and 2 ranks give the same drop (the ghosts carry the normals);
  - oscillating drop (N = 40, sigma = 4, density ratio 1000): the mode-2 period is within 5 %
    of Lamb's, for MFM and for SPH built with SPH_TRANSPORT_VELOCITY as the scene does
    (+0.8 %). Without the transport velocity, on the square lattice with p0 = 100, SPH is an
    elastic solid for the drop's sub-spacing deformations (T ~ 0.29 with no surface tension
    at all) and misses by -5.4 % (Adami's 2010 force) or more (the paper's (16): +23 % at
    sigma = 10, N = 60), so the test tells the forms apart.
"""

import os
import shutil

import numpy as np
import pytest

import benchmarks.scenes as scenes
from analysis.snapshot import list_snapshots, read_snapshot
from benchmarks.runner import execute, make_setup, prepare, run_scene
from tests.cbuild import REPO

pytestmark = pytest.mark.skipif(shutil.which("mpicc") is None,
                                reason="mpicc not found: cannot build the mfmsph binary")

DROPLET_SCENES = ("square_droplet", "oscillating_droplet")
METHODS = ["sph"] + (["mfm"] if os.path.exists(os.path.join(REPO, "hydro", "mfm", "hydro_mfm.h")) else [])
"""Methods to test: MFM once its hydro folder exists."""


@pytest.fixture(autouse=True)
def registered_scenes(monkeypatch):
    """Make sure the droplet scenes are in the registry (whether or not it lists them yet)."""
    missing = tuple(s for s in DROPLET_SCENES if s not in scenes.SCENES)
    if missing:
        monkeypatch.setattr(scenes, "SCENES", tuple(scenes.SCENES) + missing)


def droplet_setup(tmp, scene, method, N, tmax=None, nranks=1, surface_tension=True, **options):
    """A RunSpec of `scene` in folder tmp with the given options (sigma, ...)."""
    return make_setup(scene, method, N=N, dims=2, nranks=nranks, tmax=tmax, run_dir=str(tmp),
                      surface_tension=surface_tension, options=options)


@pytest.fixture(scope="module", params=METHODS)
def square_run(request, tmp_path_factory):
    """The square droplet at N = 40 to the scene's t = 3 (jump averaged over 0.4-3): (method, metrics)."""
    tmp = tmp_path_factory.mktemp(f"square_{request.param}")
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(scenes, "SCENES", tuple(scenes.SCENES) + tuple(s for s in DROPLET_SCENES
                                                                  if s not in scenes.SCENES))
        return request.param, run_scene(droplet_setup(tmp, "square_droplet", request.param, 40), timeout=600)


def test_square_rounds_with_the_laplace_jump(square_run):
    """The square becomes a circle and p_in - p_out is sigma/R within 5 %."""
    method, m = square_run
    assert m["n_particles"] == 1600
    assert m["radius_spread_initial"] > 0.08, m["radius_spread_initial"]  # a square: corners at sqrt(2) l/2
    assert m["radius_spread"] < 0.02, m["radius_spread"]
    assert abs(m["pressure_jump_rel_error"]) < 0.05, (method, m["pressure_jump"], m["pressure_jump_laplace"])
    assert m["pressure_jump_laplace"] == pytest.approx(1.0 / (0.6 / np.sqrt(np.pi)), rel=1e-12)
    assert m["max_spurious_speed"] < 0.2, m["max_spurious_speed"]


def test_square_stays_square_without_surface_tension(tmp_path):
    """Built without SURFACE_TENSION (and its tag), the square keeps its corners and no jump appears."""
    setup = droplet_setup(tmp_path, "square_droplet", "sph", 40, tmax=0.45, surface_tension=False)
    m = run_scene(setup, timeout=600)
    assert "SURFACE_TENSION" not in m["config_flags"]
    assert "SurfaceTensionCoeff" not in (tmp_path / "params.txt").read_text()
    assert m["radius_spread"] > 0.8 * m["radius_spread_initial"], (m["radius_spread"], m["radius_spread_initial"])
    assert abs(m["pressure_jump"]) < 0.1 * m["pressure_jump_laplace"], m["pressure_jump"]


def test_one_and_two_ranks_agree(tmp_path):
    """Twenty steps of the square droplet on 1 and 2 ranks end at the same positions (to round-off)."""
    ends = []
    for nranks in (1, 2):
        setup = droplet_setup(tmp_path / f"np{nranks}", "square_droplet", "sph", 40, tmax=0.02, nranks=nranks)
        executable, params_file = prepare(setup)  # no analysis: 20 steps do not reach equilibrium
        execute(setup, executable, params_file, timeout=600)
        ends.append(read_snapshot(list_snapshots(setup.output_dir)[-1]))
    start = read_snapshot(list_snapshots(str(tmp_path / "np1" / "output"))[0])
    assert np.max(np.abs(ends[0]["Velocities"])) > 0.1  # surface tension has set the corners moving
    assert np.max(np.abs(ends[0]["Coordinates"] - start["Coordinates"])) > 1e-3
    assert np.max(np.abs(ends[0]["Coordinates"] - ends[1]["Coordinates"])) < 1e-10
    assert np.max(np.abs(ends[0]["Velocities"] - ends[1]["Velocities"])) < 1e-8


OSC_N, OSC_SIGMA, OSC_PERIODS = 40, 4.0, 2.5
"""The reduced oscillating drop: 1600 particles, sigma = 4 (T = 0.115), 2.5 periods (MFM: +4.4 %,
~100 CPU s; SPH: +0.8 %, ~30 CPU s)."""


@pytest.fixture(scope="module", params=METHODS)
def oscillating_run(request, tmp_path_factory):
    """The oscillating drop at N = 40, sigma = 4, over 2.5 Lamb periods: (method, metrics)."""
    from benchmarks.scenes import oscillating_droplet as scene

    tmp = tmp_path_factory.mktemp(f"osc_{request.param}")
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(scenes, "SCENES", tuple(scenes.SCENES) + tuple(s for s in DROPLET_SCENES
                                                                  if s not in scenes.SCENES))
        setup = droplet_setup(tmp, "oscillating_droplet", request.param, OSC_N,
                              tmax=scene.end_time(OSC_SIGMA, 2, OSC_PERIODS), sigma=OSC_SIGMA)
        return request.param, run_scene(setup, timeout=900), setup


def test_oscillation_period(oscillating_run):
    """The fitted mode-2 period is the exact linear theory's within 5 %, over at least two periods;
    Lamb's nominal period (both densities, R = 0.2) is kept beside it, and the run is stable."""
    method, m, _ = oscillating_run
    assert m["period_lamb"] == pytest.approx(2 * np.pi * np.sqrt(1.001 * 0.2**3 / (6 * OSC_SIGMA)), rel=1e-12)
    assert m["period_theory"] > m["period_lamb"]  # the drop's Laplace density, compressibility, viscosity
    assert m["unstable"] is False
    assert m["periods_fitted"] >= 2.0
    assert abs(m["period_rel_error"]) < 0.05, (method, m["period"], m["period_theory"])


def test_sweep_reanalyse_recomputes_scene_metrics_only(oscillating_run):
    """`sweep --reanalyse` refits a kept run from its snapshots: a spoilt period comes back to the
    run's own value, the cost figures stay, and the reference is the scene's exact theory."""
    import json

    from benchmarks import sweep
    from benchmarks.scenes import oscillating_droplet as scene

    method, m, setup = oscillating_run
    spoilt = dict(m, period=0.0, period_rel_error=1.0)
    with open(os.path.join(setup.run_dir, "metrics.json"), "w") as f:
        json.dump(spoilt, f)
    (_, again, error), = sweep.run_all([setup], collect_only=True, reanalyse=True)
    assert error is None
    assert again["period"] == m["period"] and again["period_rel_error"] == m["period_rel_error"]
    assert again["cpu_seconds"] == m["cpu_seconds"] and again["steps"] == m["steps"]
    assert again["period_theory"] == pytest.approx(scene.theory(setup)["period_theory"], rel=1e-12)
    assert again["damping_rel_error"] == pytest.approx(
        (m["damping"] - again["damping_theory"]) / again["damping_theory"], rel=1e-12)
    with open(os.path.join(setup.run_dir, "metrics.json")) as f:
        assert json.load(f)["period"] == m["period"]  # written back
