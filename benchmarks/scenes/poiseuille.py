"""Body-force-driven Poiseuille channel from rest between no-slip walls (2D, code units): the
velocity profile against the transient series solution (docs/walls.md; BOX_BND_PARTICLES,
GRAVITY_UNIFORM).

A channel of width L between two resting walls, periodic along x, driven by the body force g along
x. The fluid starts at rest; the velocity is (Morris, Fox & Zhu 1997, eq. 22)

    u(y, t) = g/(2 nu) y (L - y) - sum_{n odd} 4 g L^2 / (nu pi^3 n^3) sin(n pi y / L) exp(-n^2 pi^2 nu t / L^2),

with y from the lower wall surface; at steady state u_max = g L^2 / (8 nu) on the axis.
N is the number of particle rows across the channel.

Analysis: python -m analysis poiseuille RUN_DIR [--nu 0.1] [--g 0.08]  (prints JSON). The wall
surfaces are found in the first snapshot (analysis.walls.wall_surfaces); y is measured from the
lower one. The metric profile_l2_error is the relative L2 error
sqrt(sum (u - u_exact)^2 / sum u_exact^2) over the fluid particles, per snapshot and at the last
one (the steady state for the scene's TimeMax).
"""

import argparse
import json
import sys

import numpy as np

from analysis.snapshot import list_snapshots, read_snapshot
from analysis.walls import wall_surfaces
from benchmarks import timestep
from ics.walls import lattice_particles, walled_hex_box

WIDTH = 1.0
"""Channel width L (length)."""
RHO0 = 1.0
"""Density (mass / length**2)."""
NU = 0.1
"""Kinematic viscosity nu = mu / rho0 (length**2 / time)."""
U_MAX = 0.1
"""Steady centre-line speed g L^2 / (8 nu) (length / time)."""
DEFAULT_N = 32
"""Default particle rows across the channel."""
DEFAULT_TMAX = 8.0
"""Default end time: 0.8 L^2 / nu, where the slowest mode is down to exp(-pi^2 0.8) = 4e-4 (steady)."""
SOUND_SPEED = 10.0
"""Artificial sound speed a: Mach 0.01 at the centre-line speed (at a = 1 the resting lattice is unstable)."""
SPH_VISCOUS_STEP_FRACTION = 0.4
"""SPH's largest step as a fraction of the engine's viscous limit 0.125 h^2 / nu (h = 1.5 dx). At
N = 64, whose acoustic step is 0.8 of the limit, uncapped SPH is unstable within t = 0.5 (its velocity
grows to 5 times the steady one); at N = 32 (0.4) it is stable, and the cap leaves N = 16 and 32 at
their acoustic steps. Not the walls' stiffness: SPH's wall viscous term has the bulk's largest rate
(docs/walls.md), so the engine's wall-shortened limit (src/timestep.h) leaves SPH alone. MFM needs no
cap: the engine shortens the limit where its wall faces take the no-slip slope at half a spacing."""
ANALYSIS_PARAMS = (("--g", "GravityAcceleration_X"),)
"""Options of `python -m analysis poiseuille` that default to the run's params.txt (option, tag)."""


# ---------------------------------------------------------------- initial conditions and theory

def body_force():
    """Return g (length / time**2) that drives the channel to U_MAX."""
    return 8.0 * NU * U_MAX / WIDTH**2


def velocity(y, t, g=None, nu=NU, L=WIDTH, terms=200):
    """Return the transient Poiseuille u(y, t) (y from the lower wall surface; 0 outside [0, L])."""
    g = body_force() if g is None else g
    y = np.asarray(y, dtype=float)
    u = g / (2.0 * nu) * y * (L - y)
    n = np.arange(1, 2 * terms, 2)[:, None]
    u = u - (4.0 * g * L**2 / (nu * np.pi**3 * n**3) * np.sin(n * np.pi * y / L)
             * np.exp(-(n**2) * np.pi**2 * nu * t / L**2)).sum(axis=0)
    return np.where((y >= 0) & (y <= L), u, 0.0)


def make(N, dims, hdx, kernel):
    """Return the channel `Particles`: N fluid rows at rest between wall rows of one support each."""
    if dims != 2:
        raise ValueError("poiseuille: the channel is 2D (dims = 2)")
    pos, wall, geom = walled_hex_box(N, None, WIDTH, hdx, kernel)
    p = lattice_particles(pos, wall, geom, RHO0, kernel)
    p.geometry = geom
    return p


