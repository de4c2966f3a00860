"""Dam break: a water column collapsing in air in a closed tank (2D, SI units; walls, gravity and
surface tension; docs/walls.md), against Martin & Moyce (1952).

Reference: J. C. Martin & W. J. Moyce 1952, "Part IV. An experimental study of the collapse of
liquid columns on a rigid horizontal plane", Phil. Trans. R. Soc. Lond. A 244, 312-324,
doi:10.1098/rsta.1952.0006; the case n^2 = 2 (a column of width a and height 2a) with
a = 2.25 in = 0.05715 m. The numbers below are the paper's Tables 2 and 6 as tabulated in the
validation scripts of the open-source Ocellaris CFD code; they agree within ~3 % with independent
digitisations of the paper's Fig. 3 (PySPH's example data for a = 2.25 in).
  surge front    Z = x_front / a        against T   = t sqrt(2 g / a)   (FRONT_T, FRONT_Z)
  column height  H = height / (2 a)     against tau = t sqrt(g / a)     (HEIGHT_TAU, HEIGHT_H)
The experiment's gate is withdrawn in a finite time, which delays the early front against an
instantaneous release; the comparison here uses the paper's times unshifted.

Set-up: the column (N particles across a, 2a high, hexagonal lattice) stands at the left wall of a
tank of length L = 6a - 2 wall layers and the same height (the engine's box is square), the rest
filled with air, walls all round (no-slip; the viscous wall term is negligible at these Reynolds
numbers). Water: rho0 = 1000 kg/m^3, mu = 1.0e-3 Pa s, Tait gamma 7, artificial sound speed
a_w = 20 m/s = 13 sqrt(2 g 2a) (Mach <= 0.1 at the Ritter front speed 2 sqrt(g 2a) = 2.1 m/s,
density changes <= 1 %). Air: rho0 = 1.2 kg/m^3 (density ratio 833), mu = 1.8e-5 Pa s, gamma 1.4,
artificial sound speed 60 m/s, which sets the time step (three times the water's steps; the real
340 m/s would cost 17 times). The air's stiffness B = rho_air a_air^2 / 1.4 = 3086 Pa is 2.75
times the column's head rho g 2a = 1121 Pa; with a_air = 20 m/s (B = 343 Pa, under the head) the
air at the column's foot is crushed and the run blows up within T = 0.2 (MFM, N = 10: the sum of
m|u| 30 times the physical one). The background pressure p0 = B_air makes the air's Tait EOS the
adiabatic p = p0 (rho / rho0)^1.4, positive for every density.
Both fluids start at rest in hydrostatic balance (the exact Tait column, as ics.hydrostatic),
the water's pressure at the column's top being the air's there; at t = 0 the gate is gone.
Surface tension: sigma = 0.0728 N/m (water-air); its Bond number rho g a^2 / sigma = 440, so it
hardly matters for the front, but the scene exercises walls, two phases and surface tension
together.

Metrics (analyse): per snapshot the front Z and the wall height H, measured two ways:
  * column presence (the metric): the water's area sum(m / rho) per column of width dx; the front
    is the right end of the run of columns from the left wall that hold at least half a particle's
    area each (one empty column inside the run is bridged), the height is the first column's
    water area over dx;
  * extremes (reported): the largest x of any water particle's centre, the largest y of the
    water's centres in the first column;
  * the second column's water area over dx (reported, height_error_second_column): a film one
    particle thick that stays on the wall (see docs/walls.md) fills the first column only.
front_position_error = max |Z_sim(T) - Z_exp| / Z_exp over the points with T <= 3 (Z_sim linear
between snapshots), height_error likewise over the points with tau <= 3.1 (the 3.06 point
included); the RMS of each too; the largest air speed over the run (relative to 2 sqrt(g 2a)).
Command line: python -m analysis dam_break RUN_DIR [RUN_DIR2 ...] [--figure PNG]
"""

import argparse
import json
import math
import os
import sys

import numpy as np

from ics.gizmo_hdf5 import SI_UNITS
from ics.kernels import support_radius
from ics.walls import lattice_particles, wall_layers, walled_hex_box

from .. import timestep
from . import capillary

