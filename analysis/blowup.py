"""Whether a run blew up: the kinetic-energy growth of an unforced run (shared by
benchmarks.stability's classifier and the drop analyses, so that no benchmark reports a period
from a run that blew up, even when the engine exited 0).

The scenes it judges have no forcing. A run's kinetic energy can only fall, apart from what
its initial state releases early on: the lattice drop's staircase surface and its discrete
Laplace balance release energy in the first oscillations (at sigma = 10, N = 32 the drop's KE
rises to ~25 x KE(0)). So for a drop the reference is the first quarter of the run: growth is
the largest KE over the second half over the largest over the first quarter; for a wave
without such a release it is KE(0). Above KE_GROWTH_FACTOR the run is unstable.
"""

import os
import warnings

import numpy as np

from .snapshot import read_conservation

KE_GROWTH_FACTOR = 1.5
"""Kinetic-energy growth: the peak above this times the reference (KE(0), or the drop's
first-quarter peak); the stability benchmark's quick runs not flagged otherwise stay below 1.35."""
UNSTABLE = "kinetic-energy growth"
"""The reason recorded for a run whose kinetic energy grew."""


def kinetic_energy_growth(time, ekin, reference="initial"):
    """Return the kinetic-energy growth factor of a run (None when too short or at rest):
    reference "initial": max(KE) / KE(0); "first quarter": the largest KE over the second half
    of the run over the largest over its first quarter."""
    time, ekin = np.asarray(time), np.asarray(ekin)
    if len(time) < 4 or time[-1] <= time[0]:
        return None
    if reference == "initial":
        return float(ekin.max() / ekin[0]) if ekin[0] > 0.0 else None
    span = time[-1] - time[0]
    early = ekin[time <= time[0] + 0.25 * span]
    late = ekin[time >= time[0] + 0.5 * span]
    return float(late.max() / early.max()) if early.max() > 0.0 else None


def energy_verdict(time, ekin, reference="first quarter"):
    """Return {"ke_growth", "unstable", "instability"} of a kinetic-energy series: unstable True
    (instability UNSTABLE) when the growth exceeds KE_GROWTH_FACTOR, False when not, None (and
    instability saying why) when the series is too short to tell; non-finite energies are unstable."""
    ekin = np.asarray(ekin, float)
    if ekin.size and not np.all(np.isfinite(ekin)):
        return {"ke_growth": None, "unstable": True, "instability": "non-finite kinetic energy"}
    growth = kinetic_energy_growth(time, ekin, reference)
    if growth is None:
        return {"ke_growth": None, "unstable": None, "instability": "kinetic energy series too short or zero"}
    bad = growth > KE_GROWTH_FACTOR
    return {"ke_growth": growth, "unstable": bool(bad), "instability": UNSTABLE if bad else None}


def read_conservation_quietly(outdir):
    """read_conservation without numpy's warning for a table with no rows (a run that failed at step 0)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        return read_conservation(outdir)


def run_verdict(outdir, reference="first quarter"):
    """Return energy_verdict of the run in OutputDir `outdir` from its conservation.txt;
    unstable None (instability saying so) when there is no conservation.txt to judge by."""
    if not os.path.exists(os.path.join(outdir, "conservation.txt")):
        return {"ke_growth": None, "unstable": None, "instability": f"no conservation.txt in {outdir}"}
    table = read_conservation_quietly(outdir)
    return energy_verdict(table["time"], table["kinetic_energy"], reference)
