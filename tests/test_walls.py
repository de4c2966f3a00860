"""Wall particles (BOX_BND_PARTICLES) and the uniform body force (GRAVITY_UNIFORM), both methods:
free fall against g t, no fluid particle crossing a wall (also shot at it at Mach 0.5), the fluid's
momentum against the force on the walls to round-off, a fluid at rest next to walls under gravity
staying at rest, the Poiseuille profile against the series solution, restarts bit for bit and 2
ranks against 1 with walls on the rank boundary."""

import os

import h5py
import numpy as np
import pytest

from benchmarks.scenes import poiseuille
from ics.gizmo_hdf5 import write_ic, write_particles
from tests.cbuild import mpirun
from tests.engine_run import binary, params_text, read_sorted, set_param, wall_momentum_error

CONFIGS = {"sph": "sph2d_walls", "mfm": "mfm2d_walls"}
SOUND_SPEED = 10.0
"""The channel's sound speed: Mach 0.01 at the Poiseuille speed."""


def channel_case(tmp, method, N, tmax, g=(0.0, 0.0), vy0=0.0, nranks=1, n_snap=4, stratified=False, config=None,
                 threads=None, **extra):
    """Run the poiseuille channel IC (N rows) with body force g and the fluid's initial v_y = vy0;
    `stratified` gives the fluid the hydrostatic density of g_y (gamma = 1: rho ~ exp(g_y y / a^2)).

    Returns (process, outdir, particles)."""
    tmp.mkdir(parents=True, exist_ok=True)
    p = poiseuille.make(N, 2, 1.5, 7)
    p.vel[p.wall == 0, 1] = vy0
    if stratified:
        fluid = p.wall == 0
        y_mid = 0.5 * (p.geometry["y_lo"] + p.geometry["y_hi"])
        p.mass[fluid] *= np.exp(g[1] * (p.pos[fluid, 1] - y_mid) / SOUND_SPEED**2)
    write_particles(tmp / "ic.hdf5", p)
    tags = dict(BoxSize=p.box_size, GravityAcceleration_X=g[0], GravityAcceleration_Y=g[1], GravityAcceleration_Z=0.0,
                MaxSizeTimestep=0.1)
    tags.update(extra)
    text = params_text(tmp / "out", tmp / "ic.hdf5", tmax, tmax / n_snap,
                       [(poiseuille.RHO0, SOUND_SPEED, 1.0, poiseuille.NU * poiseuille.RHO0)], **tags)
    (tmp / "params.txt").write_text(text)
    if threads is not None:
        os.environ["OMP_NUM_THREADS"] = str(threads)
    try:
        proc = mpirun(nranks, binary(config or CONFIGS[method]), tmp / "params.txt", timeout=600)
    finally:
        os.environ.pop("OMP_NUM_THREADS", None)
    assert proc.returncode == 0, proc.stderr + proc.stdout
    return proc, tmp / "out", p


def fluid_snapshots(out):
    """(time, state) of every snapshot, the fluid particles only, sorted by ID."""
    result = []
    for path in sorted(out.glob("snapshot_0*.hdf5")):
        s = read_sorted(path)
        with h5py.File(path, "r") as f:
            t = float(f["Header"].attrs["Time"])
        fluid = s["WallFlag"] == 0
        result.append((t, {k: v[fluid] for k, v in s.items()}))
    return result