# ---- the experiment --------------------------------------------------------------------------
A = 0.05715
"""Column width a (m): 2.25 in, Martin & Moyce's n^2 = 2 case (height 2a)."""
GRAVITY = 9.81
"""g (m/s^2), pointing down (-y)."""
FRONT_T = (0.41, 0.84, 1.19, 1.43, 1.63, 1.83, 1.98, 2.20, 2.32, 2.51, 2.65, 2.83, 2.98, 3.11, 3.33)
"""Martin & Moyce Table 2, n^2 = 2: dimensionless time T = t sqrt(2 g / a) of the front points."""
FRONT_Z = (1.11, 1.22, 1.44, 1.67, 1.89, 2.11, 2.33, 2.56, 2.78, 3.00, 3.22, 3.44, 3.67, 3.89, 4.11)
"""Surge front Z = x_front / a at FRONT_T (x from the wall behind the column)."""
HEIGHT_TAU = (0.56, 0.77, 0.93, 1.08, 1.28, 1.46, 1.66, 1.84, 2.00, 2.21, 2.45, 2.70, 3.06, 3.44, 4.20, 5.25,
              7.40)
"""Martin & Moyce Table 6, n^2 = 2: dimensionless time tau = t sqrt(g / a) of the height points."""
HEIGHT_H = (0.94, 0.89, 0.83, 0.78, 0.72, 0.67, 0.61, 0.56, 0.50, 0.44, 0.39, 0.33, 0.28, 0.22, 0.17, 0.11, 0.06)
"""Residual column height at the wall H = height / (2 a) at HEIGHT_TAU."""
FRONT_T_MAX = 3.0
"""front_position_error covers the front points with T <= FRONT_T_MAX (the issue's range)."""
HEIGHT_TAU_MAX = 3.1
"""height_error covers the height points with tau <= HEIGHT_TAU_MAX (to 3.06)."""

# ---- the fluids (SI) -------------------------------------------------------------------------
WATER, AIR = 0, 1
"""CompositionType of water and air."""
RHO = (1000.0, 1.2)
"""Reference densities rho0 (kg/m^3): density ratio 833."""
SOUND_SPEED = (20.0, 60.0)
"""Artificial sound speeds (m/s): water 13 sqrt(2 g 2a); the air's stiffness above the column's head."""
GAMMA = (7.0, 1.4)
"""Tait exponents of water and air."""
MU = (1.0e-3, 1.8e-5)
"""Dynamic viscosities (Pa s) of water and air at 20 C."""
SIGMA = 0.0728
"""Water-air surface tension (N/m)."""
P0 = RHO[AIR] * SOUND_SPEED[AIR] ** 2 / GAMMA[AIR]
"""Background pressure (Pa): the air's Tait stiffness B, so that the air's pressure is p0 (rho/rho0)^1.4."""

# ---- the tank --------------------------------------------------------------------------------
BOX_OVER_A = 3
"""Box side over 2a: the box is 6a square (tank length 6a less the two wall bands, >= 5a)."""
DEFAULT_N = 20
"""Default particles across the column width a."""
T_END = 3.5
"""Default end time in T = t sqrt(2 g / a)."""
SNAPSHOT_DT = 0.1
"""Snapshot interval in T."""
UNITS = SI_UNITS
"""Metres, kilograms, seconds."""
COURANT = 0.25
"""Acoustic Courant factor."""
MIN_STEP_FRACTION = 1e-2
"""MinSizeTimestep as a fraction of the acoustic step at rest: a run whose step collapses stops."""


def time_scale():
    """Return sqrt(a / (2 g)) (s): t = T time_scale()."""
    return math.sqrt(A / (2.0 * GRAVITY))


DEFAULT_TMAX = T_END * time_scale()
"""Default end time (s): T = 3.5."""


# ---- initial conditions ------------------------------------------------------------------------
def water_rows(N):
    """Return the (even) number of lattice rows in the column's height 2a: close to equilateral cells."""
    return 2 * int(round(2.0 * N / math.sqrt(3.0)))


