"""Conservation drifts from conservation.txt (dimensionless)."""

import numpy as np

from .snapshot import read_conservation


def mass_drift(table):
    """Return max over steps of |M(t) - M(0)| / M(0)."""
    mass = table["mass"]
    return float(np.max(np.abs(mass - mass[0])) / mass[0])


def momentum_drift(table):
    """Return max over steps of |P(t) - P(0)| / sum(m |u|)(0), |.| the vector norm.

    The scale sum(m |u|) at the start is the momentum the particles could carry
    if all moved in one direction; if it is 0 the drift is 0 or inf.
    """
    p = np.stack([table["momentum_x"], table["momentum_y"], table["momentum_z"]], axis=1)
    change = float(np.max(np.linalg.norm(p - p[0], axis=1)))
    scale = float(table["sum_m_abs_u"][0])
    if scale == 0.0:
        return 0.0 if change == 0.0 else float("inf")
    return change / scale


def drifts(outdir):
    """Return {"mass_drift", "momentum_drift"} of the run in OutputDir `outdir`."""
    table = read_conservation(outdir)
    return {"mass_drift": mass_drift(table), "momentum_drift": momentum_drift(table)}
