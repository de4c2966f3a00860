"""The dam-break scene (benchmarks/scenes/dam_break/) on a tiny tank, both methods, with walls,
gravity, two phases (density ratio 833) and surface tension: no fluid particle leaves the tank,
the fluid's momentum changes by M g t less the impulse given to the walls (to round-off), the
water keeps its area, the front runs between the gate and the Ritter bound 1 + 2T and near the
experiment's; and the scene's pieces (hydrostatic IC, the front and height measures) against
exact answers."""

import math

import numpy as np
import pytest

from benchmarks.runner import make_setup
from benchmarks.scenes import dam_break as scene
from ics.gizmo_hdf5 import write_particles
from tests.cbuild import mpirun
from tests.engine_run import binary, tank_wall_surfaces, wall_momentum_error

N_TINY = 6
"""Particles across the column: 1512 particles in all, a few seconds per run."""
T_TINY = 1.0
"""End of the tiny runs in T = t sqrt(2 g / a)."""

PROBE_T0_TOLERANCE = 1e-4
"""The wall probe at t = 0 against the IC's exact hydrostatic pressure, relative to the gauge, from
the engine's first snapshot (its own density sums next to the wall): measured 7.6e-6 for both
methods at N = 6, the fit's curvature error (the IC's masses are rho / omega of its lattice)."""


def run_tiny(tmp_path, method, surface_tension):
    """Run the scene at N_TINY to T_TINY; return (outdir, IC particles)."""
    setup = make_setup("dam_break", method, N=N_TINY, dims=2, run_dir=str(tmp_path), tmax=T_TINY * scene.time_scale(),
                       surface_tension=surface_tension)
    p = scene.make_ic(setup)
    write_particles(tmp_path / "ic.hdf5", p)
    tags = {k: ",".join(str(x) for x in v) if isinstance(v, list) else v for k, v in scene.params(setup).items()}
    tags.update(InitCondFile=tmp_path / "ic.hdf5", OutputDir=tmp_path / "out", TimeLimitCPU=0, CpuTimeBetRestartFile=0)
    (tmp_path / "params.txt").write_text("".join(f"{k} {v}\n" for k, v in tags.items()))
    config = f"st_{method}2d_walls" if surface_tension else f"{method}2d_walls"
    proc = mpirun(1, binary(config), tmp_path / "params.txt", timeout=600)
    assert proc.returncode == 0, proc.stderr + proc.stdout[-2000:]
    return tmp_path / "out", p