def geometry(N, hdx, kernel):
    """Return (pos, wall, geom) of the tank: a hexagonal lattice of column spacing a / N and row
    spacing 2a / water_rows(N), in a square box of side 6a; geom adds a, N and the water's rows."""
    n_w = water_rows(N)
    dy = 2.0 * A / n_w
    rows = BOX_OVER_A * n_w
    dx_guess = dy * 2.0 / math.sqrt(3.0)
    H = support_radius(kernel, 2, hdx, math.sqrt(dx_guess * dy))  # as walled_hex_box computes it
    nw, nwx = wall_layers(H, dy), wall_layers(H, dx_guess)
    cols = 2 * BOX_OVER_A * N
    pos, wall, geom = walled_hex_box(rows - 2 * nw, nw, (rows - 2 * nw) * dy, hdx, kernel,
                                     n_fluid_cols=cols - 2 * nwx, wall_x=True)
    assert abs(geom["dx"] * N / A - 1.0) < 1e-12 and abs(geom["box_size"] / (2 * BOX_OVER_A * A) - 1.0) < 1e-12
    geom.update(a=A, N=N, water_rows=n_w)
    return pos, wall, geom


def tait_column(phase, p_top, depth):
    """Return the pressure at `depth` (m, array) below a point of pressure p_top in one phase, exact
    for the Tait EOS: d(p - p0 + B)/dz = g rho0 ((p - p0 + B) / B)^(1/gamma)."""
    rho0, gamma = RHO[phase], GAMMA[phase]
    B = rho0 * SOUND_SPEED[phase] ** 2 / gamma
    P_top = p_top - P0 + B
    e = 1.0 - 1.0 / gamma
    P = (P_top**e + e * GRAVITY * rho0 * B ** (-1.0 / gamma) * np.asarray(depth, float)) ** (1.0 / e)
    return P - B + P0


def tait_density(phase, p):
    """Return rho(p) of the phase's Tait EOS."""
    B = RHO[phase] * SOUND_SPEED[phase] ** 2 / GAMMA[phase]
    return RHO[phase] * ((np.asarray(p, float) - P0 + B) / B) ** (1.0 / GAMMA[phase])


def make(N, dims, hdx, kernel):
    """Return the tank `Particles`: the water column (phase 0) at the left wall, air (phase 1)
    elsewhere, at rest in hydrostatic balance (p = p0 at the tank's top)."""
    if dims != 2:
        raise ValueError("dam_break: the scene is 2D (dims = 2)")
    pos, wall, geom = geometry(N, hdx, kernel)
    p = lattice_particles(pos, wall, geom, 1.0, kernel)  # masses 1 / omega, then times rho
    fluid = wall == 0
    x = pos[:, 0] - geom["x_lo"]
    h = pos[:, 1] - geom["y_lo"]
    water = fluid & (x < A - 0.1 * geom["dx"]) & (h < 2.0 * A - 0.1 * geom["dy"])  # sites, not round-off
    p.phase[fluid & ~water] = AIR
    depth_air = geom["y_hi"] - pos[:, 1]
    p_air = tait_column(AIR, P0, np.clip(depth_air, 0.0, None))
    p_surface = tait_column(AIR, P0, geom["y_hi"] - geom["y_lo"] - 2.0 * A)
    p_water = tait_column(WATER, p_surface, np.clip(2.0 * A - h, 0.0, None))
    rho = np.where(water, tait_density(WATER, p_water), tait_density(AIR, p_air))
    p.mass[fluid] *= rho[fluid]
    p.mass[~fluid] *= RHO[WATER]
    p.units = UNITS
    p.geometry = geom
    return p


# ---- the benchmark scene -------------------------------------------------------------------------
def flags(setup):
    """Config.sh flags: viscosity, surface tension (unless switched off), gravity, walls. SPH keeps the
    paper's pressure force (16): with SPH_DENSITY_WEIGHTED_PRESSURE the run blows up by T = 0.3
    (N = 10, without surface tension too; air at 120 m/s). Option free_slip (--set free_slip=true):
    free-slip walls, SPH only."""
    slip = ["BOX_BND_FREE_SLIP"] if getattr(setup, "free_slip", False) else []  # SPH only (hydro/mfm/mfm_wall.h)
    return capillary.flags(setup) + ["GRAVITY_UNIFORM", "BOX_BND_PARTICLES"] + slip