def test_free_fall_is_g_t_without_walls(tmp_path):
    """A resting periodic lattice (no wall particles) falls freely: every velocity is g t to round-off."""
    n = 16
    dx = 1.0 / n
    x = (np.arange(n) + 0.5) * dx
    X, Y = np.meshgrid(x, x, indexing="ij")
    pos = np.zeros((n * n, 3))
    pos[:, 0], pos[:, 1] = X.ravel(), Y.ravel()
    mass = np.full(n * n, dx * dx)
    write_ic(tmp_path / "ic.hdf5", pos, np.zeros_like(pos), mass, np.zeros(n * n, dtype=np.int32),
             np.full(n * n, 2.171 * 1.5 * dx), box_size=1.0)
    g = (0.3, -0.7)
    tmax = 0.05
    text = params_text(tmp_path / "out", tmp_path / "ic.hdf5", tmax, tmax, [(1.0, 10.0, 1.0, 0.01)],
                       GravityAcceleration_X=g[0], GravityAcceleration_Y=g[1], GravityAcceleration_Z=0.0,
                       MaxSizeTimestep=1e-3)
    (tmp_path / "params.txt").write_text(text)
    proc = mpirun(1, binary("sph2d_walls"), tmp_path / "params.txt", timeout=600)
    assert proc.returncode == 0, proc.stderr
    s = read_sorted(tmp_path / "out" / "snapshot_001.hdf5")
    for k in range(2):
        assert np.abs(s["Velocities"][:, k] - g[k] * tmax).max() < 1e-12
    cons = np.loadtxt(tmp_path / "out" / "conservation.txt")
    mom = cons[-1, 4:6] / cons[-1, 3]
    assert np.allclose(mom, np.array(g) * tmax, rtol=1e-12, atol=0)


def test_gravity_tag_needs_its_flag(tmp_path):
    """A build without GRAVITY_UNIFORM refuses the gravity tags and names the flag."""
    n = 8
    pos = np.zeros((n * n, 3))
    x = (np.arange(n) + 0.5) / n
    pos[:, 0], pos[:, 1] = [a.ravel() for a in np.meshgrid(x, x, indexing="ij")]
    write_ic(tmp_path / "ic.hdf5", pos, np.zeros_like(pos), np.full(n * n, 1.0 / n**2),
             np.zeros(n * n, dtype=np.int32), np.full(n * n, 0.4), box_size=1.0)
    text = params_text(tmp_path / "out", tmp_path / "ic.hdf5", 1e-3, 1e-3, [(1.0, 10.0, 1.0, 0.01)],
                       GravityAcceleration_X=1.0)
    (tmp_path / "params.txt").write_text(text)
    proc = mpirun(1, binary("sph2d"), tmp_path / "params.txt", timeout=600)
    assert proc.returncode == 1 and "GRAVITY_UNIFORM" in proc.stderr, proc.stderr


@pytest.mark.parametrize("method", ["sph", "mfm"])
def test_no_fluid_crosses_a_wall_at_mach_half(tmp_path, method):
    """The whole fluid shot at the lower wall at half the sound speed: no particle comes within a
    quarter spacing of the first wall row in any snapshot, and the walls push it back (the wall
    force points into the wall). The impact's water-hammer pressure rho c |v| compresses the fluid
    by half (gamma = 1), so the first fluid row may come to a third of a spacing of the wall row."""
    vy0 = -0.5 * SOUND_SPEED
    proc, out, p = channel_case(tmp_path, method, 16, 0.02, vy0=vy0, n_snap=8)
    geom = p.geometry
    lowest, highest = [], []
    for t, s in fluid_snapshots(out):
        lowest.append(s["Coordinates"][:, 1].min())
        highest.append(s["Coordinates"][:, 1].max())
    dy = geom["dy"]
    gap_lo = min(lowest) - (geom["y_lo"] - 0.5 * dy)  # to the first wall row below
    gap_hi = (geom["y_hi"] + 0.5 * dy) - max(highest)  # and above
    print(f"{method}: closest approach to the wall rows {gap_lo / dy:.3f} dy (below), {gap_hi / dy:.3f} dy (above)")
    assert gap_lo > 0.25 * dy and gap_hi > 0.25 * dy
    cons = np.loadtxt(out / "conservation.txt")
    # the impact's push on the lower wall: about the water-hammer pressure rho c |v| over the wall's length
    hammer = poiseuille.RHO0 * SOUND_SPEED * abs(vy0) * p.box_size
    print(f"{method}: largest push on the walls {-cons[:, 10].min():.3e}, rho c |v| L_x = {hammer:.3e}")
    assert cons[:, 10].min() < -0.5 * hammer


