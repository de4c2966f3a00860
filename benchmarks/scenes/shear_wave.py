"""Viscous shear wave: decay rate of u_x = U sin(k y) against nu k**2 (code units).

The wave decays as exp(-nu k**2 t), k = 2 pi / L, nu = mu / rho0.

In 2D the particles sit on a hexagonal lattice with rows along x (N per row): on a
square lattice at h/dx = 1.5 the paper's SPH viscosity (17) is 14.5 % weak whatever
N, a lattice-quadrature error of its r_x^2 r_y^2 moment (0.9976 of exact on the
hexagonal lattice). In 3D the lattice is Cartesian (8.8 % weak for SPH at h/dx 1.5).
Masses are calibrated so that the kernel-summed density is exactly rho0.

Analysis: python -m analysis shear_wave RUN_DIR [--mu 0.01] [--rho0 1]  (prints JSON)
"""

import argparse
import json
import sys

import numpy as np

from analysis.snapshot import list_snapshots, read_snapshot
from ics.lattice import calibrate_masses, hexagonal_lattice, lattice

BOX_SIZE = 1.0
"""Box side L (length)."""
RHO0 = 1.0
"""Uniform density (mass / length**dims)."""
AMPLITUDE = 1e-3
"""Velocity amplitude U (length / time)."""
DEFAULT_N = 32
"""Default particles per side."""
DEFAULT_TMAX = 1.0
"""Default end time; the wave decays by exp(-nu k**2) ~ 0.67 by then."""
SOUND_SPEED = 10.0
"""Artificial sound speed a (length/time): Mach number U/a = 1e-4."""
DYNAMIC_VISCOSITY = 0.01
"""mu (mass / (length time)); nu = mu / rho0 = 0.01."""
ANALYSIS_PARAMS = (("--mu", "PhaseDynamicViscosity"), ("--rho0", "PhaseReferenceDensity"))
"""Options of `python -m analysis shear_wave` that default to the run's params.txt (option, tag)."""


# ---------------------------------------------------------------- initial conditions

def wavenumber():
    """Return k = 2 pi / L (1 / length)."""
    return 2.0 * np.pi / BOX_SIZE


def make(N, dims, hdx, kernel):
    """Return the shear-wave `Particles`: u_x = U sin(k y), one phase, at rest density rho0."""
    if dims == 2:
        p = hexagonal_lattice(N, BOX_SIZE, RHO0, hdx, kernel)
    else:
        p = calibrate_masses(lattice(N, dims, BOX_SIZE, RHO0, hdx, kernel), RHO0, kernel)
    p.vel[:, 0] = AMPLITUDE * np.sin(wavenumber() * p.pos[:, 1])
    return p


# ---------------------------------------------------------------- the run

def flags(setup):
    """Config.sh flags: physical viscosity."""
    return ["VISCOSITY"]


def params(setup):
    """Parameter-file tags of the shear wave."""
    return {
        "TimeBegin": 0.0,
        "TimeMax": setup.tmax,
        "TimeBetSnapshot": 0.05,
        "CourantFac": 0.25,
        "MaxSizeTimestep": 0.01,
        "MinSizeTimestep": 0.0,
        "BoxSize": BOX_SIZE,
        "DesNumNgb": 0,
        # p0 = 0: with p0 > 0 a lattice under SPH's (p_i + p_j) force has a shear
        # stiffness that swamps the viscous decay (decay rate -0.43 at p0 = 10)
        "BackgroundPressure": 0.0,
        "PhaseReferenceDensity": [RHO0],
        "PhaseSoundSpeed": [SOUND_SPEED],
        "PhasePolytropicIndex": [1.0],
        "PhaseDynamicViscosity": [DYNAMIC_VISCOSITY],
    }


def make_ic(setup):
    """The shear-wave lattice of make()."""
    return make(setup.N, setup.dims, setup.hdx, setup.kernel)


def analyse(outdir, setup):
    """decay_rate, decay_rate_theory, decay_rate_rel_error (rates in 1/time)."""
    result = measure(outdir, DYNAMIC_VISCOSITY, RHO0)
    keys = ("decay_rate", "decay_rate_theory", "decay_rate_rel_error")
    return {key: result[key] for key in keys}


# ---------------------------------------------------------------- analysis

def amplitude(snap):
    """Return A = 2 sum(m u_x sin(k y)) / sum(m), k = 2 pi / BoxSize (velocity units)."""
    k = 2.0 * np.pi / snap["box_size"]
    m = snap["Masses"]
    ux = snap["Velocities"][:, 0]
    y = snap["Coordinates"][:, 1]
    return float(2.0 * np.sum(m * ux * np.sin(k * y)) / np.sum(m))


def amplitude_history(outdir):
    """Return (times, amplitudes) of every snapshot in OutputDir `outdir`."""
    snaps = [read_snapshot(path) for path in list_snapshots(outdir)]
    if len(snaps) < 2:
        raise ValueError(f"{outdir}: need at least 2 snapshots, found {len(snaps)}")
    return np.array([s["time"] for s in snaps]), np.array([amplitude(s) for s in snaps])


def fit_decay_rate(times, amplitudes):
    """Return the rate r (1/time) of the least-squares fit log A = log A0 - r t."""
    if np.any(np.asarray(amplitudes) <= 0):
        raise ValueError("shear-wave amplitude <= 0: the wave is not decaying monotonically")
    slope, _ = np.polyfit(np.asarray(times), np.log(amplitudes), 1)
    return float(-slope)


def theory_rate(mu, rho0, box_size):
    """Return nu k**2 (1/time), nu = mu / rho0, k = 2 pi / box_size."""
    return (mu / rho0) * (2.0 * np.pi / box_size) ** 2


def measure(outdir, mu, rho0):
    """Return decay_rate, decay_rate_theory, decay_rate_rel_error and the history."""
    times, amps = amplitude_history(outdir)
    box = read_snapshot(list_snapshots(outdir)[0])["box_size"]
    rate = fit_decay_rate(times, amps)
    theory = theory_rate(mu, rho0, box)
    return {
        "decay_rate": rate,
        "decay_rate_theory": theory,
        "decay_rate_rel_error": (rate - theory) / theory,
        "times": times.tolist(),
        "amplitudes": amps.tolist(),
    }


def main(argv=None):
    """Print the shear-wave metrics of OUTDIR as JSON."""
    parser = argparse.ArgumentParser(prog="python -m analysis shear_wave")
    parser.add_argument("outdir", help="run OutputDir holding snapshot_NNN.hdf5")
    parser.add_argument("--mu", type=float, default=0.01, help="dynamic viscosity")
    parser.add_argument("--rho0", type=float, default=1.0, help="reference density")
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    print(json.dumps(measure(args.outdir, args.mu, args.rho0), indent=2))
    return 0