def acoustic_step(N):
    """Return the engine's acoustic limit on the IC lattice at rest (s): the air's sound speed."""
    return timestep.acoustic(COURANT, A / N, max(SOUND_SPEED))


def params(setup):
    """Parameter-file tags of the tank."""
    geom = geometry(setup.N, setup.hdx, setup.kernel)[2]
    tags = {
        "TimeBegin": 0.0,
        "TimeMax": setup.tmax,
        "TimeBetSnapshot": SNAPSHOT_DT * time_scale(),
        "CourantFac": COURANT,
        "MaxSizeTimestep": 1e-3,
        "MinSizeTimestep": MIN_STEP_FRACTION * acoustic_step(setup.N),
        "BoxSize": geom["box_size"],
        "DesNumNgb": 0,
        "BackgroundPressure": P0,
        "PhaseReferenceDensity": list(RHO),
        "PhaseSoundSpeed": list(SOUND_SPEED),
        "PhasePolytropicIndex": list(GAMMA),
        "PhaseDynamicViscosity": list(MU),
        "GravityAcceleration_X": 0.0,
        "GravityAcceleration_Y": -GRAVITY,
        "GravityAcceleration_Z": 0.0,
    }
    if capillary.surface_tension_on(setup):
        tags["SurfaceTensionCoeff"] = SIGMA
    return tags


def make_ic(setup):
    """The tank of make()."""
    return make(setup.N, setup.dims, setup.hdx, setup.kernel)


# ---- analysis ----------------------------------------------------------------------------------
def tank_walls(snap):
    """Return (x_lo, y_lo, dx, dy): the left and bottom wall surfaces (half-way between the outer
    fluid row or column and the wall's) and the lattice spacings, from a snapshot's wall particles."""
    if "WallFlag" not in snap:
        raise ValueError("dam_break: the snapshot has no WallFlag dataset (a build without BOX_BND_PARTICLES?)")
    pos, wall = snap["Coordinates"], snap["WallFlag"] != 0
    y_wall = np.unique(np.round(pos[wall, 1], 12))
    dy = float(np.min(np.diff(y_wall)))
    x_wall = np.unique(np.round(pos[wall, 0], 12))
    dx = 2.0 * float(np.min(np.diff(x_wall)))  # the shifted rows put sites at dx / 2
    fluid_x, fluid_y = pos[~wall, 0], pos[~wall, 1]
    left = wall & (pos[:, 0] < fluid_x.min())
    # the left wall surface: a quarter spacing left of the lowest x of the fluid's unshifted rows
    x_lo = float(fluid_x.min()) - 0.25 * dx if left.any() else 0.0
    y_lo = 0.5 * (fluid_y.min() + pos[wall & (pos[:, 1] < fluid_y.min()), 1].max())
    return x_lo, float(y_lo), dx, dy


def front_and_height(snap, walls):
    """Return the snapshot's (front, height, front_max_x, height_max_y, height_second) in m (module
    docstring; height_second: the water's area in the second column [dx, 2dx) over dx)."""
    x_lo, y_lo, dx, dy = walls
    water = (snap["WallFlag"] == 0) & (snap["CompositionType"] == WATER)
    x = snap["Coordinates"][water, 0] - x_lo
    y = snap["Coordinates"][water, 1] - y_lo
    area = snap["Masses"][water] / snap["Density"][water]
    n_bins = int(np.ceil(max(x.max(), 0.0) / dx)) + 2
    column = np.bincount(np.clip((x / dx).astype(int), 0, None), weights=area, minlength=n_bins) / dx
    full = column >= 0.5 * dy
    k = 0
    while k < n_bins and (full[k] or (k + 1 < n_bins and full[k + 1])):
        k += 1
    first = x < dx
    return (k * dx, float(column[0]), float(x.max()), float(y[first].max()) if first.any() else 0.0,
            float(column[1]))