@pytest.mark.parametrize("method", ["sph", "mfm"])
def test_fluid_momentum_and_wall_force_balance_to_roundoff(tmp_path, method):
    """The fluid's momentum changes by what the walls take, step by step (leapfrog: the mean of
    the wall force at the step's two ends), with a body force and an impact on the wall."""
    g = (0.2, -1.0)
    proc, out, p = channel_case(tmp_path, method, 12, 0.1, g=g, vy0=-1.0, n_snap=1)
    steps, err = wall_momentum_error(np.loadtxt(out / "conservation.txt"), g)
    print(f"{method}: {steps} steps, momentum against the wall force {err:.2e} of sum m|u|")
    assert steps > 20 and err < 1e-12


@pytest.mark.parametrize("method", ["sph", "mfm"])
def test_fluid_at_rest_next_to_walls_stays_at_rest(tmp_path, method):
    """Without a body force the resting fluid between the walls stays at rest to round-off: the
    walls complete every fluid particle's support (V_w, the wall pressure, the MFM faces)."""
    proc, out, p = channel_case(tmp_path, method, 16, 0.2, n_snap=1)
    t, s = fluid_snapshots(out)[-1]
    vmax = np.abs(s["Velocities"]).max()
    print(f"{method}: max speed {vmax:.3e} of c = {SOUND_SPEED}")
    assert vmax < 1e-12 * SOUND_SPEED


@pytest.mark.parametrize("method", ["sph", "mfm"])
def test_hydrostatic_fluid_under_gravity_stays_at_rest(tmp_path, method):
    """The channel's fluid in its hydrostatic density with gravity towards the lower wall: the wall
    pressure carries the head g . sum rho r W, and after 2 sound crossings the fastest particle
    moves at under 0.1 % of the free-fall speed g t (measured: SPH 0.03 %, MFM 1e-6; with the
    head left out of the wall pressure 0.5 % and 0.7 %)."""
    g = 1.0
    tmax = 0.2
    proc, out, p = channel_case(tmp_path, method, 16, tmax, g=(0.0, -g), n_snap=2, stratified=True)
    t, s = fluid_snapshots(out)[-1]
    vmax = np.abs(s["Velocities"]).max()
    print(f"{method}: max speed {vmax:.3e}, g t = {g * t:.3e}")
    assert vmax < 0.001 * g * t


@pytest.mark.parametrize("method,t_check,bound", [("mfm", 4.0, 0.02), ("sph", 1.0, 0.02)])
def test_poiseuille_profile_against_series(tmp_path, method, t_check, bound):
    """Body-forced channel from rest, N = 16: the velocity profile's relative L2 error against the
    transient series solution. MFM at t = 4 (0.98 of the steady speed): measured 2.0 % (1.5 % with the
    faces of before #20's normal reflection, 5.6 % with them and f's gradient alone in the viscous face); SPH at t = 1
    before its lattice is sheared (later the paper's viscosity (17) on a sheared lattice is 10 %
    weak: docs/walls.md): measured 1.2 %."""
    proc, out, p = channel_case(tmp_path, method, 16, t_check, g=(poiseuille.body_force(), 0.0), n_snap=1)
    t, s = fluid_snapshots(out)[-1]
    y = s["Coordinates"][:, 1] - p.geometry["y_lo"]
    u = s["Velocities"][:, 0]
    exact = poiseuille.velocity(y, t)
    err = np.sqrt(((u - exact) ** 2).sum() / (exact**2).sum())
    print(f"{method}: t = {t}, profile L2 error {err:.4f}")
    assert err < bound


