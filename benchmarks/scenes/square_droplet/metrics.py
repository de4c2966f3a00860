"""Square-droplet metrics (paper III-A): the Laplace jump of the relaxed drop, the spurious
speeds and the roundness, from a run's snapshots (analysis.interface: the drop's frame, interface
radii and pressure jump). Lengths, times and pressures in code units."""

import numpy as np

from analysis.interface import PRESSURE_MARGIN, equal_area_radius_of, max_speed, pressure_jump, radius_spread
from analysis.snapshot import list_snapshots, read_snapshot

T_EQUILIBRIUM = 0.4
"""Time from which the square droplet counts as relaxed (paper III-A)."""


def block_means(times, values, start, block):
    """Means of `values` over consecutive blocks of `block` time units from `start` (the times at
    or after it), each block with at least two snapshots. A snapshot belongs to the block its time
    falls in, times within 1e-6 of a block of an edge counting as on the edge: the output times
    of a run land on the edges only to round-off, and a snapshot at 0.6 - 1e-15 belongs with the
    one at 0.6 + 1e-15."""
    times, values = np.asarray(times, dtype=float), np.asarray(values, dtype=float)
    index = np.floor((times - start) / block + 1e-6).astype(int)
    keep = index >= 0
    blocks = [values[keep & (index == k)] for k in np.unique(index[keep])]
    return [float(b.mean()) for b in blocks if len(b) > 1]


def analyse_square(outdir, sigma, dims, radius=None, t_eq=T_EQUILIBRIUM, margin=PRESSURE_MARGIN, block=0.2):
    """Square-droplet metrics of a run's OutputDir.

    pressure_jump: mean over the snapshots with t >= t_eq of p_in - p_out (pressure_jump
    function); pressure_jump_final: the last snapshot's; pressure_jump_laplace: (d-1) sigma / R
    with R the equal-area (volume) radius of the drop in the first snapshot (the initial
    square's l/sqrt(pi) when l/dx is whole) unless `radius` is given; *_rel_error: (measured -
    Laplace) / Laplace; pressure_jump_block_std: the standard deviation of the means over
    blocks of `block` time units, relative to the Laplace jump (the slow wander that a single
    snapshot or a short window would show); max_spurious_speed: max |u| at the last snapshot
    (max_spurious_speed_window: over t >= t_eq); radius_spread: std/mean of the interface
    radius at the last snapshot; plus the time series.
    """
    paths = list_snapshots(outdir)
    R = equal_area_radius_of(read_snapshot(paths[0]), dims) if radius is None else radius
    laplace = (dims - 1) * sigma / R
    times, jumps, spreads, speeds = [], [], [], []
    counts = None
    for path in paths:
        snap = read_snapshot(path)
        jump, n_in, n_out, margin_used = pressure_jump(snap, dims, R, margin)
        times.append(snap["time"])
        jumps.append(jump)
        spreads.append(radius_spread(snap, dims))
        speeds.append(max_speed(snap, dims))
        counts = (n_in, n_out, margin_used)
    times, jumps = np.array(times), np.array(jumps)
    window = times >= t_eq - 1e-12
    if not window.any():
        raise ValueError(f"{outdir}: no snapshot at t >= {t_eq} (last at t = {times[-1]:.4g})")
    jump_mean = float(jumps[window].mean())
    means = block_means(times[window], jumps[window], t_eq, block)
    return {
        "pressure_jump": jump_mean,
        "pressure_jump_final": float(jumps[-1]),
        "pressure_jump_laplace": laplace,
        "pressure_jump_rel_error": (jump_mean - laplace) / laplace,
        "pressure_jump_final_rel_error": (float(jumps[-1]) - laplace) / laplace,
        "pressure_jump_block_std": float(np.std(means) / laplace) if len(means) > 1 else None,
        "radius_equal_area": R,
        "max_spurious_speed": speeds[-1],
        "max_spurious_speed_window": float(np.max(np.array(speeds)[window])),
        "radius_spread": spreads[-1],
        "radius_spread_initial": spreads[0],
        "equilibrium_window": [float(times[window][0]), float(times[-1])],
        "pressure_particles_in_out": list(counts[:2]),
        "pressure_margin_H": counts[2],
        "times": times.tolist(),
        "pressure_jumps": jumps.tolist(),
        "radius_spreads": spreads,
        "max_speeds": speeds,
    }