def series(outdir):
    """Return the per-snapshot arrays t (s), front, height, front_max_x, height_max_y (m) and the
    largest air speed (m/s) of each snapshot, plus the walls' (x_lo, y_lo, dx, dy)."""
    from analysis.snapshot import list_snapshots, read_snapshot

    paths = list_snapshots(outdir)
    if len(paths) < 2:
        raise ValueError(f"{outdir}: need at least 2 snapshots, found {len(paths)}")
    walls = None
    rows = []
    for path in paths:
        snap = read_snapshot(path)
        walls = walls or tank_walls(snap)
        air = (snap["WallFlag"] == 0) & (snap["CompositionType"] == AIR)
        speed_air = float(np.sqrt((snap["Velocities"][air] ** 2).sum(axis=1)).max())
        rows.append((snap["time"],) + front_and_height(snap, walls) + (speed_air,))
    names = ("t", "front", "height", "front_max_x", "height_max_y", "height_second", "max_speed_air")
    return {n: np.array(col) for n, col in zip(names, zip(*rows))}, walls


def errors(t_sim, value_sim, t_exp, value_exp, t_max):
    """Return (largest, RMS) relative error of value_sim (linear in t_sim) at the points t_exp <= t_max
    that the run reached, and the per-point relative errors (None where not reached)."""
    per_point = []
    for t, v in zip(t_exp, value_exp):
        per_point.append(float(np.interp(t, t_sim, value_sim) / v - 1.0) if t <= t_sim[-1] + 1e-12 else None)
    used = [e for t, e in zip(t_exp, per_point) if t <= t_max and e is not None]
    if not used:
        return None, None, per_point
    return float(np.max(np.abs(used))), float(np.sqrt(np.mean(np.square(used)))), per_point


def analyse(outdir, setup=None):
    """Return front_position_error, height_error (and their RMS, the extremes' versions, per-point
    errors), the series in the experiment's variables, and the largest air speed."""
    s, walls = series(outdir)
    T = s["t"] / time_scale()
    tau = s["t"] * math.sqrt(GRAVITY / A)
    Z, H = s["front"] / A, s["height"] / (2.0 * A)
    Z_max, H_max = s["front_max_x"] / A, s["height_max_y"] / (2.0 * A)
    out = {"time": float(s["t"][-1]), "T_final": float(T[-1])}
    out["front_position_error"], out["front_position_rms"], out["front_errors"] = errors(
        T, Z, FRONT_T, FRONT_Z, FRONT_T_MAX)
    out["height_error"], out["height_rms"], out["height_errors"] = errors(tau, H, HEIGHT_TAU, HEIGHT_H,
                                                                          HEIGHT_TAU_MAX)
    out["front_position_error_max_x"], _, _ = errors(T, Z_max, FRONT_T, FRONT_Z, FRONT_T_MAX)
    out["height_error_max_y"], _, _ = errors(tau, H_max, HEIGHT_TAU, HEIGHT_H, HEIGHT_TAU_MAX)
    H_second = s["height_second"] / (2.0 * A)
    out["height_error_second_column"], _, _ = errors(tau, H_second, HEIGHT_TAU, HEIGHT_H, HEIGHT_TAU_MAX)
    out["front_final"] = float(Z[-1])
    ritter = 2.0 * math.sqrt(GRAVITY * 2.0 * A)
    out["max_speed_air"] = float(s["max_speed_air"].max())
    out["max_speed_air_rel"] = out["max_speed_air"] / ritter
    out["series"] = {"T": T.tolist(), "Z": Z.tolist(), "H": H.tolist(), "Z_max_x": Z_max.tolist(),
                     "H_max_y": H_max.tolist(), "H_second_column": H_second.tolist(), "max_speed_air": s["max_speed_air"].tolist()}
    out["wall_surfaces"] = {"x_lo": walls[0], "y_lo": walls[1], "dx": walls[2], "dy": walls[3]}
    return out