def test_wall_normals_of_a_closed_tank(tmp_path):
    """The walls' normals (WallNormal, from the gradient of the walls' own kernel sum) on the closed
    hexagonal tank, N = 16, after the first force computation: on the flat stretches (a support H
    from the corners) exactly +-y below and above, +-x left and right, to round-off (the lattice is
    symmetric about each wall particle's row or column; measured: 1e-14 in the first wall rows, 2e-12
    in the third, where grad c is a difference of terms 1e4 times larger); a unit vector wherever fluid is within 0.9 H
    of a wall particle; at the four corners into the fluid's quadrant, the corner-most site's
    within 10 degrees of the diagonal."""
    from ics.walls import lattice_particles, walled_hex_box

    pos, wall, geom = walled_hex_box(16, None, 1.0, 1.5, 7, wall_x=True)
    p = lattice_particles(pos, wall, geom, 1.0, 7)
    write_particles(tmp_path / "ic.hdf5", p)
    text = params_text(tmp_path / "out", tmp_path / "ic.hdf5", 1e-6, 1e-6, [(1.0, SOUND_SPEED, 1.0, 0.01)],
                       BoxSize=p.box_size, GravityAcceleration_X=0.0, GravityAcceleration_Y=0.0,
                       GravityAcceleration_Z=0.0)
    (tmp_path / "params.txt").write_text(text)
    proc = mpirun(1, binary("mfm2d_walls"), tmp_path / "params.txt", timeout=600)
    assert proc.returncode == 0, proc.stderr
    s = read_sorted(tmp_path / "out" / "snapshot_000.hdf5")
    x, n, H, box = s["Coordinates"], s["WallNormal"], geom["H"], p.box_size
    walls, fluid = s["WallFlag"] == 1, s["WallFlag"] == 0
    assert np.all(n[fluid] == 0.0)
    d = x[walls, None, :2] - x[None, fluid, :2]
    d -= box * np.round(d / box)
    # fluid within 0.9 H (beyond, dW/dr < 1e-5 of its peak: a wall whose fluid lies only there has a
    # gradient under the round-off floor of src/walls.c, and no normal)
    wet = np.flatnonzero(walls)[((d**2).sum(axis=2) < (0.9 * H) ** 2).any(axis=1)]
    norm = np.sqrt((n[wet] ** 2).sum(axis=1))
    assert np.abs(norm - 1.0).max() < 1e-14
    xs, ys = x[:, 0], x[:, 1]
    lo_x, hi_x = geom["x_lo"] - 0.25 * geom["dx"], geom["x_hi"] - 0.25 * geom["dx"]  # the wall surfaces
    mid_x = (xs > lo_x + H) & (xs < hi_x - H)
    mid_y = (ys > geom["y_lo"] + H) & (ys < geom["y_hi"] - H)
    for sel, want in [(mid_x & (ys < geom["y_lo"]), (0, 1)), (mid_x & (ys > geom["y_hi"]), (0, -1)),
                      (mid_y & (xs < lo_x), (1, 0)), (mid_y & (xs > hi_x), (-1, 0))]:
        sel = np.intersect1d(np.flatnonzero(sel), wet)
        err = np.abs(n[sel, :2] - want).max()
        print(f"flat wall, normal {want}: {len(sel)} particles, largest deviation {err:.1e}")
        assert len(sel) > 10 and err < 1e-10
    for sx, sy in [(1, 1), (-1, 1), (1, -1), (-1, -1)]:
        cx, cy = (lo_x if sx > 0 else hi_x), (geom["y_lo"] if sy > 0 else geom["y_hi"])
        corner = np.intersect1d(np.flatnonzero((sx * (xs - cx) < 0) & (sy * (ys - cy) < 0)), wet)
        assert np.all(sx * n[corner, 0] >= 0.0) and np.all(sy * n[corner, 1] >= 0.0)
        nearest = corner[np.argmin((xs[corner] - cx) ** 2 + (ys[corner] - cy) ** 2)]
        angle = np.degrees(np.arctan2(sy * n[nearest, 1], sx * n[nearest, 0]))
        print(f"corner ({sx}, {sy}): {len(corner)} particles, the corner-most's normal at {angle:.1f} degrees")
        assert abs(angle - 45.0) < 10.0


def resume_until_done(par, config, nranks=1):
    for _ in range(200):
        proc = mpirun(nranks, binary(config), par, 1, timeout=600)
        assert proc.returncode == 0, proc.stderr + proc.stdout
        if "stopped at step" not in proc.stdout:
            return
    raise AssertionError("the run never finished")


