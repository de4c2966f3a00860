"""Drop on a wall: the contact angle measured from the particles, the Laplace jump and the
spurious speeds.

Command line: python -m analysis wall_drop OUTDIR [--sigma 1] [--mu 0.05]  (prints JSON)

Per snapshot: a circle fitted (algebraic least squares, Kasa 1976) to the drop's interface
particles (phase 0 with a phase-1 particle within 1.5 spacings) gives the centre height y_c above
the wall surface and the radius R_f; the contact angle, measured inside the drop, is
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

from .snapshot import list_snapshots, read_snapshot


def wall_surface(snap):
    """Return the lower wall surface: half-way between the lowest fluid row and the wall row below."""
    if "WallFlag" not in snap:
        raise ValueError("wall_drop: the snapshot has no WallFlag dataset (a build without BOX_BND_PARTICLES?)")
    y = snap["Coordinates"][:, 1]
    wall = snap["WallFlag"] != 0
    lowest = y[~wall].min()
    return 0.5 * (lowest + y[wall & (y < lowest)].max())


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


def analyse(outdir, sigma, mu):
    """Return contact_angle (degrees), its error from 90, the Laplace jump and its relative error,
    and the largest speed, over the second half of the snapshots; the per-snapshot history too."""
    paths = list_snapshots(outdir)
    if len(paths) < 3:
        raise ValueError(f"{outdir}: need at least 3 snapshots, found {len(paths)}")
    snaps = [read_snapshot(p) for p in paths]
    y_wall = wall_surface(snaps[0])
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
    print(json.dumps(analyse(args.outdir, args.sigma, args.mu), indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
