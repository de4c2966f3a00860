"""The SPH variants at density ratio 1000: SPH_DENSITY_WEIGHTED_PRESSURE (Adami et al. 2010's
pressure force) and SPH_TRANSPORT_VELOCITY (that force on p - p0, and Adami et al. 2013's
transport velocity for the uniform p0), each against the paper's SPH.

  - a liquid drop in gas at rest, in pressure equilibrium, stays at rest (on the lattice the
    force of a uniform pressure, and the transport shift, vanish in both phases);
  - the paper's drop velocity field (U0 = 1): momentum is conserved to round-off (the pair
    force is antisymmetric; the shift moves particles, not momentum), the liquid's speeds stay
    bounded, and the drop differs from the paper's SPH (the flag is compiled in);
  - either flag with HYDRO_MESHLESS_FINITE_MASS stops the build, naming the flag.
The drop's period with the transport velocity is tested in tests/test_st_droplets.py.
"""

import shutil
import subprocess

import numpy as np
import pytest

from tests.cbuild import REPO, mpirun
from tests.engine_run import binary, read_sorted, run_case, set_param
from tests.test_engine_ranks import PHASES, disordered_flow
from tests.test_mfm_runs import DROP_PHASES, P0, conservation, drop_ic, last_snapshot

pytestmark = pytest.mark.skipif(shutil.which("mpicc") is None, reason="mpicc not found")


def run_sph_drop(tmp, config, velocity, tmax, n_side=40):
    pos, vel, mass, phase, H = drop_ic(n_side, velocity)
    proc, out = run_case(tmp, config, pos, vel, mass, phase, H, tmax=tmax, dt_snap=tmax / 2,
                         phases=DROP_PHASES, BackgroundPressure=P0)
    assert proc.returncode == 0, proc.stderr + proc.stdout[-3000:]
    return out, vel


VARIANTS = {"sph2d_dwp": "SPH_DENSITY_WEIGHTED_PRESSURE", "sph2d_tv": "SPH_TRANSPORT_VELOCITY"}
"""Test configuration -> the flag it adds to the paper's SPH (tests/configs/sph2d.sh)."""


@pytest.mark.parametrize("config", sorted(VARIANTS))
def test_drop_at_rest_stays_at_rest(tmp_path, config):
    out, _ = run_sph_drop(tmp_path, config, velocity=False, tmax=3e-3)
    snap = last_snapshot(out)
    umax = np.abs(snap["Velocities"]).max()
    dp = np.abs(snap["Pressure"] - P0).max()
    print(f"max |u| {umax:.2e}, max |p - p0| {dp:.2e}")
    assert umax < 1e-10 and dp < 1e-9


@pytest.mark.parametrize("config", sorted(VARIANTS))
def test_drop_velocity_field_conserves_momentum(tmp_path, config):
    out, vel0 = run_sph_drop(tmp_path / "variant", config, velocity=True, tmax=0.02)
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


@pytest.mark.parametrize("flag", sorted(VARIANTS.values()))
def test_flag_refused_for_mfm(tmp_path, flag):
    config = tmp_path / "Config.sh"
    config.write_text(f"HYDRO_MESHLESS_FINITE_MASS\n{flag}\nBOX_SPATIAL_DIMENSION=2\nBOX_PERIODIC\n")
    proc = subprocess.run(["make", "-s", "-C", str(REPO), f"CONFIG={config}", f"EXEC={tmp_path / 'mfmsph'}"],
                          capture_output=True, text=True)
    assert proc.returncode != 0
    assert f"{flag} is an SPH option" in proc.stdout + proc.stderr


def test_transport_velocity_restart_is_bitwise(tmp_path):
    """The shift is recomputed with the forces, so a run resumed from its restart files part-way
    ends bit for bit where the uninterrupted one ends (2 ranks, disordered two-phase flow). The
    cut run writes a restart file after every step and ends at a snapshot time, t = 0.04; resumed
    to 0.06 it redoes its last step and goes on (a stop by TimeLimitCPU, a third of the reference's
    wall time, came too late on a loaded machine: the run had ended)."""
    def case(tmp, tmax, **extra):
        pos, vel, mass, phase, H = disordered_flow(n_side=40)
        proc, out = run_case(tmp, "sph2d_tv", pos, vel, mass, phase, H, nranks=2, tmax=tmax, dt_snap=0.02,
                             phases=PHASES, BackgroundPressure=10.0, **extra)
        assert proc.returncode == 0, proc.stderr
        return proc, out

    _, ref = case(tmp_path / "ref", 0.06)
    _, out = case(tmp_path / "cut", 0.04, CpuTimeBetRestartFile=1e-9)
    par = tmp_path / "cut" / "params.txt"
    set_param(par, "TimeMax", 0.06)
    proc = mpirun(2, binary("sph2d_tv"), par, 1, timeout=600)
    assert proc.returncode == 0 and "resumed" in proc.stdout and "stopped at step" not in proc.stdout, \
        proc.stderr + proc.stdout
    a = read_sorted(sorted(ref.glob("snapshot_0*.hdf5"))[-1])
    b = read_sorted(sorted(out.glob("snapshot_0*.hdf5"))[-1])
    moved = np.abs(a["Coordinates"] - read_sorted(sorted(ref.glob("snapshot_0*.hdf5"))[0])["Coordinates"]).max()
    print(f"largest displacement {moved:.3e}")
    assert moved > 0.0
    for key in a:
        assert np.array_equal(a[key], b[key]), key