@pytest.mark.parametrize("method", ["sph", "mfm"])
def test_restart_with_walls_is_bitwise(tmp_path, method):
    """Stopped by TimeLimitCPU after its first step (a limit of 1e-6 s stops it there on any
    machine) and resumed, a walled run under gravity ends bit for bit where the uninterrupted one
    does, wall particles and wall force included."""
    kw = dict(g=(0.1, -1.0), vy0=-0.5, n_snap=2)
    ref_proc, ref_out, _ = channel_case(tmp_path / "ref", method, 12, 0.1, **kw)
    proc, out, _ = channel_case(tmp_path / "run", method, 12, 0.1, TimeLimitCPU=1e-6, **kw)
    assert "stopped at step" in proc.stdout
    par = tmp_path / "run" / "params.txt"  # TimeLimitCPU may change on a resume: none for the rest
    set_param(par, "TimeLimitCPU", 0)
    resume_until_done(par, CONFIGS[method])
    a, b = read_sorted(ref_out / "snapshot_002.hdf5"), read_sorted(out / "snapshot_002.hdf5")
    for key in a:
        assert np.array_equal(a[key], b[key]), key
    ca, cb = np.loadtxt(ref_out / "conservation.txt"), np.loadtxt(out / "conservation.txt")
    assert np.array_equal(ca, cb)


@pytest.mark.parametrize("method", ["sph", "mfm"])
def test_two_ranks_agree_with_one_with_walls(tmp_path, method):
    """2 ranks against 1 on the channel under gravity with an impact: wall particles lie on both
    ranks' boundaries (the ORB cut and the periodic one) and reach the other rank as ghosts."""
    kw = dict(g=(0.1, -1.0), vy0=-0.5, n_snap=1)
    _, out1, _ = channel_case(tmp_path / "np1", method, 12, 0.02, nranks=1, **kw)
    _, out2, _ = channel_case(tmp_path / "np2", method, 12, 0.02, nranks=2, **kw)
    a, b = read_sorted(out1 / "snapshot_001.hdf5"), read_sorted(out2 / "snapshot_001.hdf5")
    vscale = np.abs(a["Velocities"]).max()
    dpos = np.abs(a["Coordinates"] - b["Coordinates"]).max()
    dvel = np.abs(a["Velocities"] - b["Velocities"]).max() / vscale
    dp = np.abs(a["Pressure"] - b["Pressure"]).max() / np.abs(a["Pressure"]).max()
    print(f"{method}: 2 ranks against 1: positions {dpos:.2e}, velocities {dvel:.2e}, pressures {dp:.2e}")
    assert dpos < 1e-10 and dvel < 1e-10 and dp < 1e-9
    ca, cb = np.loadtxt(out1 / "conservation.txt"), np.loadtxt(out2 / "conservation.txt")
    assert np.abs(ca[:, 9:11] - cb[:, 9:11]).max() < 1e-9 * np.abs(ca[:, 9:11]).max()


@pytest.mark.parametrize("method,bound", [("mfm", 0.02), ("sph", 0.04)])
def test_hydrostatic_tank_pressure_against_exact_profile(tmp_path, method, bound):
    """Liquid under gas (density ratio 10) in the closed tank, N = 16, to t = 1: the pressure's RMS
    error against the exact hydrostatic profile of the Tait EOS, relative to the pressure
    difference (measured: MFM 1.2 %, SPH 2.7 %; at N = 32 0.50 % and 1.0 %; with the MFM wall faces'
    pressure along the normal alone, MFM 17 %), and both phases'
    largest speeds under 0.5 % of sqrt(g depth) (measured 0.1-0.2 %)."""
    from benchmarks.runner import make_setup
    from benchmarks.scenes import hydrostatic as scene

    setup = make_setup("hydrostatic", method, N=16, dims=2, run_dir=str(tmp_path), tmax=1.0)
    write_particles(tmp_path / "ic.hdf5", scene.make_ic(setup))
    tags = scene.params(setup)
    tags = {k: ",".join(str(x) for x in v) if isinstance(v, list) else v for k, v in tags.items()}
    tags.update(InitCondFile=tmp_path / "ic.hdf5", OutputDir=tmp_path / "out", TimeLimitCPU=0, CpuTimeBetRestartFile=0)
    (tmp_path / "params.txt").write_text("".join(f"{k} {v}\n" for k, v in tags.items()))
    proc = mpirun(1, binary(CONFIGS[method]), tmp_path / "params.txt", timeout=600)
    assert proc.returncode == 0, proc.stderr
    m = scene.measure(str(tmp_path / "out"))
    print(f"{method}: pressure error {m['pressure_profile_error']:.4f}, speeds {m['max_speed_liquid_rel']:.2e} "
          f"(liquid) {m['max_speed_gas_rel']:.2e} (gas) of sqrt(g depth)")
    assert m["pressure_profile_error"] < bound
    assert max(m["max_speed_liquid_rel"], m["max_speed_gas_rel"]) < 0.005