def channel_geometry(N, hdx, kernel):
    """Return the geometry dict of make(N, ...) (box_size, y_lo, y_hi, ...)."""
    return walled_hex_box(N, None, WIDTH, hdx, kernel)[2]


# ---------------------------------------------------------------- the run

def flags(setup):
    """Config.sh flags: viscosity, the body force and wall particles."""
    return ["VISCOSITY", "GRAVITY_UNIFORM", "BOX_BND_PARTICLES"]


def params(setup):
    """Parameter-file tags of the channel."""
    geom = channel_geometry(setup.N, setup.hdx, setup.kernel)
    max_step = 0.01
    if setup.method == "sph":
        viscous = float(timestep.viscous((geom["dx"] * geom["dy"]) ** 0.5, NU))
        max_step = min(max_step, SPH_VISCOUS_STEP_FRACTION * viscous)
    return {
        "TimeBegin": 0.0,
        "TimeMax": setup.tmax,
        "TimeBetSnapshot": 0.5,
        "CourantFac": 0.25,
        "MaxSizeTimestep": max_step,
        "MinSizeTimestep": 0.0,
        "BoxSize": geom["box_size"],
        "DesNumNgb": 0,
        "BackgroundPressure": 0.0,
        "PhaseReferenceDensity": [RHO0],
        "PhaseSoundSpeed": [SOUND_SPEED],
        "PhasePolytropicIndex": [1.0],
        "PhaseDynamicViscosity": [NU * RHO0],
        "GravityAcceleration_X": body_force(),
        "GravityAcceleration_Y": 0.0,
        "GravityAcceleration_Z": 0.0,
    }


def make_ic(setup):
    """The channel of make()."""
    return make(setup.N, setup.dims, setup.hdx, setup.kernel)


def analyse(outdir, setup):
    """profile_l2_error at the end (steady) and per snapshot, centre-line speed against g L^2/(8 nu)."""
    return measure(outdir, NU, body_force())


# ---------------------------------------------------------------- analysis

def profile_error(snap, y_lo, width, g, nu):
    """Return the relative L2 error of the fluid's u_x against the series at the snapshot's time."""
    fluid = snap["WallFlag"] == 0
    y = snap["Coordinates"][fluid, 1] - y_lo
    u = snap["Velocities"][fluid, 0]
    exact = velocity(y, snap["time"], g=g, nu=nu, L=width)
    norm = np.sqrt((exact**2).sum())
    return float(np.sqrt(((u - exact) ** 2).sum()) / norm) if norm > 0 else float("nan")


def measure(outdir, nu, g):
    """Return profile_l2_error (last snapshot), its history per snapshot time, and the channel."""
    snaps = [read_snapshot(path) for path in list_snapshots(outdir)]
    if len(snaps) < 2:
        raise ValueError(f"{outdir}: need at least 2 snapshots, found {len(snaps)}")
    y_lo, y_hi = wall_surfaces(snaps[0], "poiseuille")
    width = y_hi - y_lo
    times = [s["time"] for s in snaps[1:]]
    errors = [profile_error(s, y_lo, width, g, nu) for s in snaps[1:]]
    last = snaps[-1]
    fluid = last["WallFlag"] == 0
    steady = g * width**2 / (8.0 * nu)
    return {
        "profile_l2_error": errors[-1],
        "profile_l2_error_times": times,
        "profile_l2_errors": errors,
        "centre_speed": float(last["Velocities"][fluid, 0].max()),
        "centre_speed_steady": steady,
        "max_cross_speed": float(np.abs(last["Velocities"][fluid, 1]).max()),
        "channel_width": width,
    }


def main(argv=None):
    """Print the Poiseuille metrics of OUTDIR as JSON."""
    parser = argparse.ArgumentParser(prog="python -m analysis poiseuille")
    parser.add_argument("outdir", help="run OutputDir holding snapshot_NNN.hdf5")
    parser.add_argument("--nu", type=float, default=0.1, help="kinematic viscosity mu / rho0")
    parser.add_argument("--g", type=float, default=0.08, help="body force along the channel")
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    print(json.dumps(measure(args.outdir, args.nu, args.g), indent=2))
    return 0
