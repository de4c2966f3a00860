"""Shear-wave decay: amplitude per snapshot and its exponential decay rate.

Command line: python -m analysis shear_wave OUTDIR [--mu 0.01] [--rho0 1]  (prints JSON)
"""

import argparse
import json
import sys

import numpy as np

from .snapshot import list_snapshots, read_snapshot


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


def analyse(outdir, mu, rho0):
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
    print(json.dumps(analyse(args.outdir, args.mu, args.rho0), indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