@pytest.mark.parametrize("ratio", [10.0, 1.0, 1e4])
def test_exact_hydrostatic_profile_against_numerical_integration(ratio):
    """benchmarks.scenes.hydrostatic.pressure (closed form per phase) against RK4 of dp/dh = -rho(p) g from the
    top down, with the phase switching at the liquid surface: to 1e-10 of the pressure difference; at the
    scene's density ratio and at the stability sweep's extremes (option density_ratio)."""
    from benchmarks.scenes import hydrostatic as tank

    n = 4000
    dh = tank.FLUID_HEIGHT / n
    p = tank.P0
    worst = 0.0
    for k in range(n):
        h = tank.FLUID_HEIGHT - k * dh
        phase = 1 if h - 0.5 * dh > tank.LIQUID_DEPTH else 0

        def slope(q):
            return tank.GRAVITY * tank.density(phase, q, ratio)  # dp/d(depth)

        k1 = slope(p)
        k2 = slope(p + 0.5 * dh * k1)
        k3 = slope(p + 0.5 * dh * k2)
        k4 = slope(p + dh * k3)
        p += dh * (k1 + 2 * k2 + 2 * k3 + k4) / 6.0
        worst = max(worst, abs(p - float(tank.pressure(h - dh, ratio))))
    scale = float(tank.pressure(0.0, ratio) - tank.pressure(tank.FLUID_HEIGHT, ratio))
    assert worst < 1e-10 * scale, worst / scale


@pytest.mark.parametrize("method", ["sph", "mfm"])
def test_flat_interface_meeting_walls_at_90_degrees_stays(tmp_path, method):
    """Surface tension next to walls: two phases in the channel with straight interfaces
    perpendicular to the walls (the neutral contact angle's equilibrium). The walls carry the
    mirrored colour of the fluid next to them, so the interface continues into the wall and
    nothing pulls the contact lines: after t = 0.5 the largest spurious speed is under 1.5 % of the
    capillary speed sigma / mu (measured: SPH 0.73 %, MFM 0.75 %, largest at the contact lines;
    0.12-0.16 % in the middle of the channel). Walls left out of the colour sums gave 2.5 % and
    2.0 %, walls coloured as phase 0 (a wetting wall) 6.7 % (MFM)."""
    p = poiseuille.make(16, 2, 1.5, 7)
    box = p.box_size
    fluid = p.wall == 0
    p.phase[fluid & (p.pos[:, 0] > 0.25 * box) & (p.pos[:, 0] < 0.75 * box)] = 1
    write_particles(tmp_path / "ic.hdf5", p)
    sigma, mu = 0.01, 0.1
    text = params_text(tmp_path / "out", tmp_path / "ic.hdf5", 0.5, 0.5,
                       [(1.0, SOUND_SPEED, 1.0, mu), (1.0, SOUND_SPEED, 1.0, mu)], BoxSize=box,
                       GravityAcceleration_X=0.0, GravityAcceleration_Y=0.0, GravityAcceleration_Z=0.0,
                       SurfaceTensionCoeff=sigma, MaxSizeTimestep=0.1)
    (tmp_path / "params.txt").write_text(text)
    proc = mpirun(1, binary(f"st_{method}2d_walls"), tmp_path / "params.txt", timeout=600)
    assert proc.returncode == 0, proc.stderr
    t, s = fluid_snapshots(tmp_path / "out")[-1]
    speed = np.sqrt((s["Velocities"] ** 2).sum(axis=1))
    y = s["Coordinates"][:, 1]
    g = p.geometry
    near = (y - g["y_lo"] < 2 * g["dy"]) | (g["y_hi"] - y < 2 * g["dy"])
    middle = np.abs(y - 0.5 * (g["y_lo"] + g["y_hi"])) < 0.25
    print(f"{method}: largest speed {speed.max():.3e} ({speed.max() / (sigma / mu):.2e} sigma/mu), near the walls "
          f"{speed[near].max():.3e}, in the middle {speed[middle].max():.3e}")
    assert speed.max() < 0.015 * sigma / mu


