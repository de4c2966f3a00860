"""A drop resting on a wall at the neutral (90 degree) contact angle (2D, code units;
BOX_BND_PARTICLES, SURFACE_TENSION): the contact angle measured from the particles, the Laplace
jump and the spurious speeds (docs/walls.md).

The channel of the poiseuille scene (walls below and above, periodic in x, N rows across the
width L), with a half disc of radius RADIUS of phase 0 sitting on the lower wall surface in
phase 1 of the same density. Walls mirror the fluid's colour (docs/walls.md), which makes 90
degrees the equilibrium contact angle, so the half disc is the equilibrium shape: a drop of
curvature 1/R and Laplace jump sigma / R (2D).

Analysis: python -m analysis wall_drop RUN_DIR [--sigma 1] [--mu 0.05]  (prints JSON). Per
snapshot: a circle fitted (algebraic least squares, Kasa 1976) to the drop's interface particles
(phase 0 with a phase-1 particle within 1.5 spacings) gives the centre height y_c above the wall
surface and the radius R_f; the contact angle, measured inside the drop, is
theta = 90 + asin(y_c / R_f) degrees (a half disc: 90). The Laplace jump is the mean pressure of
the drop's particles farther than one support H inside the circle minus that of the outer phase's
farther than H outside it, against sigma / R_f. The metrics average the snapshots of the second
half of the run (the drop's capillary oscillation is damped by then); max_speed is the largest
|u| there, relative to the capillary speed sigma / mu too.
"""

import argparse
import json
import sys

import numpy as np

from analysis.snapshot import list_snapshots, read_snapshot
from analysis.walls import wall_surfaces
from ics.walls import lattice_particles, walled_hex_box

WIDTH = 1.0
"""Channel width L, wall surface to wall surface (length)."""
RADIUS = 0.3
"""Radius R of the half disc (length)."""
RHO0 = 1.0
"""Density of both phases (mass / length**2)."""
DEFAULT_N = 32
"""Default particle rows across the channel."""
DEFAULT_TMAX = 2.0
"""Default end time: 12 capillary times sqrt(rho R^3 / sigma)."""
SIGMA = 1.0
"""Surface tension coefficient (force / length in 2D)."""
DYNAMIC_VISCOSITY = 0.05
"""mu of both phases: the Ohnesorge number mu / sqrt(rho sigma R) = 0.09 damps the drop's oscillation."""
SOUND_SPEED = 10.0
"""Sound speed of both phases: the Laplace jump sigma / R is 3 % of rho a^2."""
ANALYSIS_PARAMS = (("--sigma", "SurfaceTensionCoeff"), ("--mu", "PhaseDynamicViscosity"))
"""Options of `python -m analysis wall_drop` that default to the run's params.txt (option, tag)."""


# ---------------------------------------------------------------- initial conditions

def make(N, dims, hdx, kernel):
    """Return the `Particles`: the half-disc drop (phase 0) on the lower wall in phase 1, at rest."""
    if dims != 2:
        raise ValueError("wall_drop: the scene is 2D (dims = 2)")
    pos, wall, geom = walled_hex_box(N, None, WIDTH, hdx, kernel)
    p = lattice_particles(pos, wall, geom, RHO0, kernel)
    centre = np.array([0.5 * geom["box_size"], geom["y_lo"]])
    r = np.hypot(pos[:, 0] - centre[0], pos[:, 1] - centre[1])
    p.phase[(wall == 0) & (r >= RADIUS)] = 1
    p.geometry = geom
    return p


def geometry(N, hdx, kernel):
    """Return the geometry dict of make(N, ...)."""
    return walled_hex_box(N, None, WIDTH, hdx, kernel)[2]


# ---------------------------------------------------------------- the run

def flags(setup):
    """Config.sh flags: viscosity, surface tension and wall particles."""
    return ["VISCOSITY", "SURFACE_TENSION", "BOX_BND_PARTICLES"]


def params(setup):
    """Parameter-file tags of the drop on the wall."""
    geom = geometry(setup.N, setup.hdx, setup.kernel)
    return {
        "TimeBegin": 0.0,
        "TimeMax": setup.tmax,
        "TimeBetSnapshot": setup.tmax / 20.0,
        "CourantFac": 0.25,
        "MaxSizeTimestep": 0.01,
        "MinSizeTimestep": 0.0,
        "BoxSize": geom["box_size"],
        "DesNumNgb": 0,
        "BackgroundPressure": 0.0,
        "PhaseReferenceDensity": [RHO0, RHO0],
        "PhaseSoundSpeed": [SOUND_SPEED, SOUND_SPEED],
        "PhasePolytropicIndex": [1.0, 1.0],
        "PhaseDynamicViscosity": [DYNAMIC_VISCOSITY, DYNAMIC_VISCOSITY],
        "SurfaceTensionCoeff": SIGMA,
    }


