"""The dam break's measures: the tank's walls, the front and the wall height per snapshot, their
errors against Martin & Moyce (1952), and the pressure at a probe on the wall behind the column
(benchmarks.scenes.dam_break)."""

import math

import numpy as np

from .ic import (AIR, P0, PROBE_RADIUS, PROBE_Y, RHO, WATER, A, FRONT_T, FRONT_T_MAX, FRONT_Z, GRAVITY, HEIGHT_H,
                 HEIGHT_TAU, HEIGHT_TAU_MAX, tait_column, time_scale)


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


def tank_top(snap):
    """Return the top wall surface y_hi: half-way between the fluid's highest row and the lowest
    wall row above it (as tank_walls finds the floor)."""
    pos, wall = snap["Coordinates"], snap["WallFlag"] != 0
    y_fluid = pos[~wall, 1].max()
    return float(0.5 * (y_fluid + pos[wall & (pos[:, 1] > y_fluid), 1].min()))


def probe_pressure(snap, walls):
    """Return the pressure (Pa) at the probe on the wall behind the column, PROBE_Y a above the floor:
    c0 of the weighted least-squares fit p = c0 + c.(x - x_probe) to the fluid particles within
    PROBE_RADIUS dx (weights (1 - r^2/R^2)^2), exact for a linear pressure field whatever the
    particles' arrangement on the wall's one side; NaN with fewer than 3 particles."""
    x_lo, y_lo, dx, _ = walls
    fluid = snap["WallFlag"] == 0
    d = snap["Coordinates"][fluid, :2] - np.array([x_lo, y_lo + PROBE_Y * A])
    R = PROBE_RADIUS * dx
    near = (d**2).sum(axis=1) < R * R
    if near.sum() < 3:
        return math.nan
    w = 1.0 - (d[near] ** 2).sum(axis=1) / R**2  # the square root of the weight
    M = np.column_stack([np.ones(near.sum()), d[near]]) * w[:, None]
    coef, *_ = np.linalg.lstsq(M, snap["Pressure"][fluid][near] * w, rcond=None)
    return float(coef[0])


def probe_reference(y_lo, y_hi):
    """Return the exact hydrostatic pressure (Pa) at the probe at t = 0: the air's Tait column from
    p0 at the tank's top y_hi down to the column's top (2a above the floor y_lo), then the water's
    down to the probe."""
    p_surface = tait_column(AIR, P0, y_hi - y_lo - 2.0 * A)
    return float(tait_column(WATER, p_surface, 2.0 * A - PROBE_Y * A))


def series(outdir):
    """Return the per-snapshot arrays t (s), front, height, front_max_x, height_max_y (m) and the
    largest air speed (m/s) of each snapshot, plus the walls' (x_lo, y_lo, dx, dy)."""
    from analysis.snapshot import list_snapshots, read_snapshot

    paths = list_snapshots(outdir)
    if len(paths) < 2:
        raise ValueError(f"{outdir}: need at least 2 snapshots, found {len(paths)}")
    walls = y_hi = None
    rows = []
    for path in paths:
        snap = read_snapshot(path)
        walls = walls or tank_walls(snap)
        y_hi = y_hi or tank_top(snap)
        air = (snap["WallFlag"] == 0) & (snap["CompositionType"] == AIR)
        speed_air = float(np.sqrt((snap["Velocities"][air] ** 2).sum(axis=1)).max())
        rows.append((snap["time"],) + front_and_height(snap, walls) + (speed_air, probe_pressure(snap, walls)))
    names = ("t", "front", "height", "front_max_x", "height_max_y", "height_second", "max_speed_air", "probe")
    out = {n: np.array(col) for n, col in zip(names, zip(*rows))}
    out["probe_reference"] = probe_reference(walls[1], y_hi)
    return out, walls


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


def probe_scatter(T, P, T_max, width=5):
    """Return the RMS over the snapshots with T <= T_max of P less its running mean over `width`
    snapshots (the ends left out): the probe's snapshot-to-snapshot noise, in P's units; None with
    too few snapshots."""
    use = np.flatnonzero(np.asarray(T) <= T_max)
    if len(use) < width + 2 or not np.all(np.isfinite(P[use])):
        return None
    q = P[use]
    mean = np.convolve(q, np.ones(width) / width, mode="valid")
    return float(np.sqrt(np.mean((q[width // 2: len(q) - width // 2] - mean) ** 2)))


def analyse(outdir, setup=None):
    """Return front_position_error, height_error (and their RMS, the extremes' versions, per-point
    errors), the series in the experiment's variables, the largest air speed, and the wall probe:
    P = (p - p0) / (rho_w g 2a) per snapshot, its t = 0 value against the exact hydrostatic one
    (probe_pressure_t0_error, relative to the gauge p_ref - p0) and its scatter (probe_scatter)."""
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
    head = RHO[WATER] * GRAVITY * 2.0 * A
    P = (s["probe"] - P0) / head
    out["probe_pressure_t0"] = float(P[0])
    out["probe_pressure_t0_error"] = float((s["probe"][0] - s["probe_reference"]) / (s["probe_reference"] - P0))
    out["probe_pressure_scatter"] = probe_scatter(T, P, FRONT_T_MAX)
    out["series"] = {"T": T.tolist(), "Z": Z.tolist(), "H": H.tolist(), "Z_max_x": Z_max.tolist(),
                     "H_max_y": H_max.tolist(), "H_second_column": H_second.tolist(),
                     "max_speed_air": s["max_speed_air"].tolist(), "P_probe": P.tolist()}
    out["wall_surfaces"] = {"x_lo": walls[0], "y_lo": walls[1], "dx": walls[2], "dy": walls[3]}
    return out
