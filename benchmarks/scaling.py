"""Scaling model for the paper-scale 3D Kelvin-Helmholtz jet: 200^3 = 8e6 particles,
Wendland C4 with h/dx = 1.5 (about 152 neighbours), to t = 2 ms.

Per rank with n = N/P particles in an ORB box, the ghosts are the particles within one
kernel support w = gamma_K (h/dx) dx of the box: for a box of side l = n^(1/3) spacings,
n_ghost = s ((n^(1/3) + 2 w/dx)^3 - n), where s >= 1 is the measured excess of the real
ORB boxes over cubes (fitted from the 1-4 rank runs). Every ghost costs its record in
bytes once per exchange (the measured bytes per ghost), a local-ghost pair is computed
on both ranks (extra work ~ n_ghost / (2n)), and each rank talks to its neighbours
(3^3 - 1 = 26 in 3D) a few times per step. The step count comes from the code's time-step
criterion. Interconnect figures are assumptions, stated in the output.
"""

import math

from ics.kernels import support_over_h

from . import timestep

GAMMA_WC4_3D = support_over_h(7, 3)
"""H/h of Wendland C4 in 3D (ics.kernels, checked against the engine's tables)."""
HDX = 1.5
N_SIDE = 200
BOX = 4e-3                  # m
T_END = 2e-3                # s
SOUND_GAS = 1450.9          # m/s, the fastest signal
U_MAX = 58.0                # m/s
COURANT = 0.25
BANDWIDTH = 5e9             # bytes/s per rank, assumed (InfiniBand-class, shared by the ranks of a node)
LATENCY = 2e-6              # s per message, assumed
RANKS = (64, 256, 1024, 4096)


def ghosts_geometric(n, w_over_dx):
    """Particles in the shell of width w around a cube of n particles."""
    side = n ** (1.0 / 3.0)
    return (side + 2.0 * w_over_dx) ** 3 - n


def steps_to_end():
    """Steps to T_END with the engine's acoustic limit (benchmarks.timestep)."""
    dt = timestep.acoustic(COURANT, BOX / N_SIDE, SOUND_GAS + U_MAX)
    return T_END / dt, dt


def model(comm_rows, rate_3d):
    """The model from the measured communication rows and 3D updates per core-second."""
    if not comm_rows:
        return None
    w = GAMMA_WC4_3D * HDX
    fits = []
    for r in comm_rows:
        n = r["n_particles"] / r["nranks"]
        geo = ghosts_geometric(n, w)
        fits.append(r["ghosts_per_step"] / r["nranks"] / geo)
    shape = max(fits)  # the least favourable measured box shape
    bytes_per_ghost = max(r["bytes_sent_per_step"] / max(r["ghosts_per_step"], 1.0) for r in comm_rows
                          if r["nranks"] > 1) if any(r["nranks"] > 1 for r in comm_rows) else comm_rows[0]["particle_record_bytes"]
    record = comm_rows[0]["particle_record_bytes"]
    steps, dt = steps_to_end()
    total = N_SIDE ** 3
    rows = []
    for P in RANKS:
        n = total / P
        g = shape * ghosts_geometric(n, w)
        compute = steps * n * (1.0 + 0.5 * g / n) / rate_3d if rate_3d else float("nan")
        comm = steps * (g * bytes_per_ghost / BANDWIDTH + 26 * 3 * LATENCY)
        wall = compute + comm
        rows.append({"ranks": P, "particles_per_rank": n, "ghosts_per_rank": g, "ghost_fraction": g / n,
                     "bytes_per_rank_per_step": g * bytes_per_ghost, "messages_per_rank_per_step": 26 * 3,
                     "wall_hours": wall / 3600.0, "core_hours": wall * P / 3600.0,
                     "parallel_efficiency": (steps * n / rate_3d) / wall if rate_3d else float("nan")})
    return {"particles": total, "steps": steps, "dt": dt, "rate_3d_updates_per_core_second": rate_3d,
            "shape_factor": shape, "shape_factors_measured": fits, "bytes_per_ghost_per_step": bytes_per_ghost,
            "particle_record_bytes": record, "bandwidth_assumed": BANDWIDTH, "latency_assumed": LATENCY,
            "ranks": rows}


def markdown(m):
    """The model as a markdown section."""
    if not m:
        return ""
    rate = m["rate_3d_updates_per_core_second"]
    lines = [f"Scaling model, 3D KH jet: {m['particles']:.0f} particles, {m['steps']:.3g} steps of {m['dt']:.3g} s "
             f"to 2 ms; {f'{rate:.3g}' if rate else 'no measured'} updates per core-second (3D SPH); ORB shape factor {m['shape_factor']:.2f} "
             f"(measured {', '.join(f'{x:.2f}' for x in m['shape_factors_measured'])}); "
             f"{m['bytes_per_ghost_per_step']:.0f} bytes per ghost per step (record {m['particle_record_bytes']} B); "
             f"assumed {m['bandwidth_assumed'] / 1e9:.0f} GB/s and {m['latency_assumed'] * 1e6:.0f} us per message.",
             "", "| ranks | particles/rank | ghosts/rank | ghost fraction | MB/rank/step | wall hours | core hours |"
             " efficiency |", "|---|---|---|---|---|---|---|---|"]
    for r in m["ranks"]:
        lines.append(f"| {r['ranks']} | {r['particles_per_rank']:.3g} | {r['ghosts_per_rank']:.3g} | "
                     f"{r['ghost_fraction']:.2f} | {r['bytes_per_rank_per_step'] / 1e6:.2f} | {r['wall_hours']:.3g} | "
                     f"{r['core_hours']:.3g} | {r['parallel_efficiency']:.2f} |")
    return "\n".join(lines)


def _check():
    """Sanity: the shell of a cube of 1000 particles 1 spacing thick is 12^3 - 10^3."""
    assert math.isclose(ghosts_geometric(1000, 1.0), 12 ** 3 - 1000)