def couette_velocity(y, t, U, nu, L, terms=200):
    """Plane Couette flow from rest, the upper wall moving at U from t = 0 (y from the lower wall)."""
    n = np.arange(1, terms + 1)[:, None]
    series = (2.0 * U / (n * np.pi) * (-1.0) ** n * np.sin(n * np.pi * y / L)
              * np.exp(-(n**2) * np.pi**2 * nu * t / L**2)).sum(axis=0)
    return U * y / L + series


@pytest.mark.parametrize("method,bound", [("mfm", 0.01), ("sph", 0.03)])
def test_moving_wall_drives_couette_flow(tmp_path, method, bound):
    """The upper wall's particles move at U along x (prescribed, never kicked): the fluid follows
    the transient Couette series; relative L2 error at t = 2 (0.2 L^2 / nu) at N = 16 (measured:
    MFM 0.52 %, SPH 2.2 %, its sheared lattice as in poiseuille), and every upper wall particle
    still moves at exactly U."""
    U = 0.1
    tmax = 2.0
    tmp_path.mkdir(parents=True, exist_ok=True)
    p = poiseuille.make(16, 2, 1.5, 7)
    upper = (p.wall == 1) & (p.pos[:, 1] > p.geometry["y_hi"])
    p.vel[upper, 0] = U
    write_particles(tmp_path / "ic.hdf5", p)
    text = params_text(tmp_path / "out", tmp_path / "ic.hdf5", tmax, tmax,
                       [(poiseuille.RHO0, SOUND_SPEED, 1.0, poiseuille.NU * poiseuille.RHO0)], BoxSize=p.box_size,
                       GravityAcceleration_X=0.0, GravityAcceleration_Y=0.0, GravityAcceleration_Z=0.0,
                       MaxSizeTimestep=0.1)
    (tmp_path / "params.txt").write_text(text)
    proc = mpirun(1, binary(CONFIGS[method]), tmp_path / "params.txt", timeout=600)
    assert proc.returncode == 0, proc.stderr
    s = read_sorted(tmp_path / "out" / "snapshot_001.hdf5")
    moving = (s["WallFlag"] == 1) & (s["Velocities"][:, 0] != 0.0)
    assert moving.sum() == upper.sum() and np.all(s["Velocities"][moving, 0] == U)
    fluid = s["WallFlag"] == 0
    g = p.geometry
    y = s["Coordinates"][fluid, 1] - g["y_lo"]
    exact = couette_velocity(y, tmax, U, poiseuille.NU, g["y_hi"] - g["y_lo"])
    err = np.sqrt(((s["Velocities"][fluid, 0] - exact) ** 2).sum() / (exact**2).sum())
    print(f"{method}: Couette profile L2 error {err:.4f}")
    assert err < bound


def test_threads_with_walls_match_serial_and_repeat(tmp_path):
    """OPENMP with walls (MFM, gravity, an impact): the wall-state loop's sums follow the same
    four-colour tiles as the other loops, so 1 and 2 threads agree bit for bit and match the
    serial build to round-off."""
    kw = dict(g=(0.1, -1.0), vy0=-0.5, n_snap=1)
    _, serial, _ = channel_case(tmp_path / "serial", "mfm", 16, 0.02, **kw)
    _, one, _ = channel_case(tmp_path / "t1", "mfm", 16, 0.02, config="mfm2d_walls_omp", threads=1, **kw)
    _, two, _ = channel_case(tmp_path / "t2", "mfm", 16, 0.02, config="mfm2d_walls_omp", threads=2, **kw)
    a, b, c = (read_sorted(o / "snapshot_001.hdf5") for o in (serial, one, two))
    dv = np.abs(c["Velocities"] - a["Velocities"]).max() / np.abs(a["Velocities"]).max()
    print(f"2 threads against the serial build: velocities {dv:.2e}")
    assert dv < 1e-10
    for key in b:
        assert np.array_equal(b[key], c[key]), key


