"""Linear sound wave: L1 velocity error after one period (code units).

Lattice points x0 are moved to x = x0 + (delta / k) cos(k x0), so the number
density is rho0 (1 + delta sin(k x)) to first order in delta, and the velocity
is u_x = a delta sin(k x), the right-moving eigenvector of linear acoustics.

Analysis: python -m analysis sound_wave RUN_DIR [--a 1] [--delta 1e-4]  (prints JSON)
"""

import argparse
import json
import sys

import numpy as np

from analysis.snapshot import list_snapshots, read_snapshot
from ics.lattice import lattice

BOX_SIZE = 1.0
"""Box side L (length)."""
RHO0 = 1.0
"""Mean density (mass / length**dims)."""
SOUND_SPEED = 1.0
"""Sound speed a (length / time); with gamma = 1 it is the same at every density."""
DELTA = 1e-4
"""Relative density amplitude delta (dimensionless)."""
DEFAULT_N = 64
"""Default particles per side."""
DEFAULT_TMAX = BOX_SIZE / SOUND_SPEED
"""Default end time: one period L / a."""
ANALYSIS_PARAMS = (("--a", "PhaseSoundSpeed"),)
"""Options of `python -m analysis sound_wave` that default to the run's params.txt (option, tag)."""


# ---------------------------------------------------------------- initial conditions

def wavenumber():
    """Return k = 2 pi / L (1 / length)."""
    return 2.0 * np.pi / BOX_SIZE


def displaced_x(x0):
    """Return x0 + (delta / k) cos(k x0), wrapped into [0, L) (length)."""
    k = wavenumber()
    return np.mod(x0 + (DELTA / k) * np.cos(k * x0), BOX_SIZE)


def velocity_x(x, t=0.0):
    """Return the linear solution u_x = a delta sin(k (x - a t)) (length / time)."""
    return SOUND_SPEED * DELTA * np.sin(wavenumber() * (x - SOUND_SPEED * t))


def make(N, dims, hdx, kernel):
    """Return the sound-wave `Particles`: displaced N**dims lattice moving with the wave."""
    p = lattice(N, dims, BOX_SIZE, RHO0, hdx, kernel)
    p.pos[:, 0] = displaced_x(p.pos[:, 0])
    p.vel[:, 0] = velocity_x(p.pos[:, 0])
    return p


# ---------------------------------------------------------------- the run

def flags(setup):
    """Config.sh flags: none beyond the defaults (inviscid)."""
    return []


def params(setup):
    """Parameter-file tags of the sound wave (gamma = 1, so c = a at every density)."""
    return {
        "TimeBegin": 0.0,
        "TimeMax": setup.tmax,
        "TimeBetSnapshot": 0.25,
        "CourantFac": 0.25,
        "MaxSizeTimestep": 0.01,
        "MinSizeTimestep": 0.0,
        "BoxSize": BOX_SIZE,
        "DesNumNgb": 0,
        "BackgroundPressure": 1.0,
        "PhaseReferenceDensity": [RHO0],
        "PhaseSoundSpeed": [SOUND_SPEED],
        "PhasePolytropicIndex": [1.0],
    }


def make_ic(setup):
    """The displaced lattice of make()."""
    return make(setup.N, setup.dims, setup.hdx, setup.kernel)


def analyse(outdir, setup):
    """l1_error: relative L1 error of u_x at the last snapshot (dimensionless)."""
    result = measure(outdir, SOUND_SPEED, DELTA)
    return {"l1_error": result["l1_error"]}


# ---------------------------------------------------------------- analysis

def l1_error(snap, a, delta):
    """Return the relative L1 error of the velocity (dimensionless).

    mean over particles of |u_x - a delta sin(k (x - a t))|, divided by a delta,
    with k = 2 pi / BoxSize and t the snapshot time.
    """
    k = 2.0 * np.pi / snap["box_size"]
    x = snap["Coordinates"][:, 0]
    exact = a * delta * np.sin(k * (x - a * snap["time"]))
    return float(np.mean(np.abs(snap["Velocities"][:, 0] - exact)) / (a * delta))


def measure(outdir, a, delta):
    """Return {"l1_error", "time"} at the final snapshot of OutputDir `outdir`."""
    paths = list_snapshots(outdir)
    if not paths:
        raise ValueError(f"{outdir}: no snapshots")
    snap = read_snapshot(paths[-1])
    return {"l1_error": l1_error(snap, a, delta), "time": snap["time"]}


def main(argv=None):
    """Print the sound-wave L1 error of OUTDIR's last snapshot as JSON."""
    parser = argparse.ArgumentParser(prog="python -m analysis sound_wave")
    parser.add_argument("outdir", help="run OutputDir holding snapshot_NNN.hdf5")
    parser.add_argument("--a", type=float, default=1.0, help="sound speed")
    parser.add_argument("--delta", type=float, default=1e-4, help="relative amplitude")
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    print(json.dumps(measure(args.outdir, args.a, args.delta), indent=2))
    return 0
