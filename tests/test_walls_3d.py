"""Wall particles in 3D, both methods: a channel periodic in x and z between walls in y on a simple
cubic lattice. A fluid at rest stays at rest, a fluid shot at a wall at Mach 0.5 does not cross it,
the fluid's momentum changes by the body force and the force on the walls to round-off (all three
components), 2 ranks agree with 1, and the body-forced channel follows the transient Poiseuille
series (which does not depend on the dimension: the flow is u_x(y, t) only)."""

import json
import math

import h5py
import numpy as np
import pytest

from benchmarks.scenes import poiseuille
from ics.gizmo_hdf5 import write_particles
from ics.kernels import support_radius
from ics.lattice import kernel_sum, lattice_positions
from ics.walls import lattice_particles, wall_layers
from tests.cbuild import mpirun
from tests.engine_run import binary, params_text, read_sorted, wall_momentum_error

CONFIGS = {"sph": "sph3d_walls", "mfm": "mfm3d_walls"}
SOUND_SPEED = 10.0
"""Sound speed of the fluid (gamma = 1)."""
KERNEL = 7
HDX = 1.5


def cubic_channel(n_fluid, rho=1.0):
    """Return resting `Particles` on a simple cubic lattice in the unit box: n_fluid rows of fluid
    in y between wall rows of one support each (the walls of both sides meet through the periodic
    boundary), masses calibrated so that every site's kernel sum gives rho; geometry in p.geometry."""
    for rows in range(n_fluid + 2, 4 * n_fluid + 64):
        dx = 1.0 / rows
        nw = wall_layers(support_radius(KERNEL, 3, HDX, dx), dx)
        if n_fluid + 2 * nw <= rows:
            break
    nw_lo = (rows - n_fluid) // 2
    pos = lattice_positions(rows, 3, 1.0)
    y_lo, y_hi = nw_lo * dx, (nw_lo + n_fluid) * dx
    wall = ((pos[:, 1] < y_lo) | (pos[:, 1] > y_hi)).astype(np.int32)
    geom = {"box_size": 1.0, "H": support_radius(KERNEL, 3, HDX, dx), "dx": dx, "y_lo": y_lo, "y_hi": y_hi,
            "width": y_hi - y_lo, "wall_rows": (nw_lo, rows - n_fluid - nw_lo)}
    p = lattice_particles(pos, wall, geom, rho, KERNEL, dims=3)
    p.geometry = geom
    return p


def run_channel(tmp, method, n_fluid, tmax, g=(0.0, 0.0, 0.0), vy0=0.0, nranks=1, nu=poiseuille.NU, n_snap=1):
    """Run the cubic channel; returns (outdir, particles)."""
    tmp.mkdir(parents=True, exist_ok=True)
    p = cubic_channel(n_fluid)
    p.vel[p.wall == 0, 1] = vy0
    write_particles(tmp / "ic.hdf5", p)
    tags = dict(GravityAcceleration_X=g[0], GravityAcceleration_Y=g[1], GravityAcceleration_Z=g[2], MaxSizeTimestep=0.1)
    text = params_text(tmp / "out", tmp / "ic.hdf5", tmax, tmax / n_snap, [(1.0, SOUND_SPEED, 1.0, nu)], **tags)
    (tmp / "params.txt").write_text(text)
    proc = mpirun(nranks, binary(CONFIGS[method]), tmp / "params.txt", timeout=600)
    assert proc.returncode == 0, proc.stderr + proc.stdout
    return tmp / "out", p


def last_fluid(out):
    """(time, state of the fluid particles sorted by ID) at the last snapshot."""
    path = sorted(out.glob("snapshot_0*.hdf5"))[-1]
    s = read_sorted(path)
    with h5py.File(path, "r") as f:
        t = float(f["Header"].attrs["Time"])
    fluid = s["WallFlag"] == 0
    return t, {k: v[fluid] for k, v in s.items()}