@pytest.mark.parametrize("method, surface_tension", [("sph", False), ("mfm", False), ("sph", True), ("mfm", True)])
def test_tiny_dam_break(tmp_path, method, surface_tension):
    """N = 6 to T = 1: no fluid particle's centre passes a wall surface by a quarter spacing (the
    first wall sites lie a quarter to a half spacing beyond it) in any snapshot; the
    momentum balance against the wall force holds to 1e-12 of sum m|u|; the water's area
    sum m / rho stays within 2 % (Mach 0.1: density changes ~1 %); the front has left the gate
    (Z > 1.1) and is behind the shallow-water (Ritter) front 1 + 2T and within 15 % of Martin &
    Moyce's 1.22 at T = 0.84 (measured: SPH 1.333, MFM 1.233, the presence front moving in
    steps of dx = a/6; momentum 3.2e-15 and 6.6e-15 of sum m|u|). With surface tension the
    CSF force is not pairwise, so the balance holds to its discretisation error only: under 1e-2
    of sum m|u| (measured 1.9e-3 SPH, 2.2e-3 MFM). Before the walls' colour-gradient volume was
    1/omega (walls_volume; m / rho made a wall mirroring air 833 times too large) SPH blew up at
    T = 0.15 and MFM's fluid gained 3.3 sum m|u| of momentum, its water climbing the walls."""
    from analysis.snapshot import list_snapshots, read_snapshot

    out, p = run_tiny(tmp_path, method, surface_tension)
    g = p.geometry
    x_lo, x_hi, y_lo, y_hi = tank_wall_surfaces(g)
    x_wall, y_wall = (x_lo, x_hi), (y_lo, y_hi)
    area0 = None
    for path in list_snapshots(out):
        s = read_snapshot(path)
        fluid = s["WallFlag"] == 0
        x, y = s["Coordinates"][fluid, 0], s["Coordinates"][fluid, 1]
        qx, qy = 0.25 * g["dx"], 0.25 * g["dy"]  # a quarter spacing: the first wall sites are 0.25-0.5 beyond
        assert x.min() > x_wall[0] - qx and x.max() < x_wall[1] + qx, path
        assert y.min() > y_wall[0] - qy and y.max() < y_wall[1] + qy, path
        water = fluid & (s["CompositionType"] == scene.WATER)
        area = float((s["Masses"][water] / s["Density"][water]).sum())
        area0 = area0 or area
        assert abs(area / area0 - 1.0) < 0.02, (path, area / area0)
    assert abs(area0 / (2 * scene.A**2) - 1.0) < 0.02  # the column is a x 2a
    steps, err = wall_momentum_error(np.loadtxt(out / "conservation.txt"), (0.0, -scene.GRAVITY))
    m = scene.analyse(str(out))
    T, Z = np.array(m["series"]["T"]), np.array(m["series"]["Z"])
    z_exp = scene.FRONT_Z[1]
    z_sim = float(np.interp(scene.FRONT_T[1], T, Z))
    print(f"{method}: {steps} steps, momentum balance {err:.2e} of sum m|u|; front Z = {z_sim:.3f} at T = 0.84 "
          f"(experiment {z_exp}), {Z[-1]:.3f} at T = {T[-1]:.2f}; largest air speed {m['max_speed_air']:.2f} m/s")
    print(f"{method}: wall probe at t = 0 {m['probe_pressure_t0']:.4f} of the head, "
          f"{m['probe_pressure_t0_error']:+.2e} of the exact gauge")
    assert err < (1e-2 if surface_tension else 1e-12)
    assert abs(m["probe_pressure_t0_error"]) < PROBE_T0_TOLERANCE
    assert 1.1 < Z[-1] < 1.0 + 2.0 * T[-1]
    assert abs(z_sim / z_exp - 1.0) < 0.15


def test_ic_is_the_exact_hydrostatic_column():
    """The IC's densities give the hydrostatic pressures: in the water column p(y) against an RK4
    integration of dp/dz = rho(p) g down from the column's top to 1e-9 of the head, and against
    the incompressible p_top + rho0 g (2a - y) within the Tait EOS's compressibility (measured
    1.3e-3 of the head at the bottom); the air's pressure at the column's top p0 + rho_air g depth."""
    p = scene.make(10, 2, 1.5, 7)
    g = p.geometry
    fluid = p.wall == 0
    water = fluid & (p.phase == scene.WATER)
    assert water.sum() == 10 * scene.water_rows(10)
    rho = p.mass * scene.RHO[0] / p.mass[p.wall == 1][0]  # masses rho / omega, the walls' rho_water / omega
    B = scene.RHO[0] * scene.SOUND_SPEED[0] ** 2 / scene.GAMMA[0]
    pressure = scene.P0 + B * ((rho[water] / scene.RHO[0]) ** scene.GAMMA[0] - 1.0)
    h = p.pos[water, 1] - g["y_lo"]
    p_top = scene.tait_column(scene.AIR, scene.P0, g["y_hi"] - g["y_lo"] - 2 * scene.A)
    head = scene.RHO[0] * scene.GRAVITY * 2 * scene.A
    assert np.abs(pressure - (p_top + scene.RHO[0] * scene.GRAVITY * (2 * scene.A - h))).max() < 2e-3 * head
    for hk, pk in zip(h, pressure):  # RK4 from the top, 400 steps
        depth, q = 2 * scene.A - hk, p_top
        dz = depth / 400
        for _ in range(400):
            k1 = scene.GRAVITY * scene.tait_density(scene.WATER, q)
            k2 = scene.GRAVITY * scene.tait_density(scene.WATER, q + 0.5 * dz * k1)
            k3 = scene.GRAVITY * scene.tait_density(scene.WATER, q + 0.5 * dz * k2)
            k4 = scene.GRAVITY * scene.tait_density(scene.WATER, q + dz * k3)
            q += dz * (k1 + 2 * k2 + 2 * k3 + k4) / 6.0
        assert abs(pk - q) < 1e-9 * head
    assert abs(p_top - scene.P0 - scene.RHO[1] * scene.GRAVITY * (g["y_hi"] - g["y_lo"] - 2 * scene.A)) < 1e-2


