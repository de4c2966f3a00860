"""SPH_DENSITY_WEIGHTED_PRESSURE: Adami et al. (2010)'s pressure force at density ratio 1000.

  - a liquid drop in gas at rest, in pressure equilibrium, stays at rest (the force of a
    uniform pressure vanishes on the lattice for both phases' neighbourhoods);
  - the paper's drop velocity field (U0 = 1): momentum is conserved to round-off (the pair
    force (V_i^2 + V_j^2) p~_ij grad W_ij is antisymmetric) and the liquid's velocities stay
    bounded; and the two pressure forms give different drops (the flag is compiled in);
  - the flag with HYDRO_MESHLESS_FINITE_MASS stops the build, naming the flag.
The drop's period with this form is tested in tests/test_st_droplets.py.
"""

import shutil
import subprocess

import numpy as np
import pytest

from tests.cbuild import REPO
from tests.engine_run import run_case
from tests.test_mfm_runs import DROP_PHASES, P0, conservation, drop_ic, last_snapshot

pytestmark = pytest.mark.skipif(shutil.which("mpicc") is None, reason="mpicc not found")


def run_sph_drop(tmp, config, velocity, tmax, n_side=40):
    pos, vel, mass, phase, H = drop_ic(n_side, velocity)
    proc, out = run_case(tmp, config, pos, vel, mass, phase, H, tmax=tmax, dt_snap=tmax / 2,
                         phases=DROP_PHASES, BackgroundPressure=P0)
    assert proc.returncode == 0, proc.stderr + proc.stdout[-3000:]
    return out, vel


def test_drop_at_rest_stays_at_rest(tmp_path):
    out, _ = run_sph_drop(tmp_path, "sph2d_dwp", velocity=False, tmax=3e-3)
    snap = last_snapshot(out)
    umax = np.abs(snap["Velocities"]).max()
    dp = np.abs(snap["Pressure"] - P0).max()
    print(f"max |u| {umax:.2e}, max |p - p0| {dp:.2e}")
    assert umax < 1e-10 and dp < 1e-9


def test_drop_velocity_field_conserves_momentum(tmp_path):
    out, vel0 = run_sph_drop(tmp_path / "dwp", "sph2d_dwp", velocity=True, tmax=0.02)
    paper, _ = run_sph_drop(tmp_path / "paper", "sph2d", velocity=True, tmax=0.02)
    snap, snap_paper = last_snapshot(out), last_snapshot(paper)
    dmom, dmass = conservation(out)
    liquid = snap["CompositionType"] == 0
    speed = np.linalg.norm(snap["Velocities"], axis=1)
    order = np.argsort(snap["ParticleIDs"]), np.argsort(snap_paper["ParticleIDs"])
    differ = np.abs(snap["Velocities"][order[0]] - snap_paper["Velocities"][order[1]]).max()
    print(f"momentum drift {dmom:.2e}, liquid max |u| {speed[liquid].max():.3f} "
          f"(initially {np.linalg.norm(vel0, axis=1).max():.3f}), largest velocity difference "
          f"from the paper's form {differ:.3e}")
    assert dmom < 1e-12 and dmass < 1e-14
    assert speed[liquid].max() < 1.5 * np.linalg.norm(vel0, axis=1).max()
    assert differ > 1e-4


def test_flag_refused_for_mfm(tmp_path):
    config = tmp_path / "Config.sh"
    config.write_text("HYDRO_MESHLESS_FINITE_MASS\nSPH_DENSITY_WEIGHTED_PRESSURE\n"
                      "BOX_SPATIAL_DIMENSION=2\nBOX_PERIODIC\n")
    proc = subprocess.run(["make", "-s", "-C", str(REPO), f"CONFIG={config}", f"EXEC={tmp_path / 'mfmsph'}"],
                          capture_output=True, text=True)
    assert proc.returncode != 0
    assert "SPH_DENSITY_WEIGHTED_PRESSURE is an SPH option" in proc.stdout + proc.stderr