@pytest.mark.parametrize("method", ["sph", "mfm"])
def test_drop_on_a_wall_keeps_the_neutral_angle(tmp_path, method):
    """wall_drop at N = 24 to t = 1: the half-disc drop on the lower wall keeps a contact angle
    within 10 degrees of 90 (measured from the fitted circle: MFM 82.4, SPH 81.3; walls left out of
    the colour sums let it spread to 77.7 by t = 1 at N = 32), its Laplace jump within 12 % of
    sigma / R (measured -5.8 %, -7.0 %), and spurious speeds under 1.5 % of sigma / mu."""
    from benchmarks.runner import make_setup
    from benchmarks.scenes import wall_drop as scene

    setup = make_setup("wall_drop", method, N=24, dims=2, run_dir=str(tmp_path), tmax=1.0)
    write_particles(tmp_path / "ic.hdf5", scene.make_ic(setup))
    tags = {k: ",".join(str(x) for x in v) if isinstance(v, list) else v for k, v in scene.params(setup).items()}
    tags.update(InitCondFile=tmp_path / "ic.hdf5", OutputDir=tmp_path / "out", TimeLimitCPU=0, CpuTimeBetRestartFile=0,
                GravityAcceleration_X=0.0, GravityAcceleration_Y=0.0, GravityAcceleration_Z=0.0)  # the build has it
    (tmp_path / "params.txt").write_text("".join(f"{k} {v}\n" for k, v in tags.items()))
    proc = mpirun(1, binary(f"st_{method}2d_walls"), tmp_path / "params.txt", timeout=600)
    assert proc.returncode == 0, proc.stderr
    m = scene.measure(str(tmp_path / "out"), scene.SIGMA, scene.DYNAMIC_VISCOSITY)
    print(f"{method}: contact angle {m['contact_angle']:.1f}, Laplace jump {m['pressure_jump_rel_error']:+.3f}, "
          f"speed {m['max_speed_capillary']:.2e} sigma/mu")
    assert abs(m["contact_angle_error_deg"]) < 10.0
    assert abs(m["pressure_jump_rel_error"]) < 0.12
    assert m["max_speed_capillary"] < 0.015


@pytest.mark.parametrize("method", ["sph", "mfm"])
def test_dry_run_leaves_the_walls_out(tmp_path, method):
    """--dry-run on the resting channel: the neighbour numbers are the fluid's alone, so their mean
    lies between their min and max (dividing the fluid's sum by all particles, walls included, gave
    a mean of 13.8 against a min of 33.4), and the time-step limits are the fluid's: walls moving at
    u = 1 (a tenth of the sound speed, which would shorten a wall's acoustic step by 9 %) leave the
    acoustic and viscous limits exactly as with resting walls."""
    import json

    reports = []
    for u_wall in (0.0, 1.0):
        run = tmp_path / f"u{u_wall:g}"
        run.mkdir()
        p = poiseuille.make(16, 2, 1.5, 7)
        p.vel[p.wall == 1, 0] = u_wall
        write_particles(run / "ic.hdf5", p)
        text = params_text(run / "out", run / "ic.hdf5", 1.0, 0.5,
                           [(poiseuille.RHO0, SOUND_SPEED, 1.0, poiseuille.NU * poiseuille.RHO0)], BoxSize=p.box_size,
                           GravityAcceleration_X=0.0, GravityAcceleration_Y=0.0, GravityAcceleration_Z=0.0,
                           MaxSizeTimestep=0.1)
        (run / "params.txt").write_text(text)
        proc = mpirun(1, binary(CONFIGS[method]), run / "params.txt", "--dry-run", timeout=120)
        assert proc.returncode == 0, proc.stderr
        reports.append(json.loads(proc.stdout))
        nb = reports[-1]["neighbours"]
        print(f"{method}, walls at u = {u_wall:g}: neighbours {nb}, limits {reports[-1]['dt_limits']}")
        assert nb["min"] <= nb["mean"] <= nb["max"]
    for limit in ("acoustic", "viscous"):  # the acceleration limit sees the moving walls' shear on the fluid
        assert reports[0]["dt_limits"][limit] == reports[1]["dt_limits"][limit]