# ---- figures -----------------------------------------------------------------------------------
def figure(runs, path):
    """Draw front Z(T) and wall height H(tau) of `runs` [(label, metrics)] against the experiment
    into path; return path."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4))
    ax1.plot(FRONT_T, FRONT_Z, "ko", label="Martin & Moyce 1952")
    ax2.plot(HEIGHT_TAU, HEIGHT_H, "ko", label="Martin & Moyce 1952")
    for label, m in runs:
        s = m["series"]
        tau = np.array(s["T"]) / math.sqrt(2.0)
        line = ax1.plot(s["T"], s["Z"], "-", label=f"{label} (column presence)")[0]
        ax1.plot(s["T"], s["Z_max_x"], ":", color=line.get_color(), label=f"{label} (largest x)")
        ax2.plot(tau, s["H"], "-", color=line.get_color(), label=f"{label} (first column)")
        ax2.plot(tau, s["H_second_column"], "--", color=line.get_color(), label=f"{label} (second column)")
    ax1.axvline(FRONT_T_MAX, color="0.7", lw=0.8)
    ax2.axvline(HEIGHT_TAU_MAX, color="0.7", lw=0.8)
    ax1.set(xlabel=r"$T = t\sqrt{2g/a}$", ylabel=r"$Z = x_{front}/a$", title="surge front")
    ax2.set(xlabel=r"$\tau = t\sqrt{g/a}$", ylabel=r"$H = h_{wall}/2a$", title="column height at the wall",
            xlim=(0, max(4.0, max(float(np.max(m["series"]["T"])) / math.sqrt(2.0) for _, m in runs))))
    ax1.legend(fontsize=7)
    ax2.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def figure_particles(runs, path, T_show=(1.0, 2.0, 3.0)):
    """Draw the water and the air's speed at T_show for each run [(label, outdir)] into path."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from analysis.snapshot import list_snapshots, read_snapshot

    fig, axes = plt.subplots(len(runs), len(T_show), figsize=(4 * len(T_show), 2.2 * len(runs) + 0.4),
                             squeeze=False)
    for row, (label, outdir) in enumerate(runs):
        paths = list_snapshots(outdir)
        times = []
        for p in paths:
            with __import__("h5py").File(p, "r") as f:
                times.append(float(f["Header"].attrs["Time"]) / time_scale())
        for col, T in enumerate(T_show):
            ax = axes[row][col]
            snap = read_snapshot(paths[int(np.argmin(np.abs(np.array(times) - T)))])
            x_lo, y_lo, _, _ = tank_walls(snap)
            pos, fluid = snap["Coordinates"], snap["WallFlag"] == 0
            water = fluid & (snap["CompositionType"] == WATER)
            ax.scatter((pos[water, 0] - x_lo) / A, (pos[water, 1] - y_lo) / A, s=1, c="tab:blue", lw=0)
            ax.plot(np.interp(T, FRONT_T, FRONT_Z, left=np.nan, right=np.nan), 0.0, "k^")
            ax.set(xlim=(0, 5), ylim=(0, 2.2), aspect="equal", title=f"{label}, T = {snap['time'] / time_scale():.2f}")
            ax.tick_params(labelsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def compare_figures(runs, fig_dir):
    """The comparison figures of `runs` [(label, outdir, metrics)]: the front and height against the
    experiment, and the water at T = 1, 2, 3. Returns [(caption, png path)]."""
    front = figure([(label, m) for label, _, m in runs], os.path.join(fig_dir, "dam_break_front_height.png"))
    shots = figure_particles([(label, outdir) for label, outdir, _ in runs],
                             os.path.join(fig_dir, "dam_break_water.png"))
    return [("Surge front Z(T) and column height at the wall H(tau) against Martin & Moyce (1952), n^2 = 2",
             front), ("The water at T = 1, 2, 3 (the triangle: the experiment's front)", shots)]


def main(argv=None):
    """Print the metrics of each OUTDIR as JSON (the series left out); --figure draws them all."""
    parser = argparse.ArgumentParser(prog="python -m analysis dam_break")
    parser.add_argument("outdirs", nargs="+", help="run OutputDirs holding snapshot_NNN.hdf5 (two: both methods)")
    parser.add_argument("--figure", help="PNG of the front and height of every run against the experiment")
    parser.add_argument("--labels", help="comma-separated labels of the runs in the figure")
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    args.outdirs = [os.path.join(d, "output") if os.path.isdir(os.path.join(d, "output")) else d for d in args.outdirs]
    labels = args.labels.split(",") if args.labels else args.outdirs
    results = []
    for outdir in args.outdirs:
        m = analyse(outdir)
        results.append(m)
        print(json.dumps({outdir: {k: v for k, v in m.items() if k != "series"}}, indent=2))
    if args.figure:
        figure(list(zip(labels, results)), args.figure)
    return 0


if __name__ == "__main__":
    sys.exit(main())