def test_front_and_height_of_the_ic_are_the_column():
    """On the IC the measures give Z = 1 and H = 1 exactly (the column presence), and the
    extremes the outermost sites (a - dx/4 and 2a - dy/2); a water particle moved ahead of the
    front, alone, does not move the presence front but moves the largest x."""
    N = 10
    p = scene.make(N, 2, 1.5, 7)
    g = p.geometry
    # the area m / rho of a lattice site is dx dy
    snap = {"Coordinates": p.pos, "WallFlag": p.wall, "CompositionType": p.phase, "Masses": p.mass,
            "Density": p.mass / (g["dx"] * g["dy"])}
    walls = scene.tank_walls(snap)
    assert abs(walls[0] - (g["x_lo"] - 0.25 * g["dx"])) < 1e-12 and abs(walls[1] - g["y_lo"]) < 1e-12
    front, height, front_max, height_max, second = scene.front_and_height(snap, walls)
    assert abs(front / scene.A - 1.0) < 1e-12 and abs(height / (2 * scene.A) - 1.0) < 1e-12
    assert abs(second / (2 * scene.A) - 1.0) < 1e-12
    assert abs(front_max - (scene.A - 0.25 * g["dx"])) < 1e-12
    assert abs(height_max - (2 * scene.A - 0.5 * g["dy"])) < 1e-12
    water = np.flatnonzero((p.wall == 0) & (p.phase == scene.WATER))
    snap["Coordinates"] = p.pos.copy()
    snap["Coordinates"][water[0]] = [walls[0] + 3 * scene.A, walls[1] + 0.5 * g["dy"], 0.0]
    front2, _, front_max2, _, _ = scene.front_and_height(snap, walls)
    assert front2 == front and abs(front_max2 - 3 * scene.A) < 1e-12


def test_errors_against_the_data_points():
    """errors(): a simulated series equal to the data 5 % high gives a largest and RMS error of
    5 % over the points up to t_max, and None for points beyond the run's end."""
    t = np.array(scene.FRONT_T)
    z = 1.05 * np.array(scene.FRONT_Z)
    largest, rms, per_point = scene.errors(t[:10], z[:10], scene.FRONT_T, scene.FRONT_Z, scene.FRONT_T_MAX)
    assert abs(largest - 0.05) < 1e-12 and abs(rms - 0.05) < 1e-12
    assert per_point[10:] == [None] * 5
    assert math.isclose(scene.time_scale() ** 2 * 2 * scene.GRAVITY, scene.A)