def test_cubic_channel_masses_give_the_density_everywhere():
    """The IC itself: one kernel sum serves every site (wall or fluid) of the periodic cubic lattice,
    and the walls span at least one support on each side."""
    p = cubic_channel(8)
    H, dx = p.H[0], p.geometry["dx"]
    for index in (0, len(p.pos) // 2 + 3, len(p.pos) - 1):
        assert abs(p.mass[0] * kernel_sum(p.pos, index, H, 1.0, 3, KERNEL) - 1.0) < 1e-12
    assert min(p.geometry["wall_rows"]) * dx >= H - 1e-12
    assert (p.wall == 0).sum() == 8 * round(1.0 / dx) ** 2


@pytest.mark.parametrize("method", ["sph", "mfm"])
def test_fluid_at_rest_between_3d_walls_stays_at_rest(tmp_path, method):
    """Without a body force the fluid between the walls stays at rest to round-off; the run's
    summary counts the IC's wall particles."""
    out, p = run_channel(tmp_path, method, 8, 0.05)
    summary = json.loads((out / "run_summary.json").read_text())
    assert summary["n_wall_particles"] == int(p.wall.sum()) and summary["n_particles"] == len(p.wall)
    t, s = last_fluid(out)
    vmax = np.abs(s["Velocities"]).max()
    print(f"{method}: t = {t}, max speed {vmax:.3e} of c = {SOUND_SPEED}")
    assert vmax < 1e-12 * SOUND_SPEED


@pytest.mark.parametrize("method", ["sph", "mfm"])
def test_no_fluid_crosses_a_3d_wall_at_mach_half(tmp_path, method):
    """The whole fluid shot at the lower wall at half the sound speed: no particle comes within a
    quarter spacing of the first wall row, and the walls push back (the wall force on the lower
    wall about the water-hammer pressure rho c |v| times the wall's area)."""
    vy0 = -0.5 * SOUND_SPEED
    out, p = run_channel(tmp_path, method, 8, 0.02, vy0=vy0, n_snap=4)
    dx, lowest = p.geometry["dx"], np.inf
    for path in sorted(out.glob("snapshot_0*.hdf5")):
        s = read_sorted(path)
        lowest = min(lowest, s["Coordinates"][s["WallFlag"] == 0, 1].min())
    gap = lowest - (p.geometry["y_lo"] - 0.5 * dx)
    cons = np.loadtxt(out / "conservation.txt")
    hammer = 1.0 * SOUND_SPEED * abs(vy0) * 1.0  # rho c |v| over the unit wall area
    print(f"{method}: closest approach {gap / dx:.3f} dx; largest push {-cons[:, 10].min():.3e}, rho c |v| A = {hammer:.3e}")
    assert gap > 0.25 * dx
    assert cons[:, 10].min() < -0.5 * hammer


@pytest.mark.parametrize("method", ["sph", "mfm"])
def test_3d_fluid_momentum_and_wall_force_balance_to_roundoff(tmp_path, method):
    """All three components: the fluid's momentum changes by m g minus what the walls take (the
    leapfrog mean of the wall force at a step's two ends), with an impact on the lower wall."""
    g = (0.2, -1.0, 0.3)
    out, p = run_channel(tmp_path, method, 8, 0.05, g=g, vy0=-1.0)
    cons = np.loadtxt(out / "conservation.txt")
    steps, err = wall_momentum_error(cons, g)
    print(f"{method}: {steps} steps, momentum against the wall force {err:.2e} of sum m|u|")
    assert steps > 20 and err < 1e-12
    assert abs(cons[:, 10]).max() > 0.1 * cons[0, 3]  # the walls did take momentum


@pytest.mark.parametrize("method", ["sph", "mfm"])
def test_two_ranks_agree_with_one_with_3d_walls(tmp_path, method):
    """2 ranks against 1 with gravity and an impact: the walls reach the other rank as ghosts."""
    kw = dict(g=(0.1, -1.0, 0.0), vy0=-0.5)
    out1, _ = run_channel(tmp_path / "np1", method, 8, 0.01, nranks=1, **kw)
    out2, _ = run_channel(tmp_path / "np2", method, 8, 0.01, nranks=2, **kw)
    a, b = read_sorted(sorted(out1.glob("snapshot_0*.hdf5"))[-1]), read_sorted(sorted(out2.glob("snapshot_0*.hdf5"))[-1])
    dpos = np.abs(a["Coordinates"] - b["Coordinates"]).max()
    dvel = np.abs(a["Velocities"] - b["Velocities"]).max() / np.abs(a["Velocities"]).max()
    print(f"{method}: 2 ranks against 1: positions {dpos:.2e}, velocities {dvel:.2e}")
    assert dpos < 1e-10 and dvel < 1e-10


@pytest.mark.parametrize("method,bound", [("mfm", 0.06), ("sph", 0.07)])
def test_3d_poiseuille_start_against_series(tmp_path, method, bound):
    """Body-forced channel from rest, 8 rows across, to t = 0.1 L^2 / nu (the profile at 55 % of
    its steady centre speed): the velocity profile's relative L2 error against the transient series.
    Measured MFM 4.3 % (2.1 % at 12 rows with the faces before #20), SPH 5.3 % (4.3 % at 12 rows: its
    mean speed 5 % high, the viscosity's known lattice error, docs/walls.md); the transverse speeds
    stay below 1e-4."""
    L = 8.0 / round(1.0 / cubic_channel(8).geometry["dx"])
    g_x = 8.0 * poiseuille.NU * poiseuille.U_MAX / L**2
    t_end = 0.1 * L**2 / poiseuille.NU
    out, p = run_channel(tmp_path, method, 8, t_end, g=(g_x, 0.0, 0.0))
    t, s = last_fluid(out)
    y = s["Coordinates"][:, 1] - p.geometry["y_lo"]
    exact = poiseuille.velocity(y, t, g=g_x, L=p.geometry["width"])
    u = s["Velocities"][:, 0]
    err = math.sqrt(((u - exact) ** 2).sum() / (exact**2).sum())
    transverse = np.abs(s["Velocities"][:, 1:]).max() / exact.max()
    print(f"{method}: t = {t:.4f}, profile L2 error {err:.4f}, transverse speed {transverse:.2e} of the axial")
    assert err < bound
    assert transverse < 1e-3