def make_ic(setup):
    """The half-disc drop of make()."""
    return make(setup.N, setup.dims, setup.hdx, setup.kernel)


def analyse(outdir, setup):
    """contact_angle and its error from 90 degrees, the Laplace jump's relative error, max_speed."""
    result = measure(outdir, SIGMA, DYNAMIC_VISCOSITY)
    return {k: v for k, v in result.items() if not isinstance(v, list)}


# ---------------------------------------------------------------- analysis

def fit_circle(x, y):
    """Return (xc, yc, R) of the least-squares circle x^2 + y^2 + a x + b y + c = 0 through the points."""
    A = np.column_stack([x, y, np.ones_like(x)])
    rhs = -(x * x + y * y)
    a, b, c = np.linalg.lstsq(A, rhs, rcond=None)[0]
    xc, yc = -0.5 * a, -0.5 * b
    return xc, yc, float(np.sqrt(xc * xc + yc * yc - c))


def drop_state(snap, y_wall):
    """Return (contact angle in degrees, R_f, pressure jump, max speed) of one snapshot."""
    fluid = snap["WallFlag"] == 0
    pos = snap["Coordinates"][:, :2]
    phase = snap["CompositionType"]
    drop, outer = fluid & (phase == 0), fluid & (phase == 1)
    H = float(np.median(snap["SmoothingLength"]))
    spacing = H / 3.3  # H = 2.171 x 1.5 dx for the scene's Wendland C4 at h/dx = 1.5
    pd, po = pos[drop], pos[outer]
    near = np.zeros(len(pd), dtype=bool)
    for k in range(len(pd)):  # a few hundred particles: brute force
        near[k] = (((po - pd[k]) ** 2).sum(axis=1) < (1.5 * spacing) ** 2).any()
    xc, yc, R = fit_circle(pd[near, 0], pd[near, 1] - y_wall)
    theta = 90.0 + np.degrees(np.arcsin(np.clip(yc / R, -1.0, 1.0)))
    r = np.hypot(pos[:, 0] - xc, pos[:, 1] - y_wall - yc)
    inside = drop & (r < R - H)
    outside = outer & (r > R + H)
    if inside.sum() < 4 or outside.sum() < 4:
        raise ValueError("wall_drop: too few particles away from the interface to measure the pressure jump")
    jump = float(snap["Pressure"][inside].mean() - snap["Pressure"][outside].mean())
    speed = float(np.sqrt((snap["Velocities"][fluid] ** 2).sum(axis=1)).max())
    return float(theta), R, jump, speed


def measure(outdir, sigma, mu):
    """Return contact_angle (degrees), its error from 90, the Laplace jump and its relative error,
    and the largest speed, over the second half of the snapshots; the per-snapshot history too."""
    paths = list_snapshots(outdir)
    if len(paths) < 3:
        raise ValueError(f"{outdir}: need at least 3 snapshots, found {len(paths)}")
    snaps = [read_snapshot(p) for p in paths]
    y_wall = wall_surfaces(snaps[0], "wall_drop")[0]
    rows = [(s["time"],) + drop_state(s, y_wall) for s in snaps[1:]]
    t = np.array([r[0] for r in rows])
    late = t >= 0.5 * t[-1]
    theta = np.array([r[1] for r in rows])
    R = np.array([r[2] for r in rows])
    jump = np.array([r[3] for r in rows])
    speed = np.array([r[4] for r in rows])
    laplace = sigma / R
    return {
        "contact_angle": float(theta[late].mean()),
        "contact_angle_error_deg": float(theta[late].mean() - 90.0),
        "radius": float(R[late].mean()),
        "pressure_jump": float(jump[late].mean()),
        "pressure_jump_laplace": float(laplace[late].mean()),
        "pressure_jump_rel_error": float((jump[late] / laplace[late]).mean() - 1.0),
        "max_speed": float(speed[late].max()),
        "max_speed_capillary": float(speed[late].max() / (sigma / mu)),
        "times": t.tolist(),
        "contact_angles": theta.tolist(),
        "pressure_jumps": jump.tolist(),
    }


def main(argv=None):
    """Print the drop-on-a-wall metrics of OUTDIR as JSON."""
    parser = argparse.ArgumentParser(prog="python -m analysis wall_drop")
    parser.add_argument("outdir", help="run OutputDir holding snapshot_NNN.hdf5")
    parser.add_argument("--sigma", type=float, default=1.0, help="surface tension coefficient")
    parser.add_argument("--mu", type=float, default=0.05, help="dynamic viscosity of both phases")
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    print(json.dumps(measure(args.outdir, args.sigma, args.mu), indent=2))
    return 0