@pytest.mark.parametrize("method", ["sph", "mfm"])
def test_free_slip_walls_let_a_uniform_stream_slide(tmp_path, method):
    """BOX_BND_FREE_SLIP: the channel's fluid streaming along its walls at U = 0.1 a keeps its
    momentum by t = 0.5 (the walls take no shear: measured loss SPH 4e-6, MFM 9e-7) where the
    no-slip build loses 14 % (SPH) and 15 % (MFM). MFM's wall faces solve their Riemann
    problem along the wall's normal, so the stream meets no pressure drag (along the pair's
    direction they braked it by 37 %)."""
    from benchmarks.scenes import poiseuille
    from tests.engine_run import params_text

    losses = {}
    for config in (f"{method}2d_walls_slip", f"{method}2d_walls"):
        run = tmp_path / config
        run.mkdir()
        p = poiseuille.make(16, 2, 1.5, 7)
        p.vel[p.wall == 0, 0] = 1.0
        write_particles(run / "ic.hdf5", p)
        text = params_text(run / "out", run / "ic.hdf5", 0.5, 0.5, [(1.0, 10.0, 1.0, 0.01)], BoxSize=p.box_size,
                           GravityAcceleration_X=0.0, GravityAcceleration_Y=0.0, GravityAcceleration_Z=0.0,
                           MaxSizeTimestep=0.1)
        (run / "params.txt").write_text(text)
        proc = mpirun(1, binary(config), run / "params.txt", timeout=600)
        assert proc.returncode == 0, proc.stderr
        cons = np.loadtxt(run / "out" / "conservation.txt")
        losses[config] = 1.0 - cons[-1, 4] / cons[0, 4]
    print(f"{method}: momentum lost by t = 0.5: {losses}")
    assert abs(losses[f"{method}2d_walls_slip"]) < 1e-4 and losses[f"{method}2d_walls"] > 0.05


def test_wall_probe_reads_the_hydrostatic_column_and_linear_fields():
    """The wall probe's fit is exact for a linear pressure field (any gradient, 1e-12 of the head)
    and on the IC's exact Tait pressures gives the hydrostatic pressure at PROBE_Y a above the floor
    (probe_reference: the air's and water's Tait columns, within 2e-3 of the head of the incompressible
    p0 + rho_air g h_air + rho_w g 1.75 a) within 1e-5 of the gauge (the curvature rho g^2/c^2 over
    2 dx); the scatter of a smooth series is zero and of an alternating +-e one 0.8 e."""
    N = 10
    p = scene.make(N, 2, 1.5, 7)
    g = p.geometry
    rho = p.mass * scene.RHO[0] / p.mass[p.wall == 1][0]
    gamma = np.where(p.phase == scene.WATER, scene.GAMMA[0], scene.GAMMA[1])
    rho0 = np.where(p.phase == scene.WATER, scene.RHO[0], scene.RHO[1])
    c = np.where(p.phase == scene.WATER, scene.SOUND_SPEED[0], scene.SOUND_SPEED[1])
    pressure = scene.P0 + rho0 * c**2 / gamma * ((rho / rho0) ** gamma - 1.0)
    snap = {"Coordinates": p.pos, "WallFlag": p.wall, "Pressure": pressure}
    walls = (g["x_lo"] - 0.25 * g["dx"], g["y_lo"], g["dx"], g["dy"])
    y_hi = scene.tank_top(snap)
    assert abs(y_hi - g["y_hi"]) < 1e-12
    ref = scene.probe_reference(g["y_lo"], y_hi)
    head = scene.RHO[0] * scene.GRAVITY * 2 * scene.A
    air = scene.RHO[1] * scene.GRAVITY * (y_hi - g["y_lo"] - 2 * scene.A)
    incompressible = scene.P0 + air + scene.RHO[0] * scene.GRAVITY * 1.75 * scene.A
    assert abs(ref - incompressible) < 2e-3 * head  # the Tait EOS's compressibility
    assert abs(scene.probe_pressure(snap, walls) - ref) < 1e-5 * (ref - scene.P0)  # measured 2.4e-6
    x_p = np.array([walls[0], g["y_lo"] + scene.PROBE_Y * scene.A])
    snap["Pressure"] = 5.0e3 + 7.0e4 * (p.pos[:, 0] - x_p[0]) - 3.0e4 * (p.pos[:, 1] - x_p[1])
    assert abs(scene.probe_pressure(snap, walls) - 5.0e3) < 1e-12 * head
    T = np.linspace(0.0, 3.0, 31)
    assert scene.probe_scatter(T, 0.5 + 0.1 * T, 3.0) == pytest.approx(0.0, abs=1e-15)
    e = 1e-2 * (-1.0) ** np.arange(31)
    assert scene.probe_scatter(T, 0.5 + e, 3.0) == pytest.approx(0.8e-2, rel=1e-12)  # e less its 5-mean e/5
