"""The dam break's measures: the tank's walls, the front and the wall height per snapshot, their
errors against Martin & Moyce (1952) (benchmarks.scenes.dam_break)."""

import math

import numpy as np

from .ic import AIR, WATER, A, FRONT_T, FRONT_T_MAX, FRONT_Z, GRAVITY, HEIGHT_H, HEIGHT_TAU, HEIGHT_TAU_MAX, time_scale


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
