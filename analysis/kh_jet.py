"""Kelvin-Helmholtz jet metrics (paper IV): the numbers behind the paper's Figs. 4-6 (SI units).

Per snapshot:
  uy_noise_gas     RMS over gas particles of u_y minus its kernel-smoothed field (m/s): the
                   smoothing is the volume-weighted Shepard average over all particles with a
                   Wendland C4 kernel of h = NOISE_HDX dx (dx = L/N, the same for every h/dx
                   and method), so it keeps the resolved flow and measures the particle noise;
  uy_rms_gas       RMS of u_y over gas particles (m/s): the magnitude the paper's Fig. 5 shows;
  ke_gas           gas kinetic energy sum 1/2 m |u|^2 (J; per metre of depth in 2D);
  ke_gas_transverse  the same with u_y, u_z only (J);
  ke_small_scale   kinetic energy of all particles' velocity about its kernel-smoothed field
                   (the smoothing of uy_noise_gas, every component): 1/2 sum m |u - u~|^2 (J);
  interface        interface length (2D, m; per metre depth: m^2/m) or area (3D, m^2) of
                   the 0.5 level of the gridded liquid fraction (marching squares in 2D,
                   the co-area integral of |grad f| in 3D);
  wave_amplitude, wave_wavelength  amplitude (m) and wavelength (m) of the dominant
                   Fourier mode along x of the jet's equivalent radius (below);
  fragments        friends-of-friends clusters of liquid particles (analysis.fragments).
From conservation.txt, per step: the total kinetic energy E(t) and the energy dissipated
E(0) - E(t) (isothermal flow: kinetic energy is what viscosity and the scheme remove).
resolved_energy_lost_fraction = 1 - E_r(t) / E_r(0), E_r = E - ke_small_scale the kinetic
energy of the kernel-resolved flow: what has left it, dissipated or parked in particle noise
on its way to being dissipated (the paper's "dissipation due to small scale velocity noise");
a scheme whose noise holds energy looks less dissipative by E(t) alone. (At t = 0 the jet's
shear layers, a few spacings thick, put 0.2 % of E into ke_small_scale at N = 100.)

The equivalent radius: liquid volume sum m/rho in each lattice column along x (width dx)
and each of SECTORS azimuthal sectors about the jet axis (2D: the upper and lower half)
turned into the radius of a full sector (2D: the height) of that volume, minus d_l/2. It is
the interface displacement while the jet holds together, and where liquid is stripped off
it still measures the liquid's lateral spread.

Command line: python -m analysis kh_jet OUTDIR [--dims 2] [--N 100]  (prints JSON)
"""

import argparse
import json
import sys

import numpy as np

from ics.kernels import kernel_value, support_over_h
from ics.kh_jet import BOX_SIZE, GAS_PHASE, JET_DIAMETER, LIQUID_PHASE, OUTPUT_TIMES

from . import energy_budget, kh_growth
from .params import find_params, read_params
from .fragments import LINK_DX, MIN_DISPLAY_SIZE, pairs_within, snapshot_fragments
from .snapshot import list_snapshots, read_conservation, read_snapshot

KERNEL = 7
"""Wendland C4, the kernel of the analysis' smoothing."""
NOISE_HDX = 2.0
"""h/dx of the smoothing that defines the u_y noise."""
FRACTION_HDX = 1.5
"""h/dx of the kernel that grids the liquid fraction."""
GRID_REFINE = {2: 2, 3: 1}
"""Grid nodes per particle spacing for the liquid fraction, by dimension."""
GRID_MAX_NODES = 128
"""At most this many grid nodes per side in 3D (the gridding costs nodes x stencil)."""
SECTORS = {2: 2, 3: 8}
"""Azimuthal sectors of the equivalent radius, by dimension."""
SCATTER_CHUNK = 4_000_000
"""Particle-node contributions gridded at once."""
SERIES_POINTS = 400
"""Points kept of the per-step conservation series."""


# ---------------------------------------------------------------- kernel smoothing

def smoothed_at_particles(pos, values, volume, box_size, H, dims):
    """Return sum_j V_j W_ij f_j / sum_j V_j W_ij at every particle (self included).

    pos: (n, dims); values: (n,) or (n, k) f, every column smoothed with one pair search;
    volume: (n,) V; H: kernel support radius (length)."""
    i, j, d = pairs_within(pos, box_size, H)
    w = kernel_value(KERNEL, dims, np.sqrt(np.einsum("ij,ij->i", d, d)), H)
    w0 = float(kernel_value(KERNEL, dims, 0.0, H))
    n = len(pos)
    den = volume * w0 + np.bincount(i, weights=volume[j] * w, minlength=n) \
        + np.bincount(j, weights=volume[i] * w, minlength=n)
    columns = values.reshape(n, -1)
    out = np.empty(columns.shape)
    for c in range(columns.shape[1]):
        f = columns[:, c]
        num = volume * w0 * f
        num += np.bincount(i, weights=volume[j] * w * f[j], minlength=n)
        num += np.bincount(j, weights=volume[i] * w * f[i], minlength=n)
        out[:, c] = num / den
    return out.reshape(values.shape)


def smoothed_velocity(snap, dims, N, hdx=NOISE_HDX):
    """Return (u, u~): the velocities (n, dims) and their kernel-smoothed field (h = hdx L/N)."""
    u = snap["Velocities"][:, :dims]
    H = support_over_h(KERNEL, dims) * hdx * BOX_SIZE / N
    volume = snap["Masses"] / snap["Density"]
    return u, smoothed_at_particles(snap["Coordinates"][:, :dims], u, volume, snap["box_size"], H, dims)


def velocity_noise(snap, dims, N, hdx=NOISE_HDX, smoothed=None):
    """Return (uy_noise_gas, uy_rms_gas) (m/s); see the module docstring.

    smoothed: (u, u~) of smoothed_velocity when the caller has it already."""
    u, smooth = smoothed or smoothed_velocity(snap, dims, N, hdx)
    gas = snap["CompositionType"] == GAS_PHASE
    return (float(np.sqrt(np.mean((u[gas, 1] - smooth[gas, 1]) ** 2))),
            float(np.sqrt(np.mean(u[gas, 1] ** 2))))


def small_scale_kinetic_energy(snap, dims, N, hdx=NOISE_HDX, smoothed=None):
    """Return 1/2 sum m |u - u~|^2 over all particles (J), u~ the kernel-smoothed velocity.

    smoothed: (u, u~) of smoothed_velocity when the caller has it already."""
    u, smooth = smoothed or smoothed_velocity(snap, dims, N, hdx)
    return 0.5 * float(np.sum(snap["Masses"] * np.sum((u - smooth) ** 2, axis=1)))


def gas_kinetic_energy(snap, dims):
    """Return (total, transverse) gas kinetic energy sum 1/2 m u^2 (J; J/m in 2D)."""
    gas = snap["CompositionType"] == GAS_PHASE
    m, u = snap["Masses"][gas], snap["Velocities"][gas, :dims]
    return float(0.5 * np.sum(m * np.sum(u * u, axis=1))), float(0.5 * np.sum(m * np.sum(u[:, 1:] ** 2, axis=1)))


# ---------------------------------------------------------------- liquid fraction on a grid

def grid_nodes(N, dims):
    """Return the number of grid nodes per side for N particles per side."""
    nodes = N * GRID_REFINE[dims]
    return min(nodes, GRID_MAX_NODES) if dims == 3 else nodes


def liquid_fraction_grid(pos, is_liquid, volume, box_size, nodes, H, dims):
    """Return the periodic grid (nodes**dims) of f = sum V_j c_j W / sum V_j W, c = 1 for liquid.

    Node k sits at (k + 0.5) box_size / nodes along each axis; W is Wendland C4 with support H."""
    g = box_size / nodes
    reach = int(np.ceil(H / g)) + 1
    axis = np.arange(-reach, reach + 1)
    stencil = np.stack(np.meshgrid(*([axis] * dims), indexing="ij"), -1).reshape(-1, dims)
    # a particle lies within half a node spacing per axis of its base node: keep the offsets
    # that can reach within H of it
    stencil = stencil[np.sqrt(np.sum(stencil**2, axis=1)) <= H / g + 0.5 * np.sqrt(dims)]
    base = np.round(pos / g - 0.5).astype(np.int64)
    strides = nodes ** np.arange(dims)
    num = np.zeros(nodes**dims)
    den = np.zeros(nodes**dims)
    chunk = max(1, SCATTER_CHUNK // len(stencil))
    for start in range(0, len(pos), chunk):
        sl = slice(start, start + chunk)
        node = base[sl, None, :] + stencil[None, :, :]
        d = (node + 0.5) * g - pos[sl, None, :]
        d -= box_size * np.round(d / box_size)
        w = kernel_value(KERNEL, dims, np.sqrt(np.sum(d * d, axis=2)), H) * volume[sl, None]
        flat = (np.mod(node, nodes) @ strides).ravel()
        den += np.bincount(flat, weights=w.ravel(), minlength=nodes**dims)
        num += np.bincount(flat, weights=(w * is_liquid[sl, None]).ravel(), minlength=nodes**dims)
    f = np.where(den > 0, num / np.where(den > 0, den, 1.0), 0.0)
    return f.reshape((nodes,) * dims, order="F")


def snapshot_fraction_grid(snap, dims, N):
    """Return (f, grid spacing) of the liquid fraction of a snapshot (kernel h = FRACTION_HDX dx)."""
    nodes = grid_nodes(N, dims)
    H = support_over_h(KERNEL, dims) * FRACTION_HDX * BOX_SIZE / N
    volume = snap["Masses"] / snap["Density"]
    liquid = (snap["CompositionType"] == LIQUID_PHASE).astype(float)
    f = liquid_fraction_grid(snap["Coordinates"][:, :dims], liquid, volume, snap["box_size"], nodes, H, dims)
    return f, snap["box_size"] / nodes


def contour_length(f, spacing, level=0.5):
    """Return the length of the `level` contour of the periodic 2D grid f (marching squares).

    f[i, j] is the value at node (i, j), spacing the node distance (length). In each grid
    square the contour crosses an edge where the corner values straddle `level`, at the
    linear-interpolation point; two crossings make one segment, four (a saddle) make two,
    paired by the value at the square's centre."""
    a00 = f - level
    a10 = np.roll(f, -1, axis=0) - level
    a01 = np.roll(f, -1, axis=1) - level
    a11 = np.roll(np.roll(f, -1, axis=0), -1, axis=1) - level

    def cross(a, b):
        """Crossing fraction t along an edge from corner a to b, and whether it crosses."""
        hit = (a < 0) != (b < 0)
        t = np.where(hit, a / np.where(hit, a - b, 1.0), 0.0)
        return hit, t

    hb, tb = cross(a00, a10)  # bottom edge, point (tb, 0)
    hr, tr = cross(a10, a11)  # right edge, point (1, tr)
    ht, tt = cross(a01, a11)  # top edge, point (tt, 1)
    hl, tl = cross(a00, a01)  # left edge, point (0, tl)
    zeros, ones = np.zeros_like(f), np.ones_like(f)
    px = np.stack([tb, ones, tt, zeros])
    py = np.stack([zeros, tr, ones, tl])
    hits = np.stack([hb, hr, ht, hl])
    count = hits.sum(axis=0)

    def seg(e1, e2):
        """Length of the segment between the crossing points on edges e1 and e2 (grid units)."""
        return np.hypot(px[e1] - px[e2], py[e1] - py[e2])

    two = count == 2
    order = np.argsort(~hits, axis=0, kind="stable")[:2]  # the two crossed edges first
    p1x = np.take_along_axis(px, order[:1], 0)[0]
    p1y = np.take_along_axis(py, order[:1], 0)[0]
    p2x = np.take_along_axis(px, order[1:2], 0)[0]
    p2y = np.take_along_axis(py, order[1:2], 0)[0]
    length = np.sum(np.hypot(p1x - p2x, p1y - p2y)[two])
    four = count == 4
    if np.any(four):
        centre = 0.25 * (a00 + a10 + a01 + a11)
        joined = (centre < 0) == (a00 < 0)  # a00 and a11 connect through the centre
        cut_10_01 = seg(0, 1) + seg(3, 2)   # segments cutting off corners a10 and a01
        cut_00_11 = seg(0, 3) + seg(1, 2)   # segments cutting off corners a00 and a11
        length += np.sum(np.where(joined, cut_10_01, cut_00_11)[four])
    return float(length * spacing)


def coarea_measure(f, spacing):
    """Return sum |grad f| dV over a periodic grid (central differences): the area (3D) or
    length (2D) of the layer in which f changes by one (co-area formula)."""
    grad2 = np.zeros_like(f)
    for axis in range(f.ndim):
        df = (np.roll(f, -1, axis=axis) - np.roll(f, 1, axis=axis)) / (2.0 * spacing)
        grad2 += df * df
    return float(np.sum(np.sqrt(grad2)) * spacing**f.ndim)


def interface_measure(snap, dims, N):
    """Return the interface length (2D, m) or area (3D, m^2) of a snapshot."""
    f, spacing = snapshot_fraction_grid(snap, dims, N)
    return contour_length(f, spacing) if dims == 2 else coarea_measure(f, spacing)


# ---------------------------------------------------------------- surface waves

def equivalent_radius(snap, dims, N, sectors=None):
    """Return (sectors, N) equivalent radii minus d_l/2 per sector and x column (m)."""
    sectors = SECTORS[dims] if sectors is None else sectors
    box = snap["box_size"]
    dx = box / N
    liquid = snap["CompositionType"] == LIQUID_PHASE
    pos = snap["Coordinates"][liquid]
    volume = (snap["Masses"] / snap["Density"])[liquid]
    column = np.minimum((np.mod(pos[:, 0], box) / dx).astype(int), N - 1)
    y = pos[:, 1] - 0.5 * box
    y -= box * np.round(y / box)
    if dims == 2:
        sector = (y > 0).astype(int)
        per = np.zeros((2, N))
        np.add.at(per, (sector, column), volume)
        return per / dx - 0.5 * JET_DIAMETER
    z = pos[:, 2] - 0.5 * box
    z -= box * np.round(z / box)
    phi = np.arctan2(z, y)
    sector = np.minimum(((phi + np.pi) / (2 * np.pi) * sectors).astype(int), sectors - 1)
    per = np.zeros((sectors, N))
    np.add.at(per, (sector, column), volume)
    wedge = 2.0 * np.pi / sectors
    return np.sqrt(2.0 * per / (wedge * dx)) - 0.5 * JET_DIAMETER


def dominant_wave(eta, box_size):
    """Return (amplitude (m), wavelength (m), mode amplitudes) of the strongest x mode of eta.

    eta: (sectors, N) displacements; a mode's amplitude is 2 |FFT_m| / N averaged over the
    sectors; modes m >= 1 (wavelength L/m); mode amplitudes: {wavelength in mm: amplitude}."""
    n = eta.shape[1]
    amp = 2.0 * np.abs(np.fft.rfft(eta, axis=1))[:, 1:] / n
    mean = amp.mean(axis=0)
    m = int(np.argmax(mean)) + 1
    modes = {f"{box_size / k * 1e3:g}mm": float(mean[k - 1]) for k in (1, 2, 4) if k <= len(mean)}
    return float(mean[m - 1]), float(box_size / m), modes


# ---------------------------------------------------------------- series and metrics

def snapshot_metrics(snap, dims, N):
    """Return the per-snapshot metrics of the module docstring as a dict."""
    smoothed = smoothed_velocity(snap, dims, N)  # one pair search for both noise metrics
    noise, rms = velocity_noise(snap, dims, N, smoothed=smoothed)
    ke, ke_t = gas_kinetic_energy(snap, dims)
    eta = equivalent_radius(snap, dims, N)
    amp, wavelength, modes = dominant_wave(eta, snap["box_size"])
    _, frag = snapshot_fragments(snap, dims, LIQUID_PHASE, LINK_DX, MIN_DISPLAY_SIZE)
    return {
        "time": snap["time"],
        "uy_noise_gas": noise,
        "uy_rms_gas": rms,
        "ke_gas": ke,
        "ke_gas_transverse": ke_t,
        "ke_small_scale": small_scale_kinetic_energy(snap, dims, N, smoothed=smoothed),
        "interface": interface_measure(snap, dims, N),
        "wave_amplitude": amp,
        "wave_wavelength": wavelength,
        "wave_modes": modes,
        "seeded_mode_amplitudes": kh_growth.mode_amplitudes(eta, snap["box_size"]),
        "fragments": frag["count"],
        "fragments_displayed": frag["count_displayed"],
        "solitary_particles": frag["solitary"],
        "largest_cluster_fraction": frag["largest_fraction"],
        "fragment_sizes": frag["fragments_displayed_sizes"],
        "fragment_size_histogram": frag["size_histogram"],
    }


def energy_series(outdir, points=SERIES_POINTS):
    """Return {"times", "kinetic_energy", "dissipated_fraction"} from conservation.txt, subsampled."""
    table = read_conservation(outdir)
    t, e = table["time"], table["kinetic_energy"]
    keep = np.unique(np.linspace(0, len(t) - 1, min(points, len(t))).astype(int))
    e0 = e[0] if len(e) else 1.0
    return {"times": t[keep].tolist(), "kinetic_energy": e[keep].tolist(),
            "dissipated_fraction": ((e0 - e[keep]) / e0).tolist()}


def nearest_snapshot(times, target, tolerance):
    """Return the index of the time closest to target if within tolerance, else None."""
    if not len(times):
        return None
    k = int(np.argmin(np.abs(np.asarray(times) - target)))
    return k if abs(times[k] - target) <= tolerance else None


SCALAR_KEYS = ("uy_noise_gas", "uy_rms_gas", "ke_gas", "ke_gas_transverse", "ke_small_scale", "interface",
               "wave_amplitude", "wave_wavelength", "fragments", "fragments_displayed",
               "solitary_particles", "largest_cluster_fraction")
"""Per-snapshot numbers that also appear as scalars (final, and at the paper's times)."""


def analyse(outdir, dims, N, params=None):
    """Return the jet metrics: per-snapshot series, scalars at the end and at the paper's times.

    Top-level scalars: <key>_final for SCALAR_KEYS, energy_dissipated_fraction_final,
    resolved_energy_lost_fraction_final, interface_initial. "at_times" maps each paper output time the run reached ("0.3 ms") to
    that snapshot's scalars; "series" holds the per-snapshot lists; "energy" the per-step
    kinetic energy of conservation.txt; "growth" the seeded modes' amplitudes and growth rates
    (analysis.kh_growth; also growth_rate_mode<k> at the top level); "budget" the energy budget
    (analysis.energy_budget; its *_fraction_final numbers also at the top level) when the run's
    parameters are known (params: a dict of params.txt tags, or None to read the params.txt
    beside OUTDIR; without one the budget is left out with the reason)."""
    paths = list_snapshots(outdir)
    if not paths:
        raise ValueError(f"{outdir}: no snapshots")
    if params is None:
        path = find_params(outdir)
        params = read_params(path) if path else None
    rows, budget_rows = [], []
    for p in paths:
        snap = read_snapshot(p)
        rows.append(snapshot_metrics(snap, dims, N))
        if params is not None:
            budget_rows.append(energy_budget.snapshot_energies(snap, dims, params, rows[-1]["interface"]))
    series = {key: [row[key] for row in rows] for key in rows[0]}
    times = series["time"]
    energy = energy_series(outdir)
    result = {f"{key}_final": rows[-1][key] for key in SCALAR_KEYS}
    result["time_final"] = times[-1]
    result["interface_initial"] = rows[0]["interface"]
    result["interface_growth_final"] = rows[-1]["interface"] / rows[0]["interface"]
    result["energy_dissipated_fraction_final"] = energy["dissipated_fraction"][-1]
    e0 = energy["kinetic_energy"][0]

    def resolved_lost(k):
        e = float(np.interp(times[k], energy["times"], energy["kinetic_energy"]))
        return 1.0 - (e - rows[k]["ke_small_scale"]) / (e0 - rows[0]["ke_small_scale"])

    series["resolved_energy_lost_fraction"] = [resolved_lost(k) for k in range(len(rows))]
    result["resolved_energy_lost_fraction_final"] = series["resolved_energy_lost_fraction"][-1]
    spacing = float(np.median(np.diff(times))) if len(times) > 1 else 0.0
    at = {}
    for target in OUTPUT_TIMES:
        k = nearest_snapshot(times, target, 0.25 * spacing + 1e-12)
        if k is not None:
            at[f"{target * 1e3:g} ms"] = {key: rows[k][key] for key in SCALAR_KEYS}
            at[f"{target * 1e3:g} ms"]["energy_dissipated_fraction"] = float(
                np.interp(times[k], energy["times"], energy["dissipated_fraction"]))
            at[f"{target * 1e3:g} ms"]["resolved_energy_lost_fraction"] = series["resolved_energy_lost_fraction"][k]
    result["at_times"] = at
    result["growth"] = kh_growth.growth_metrics(times, series["seeded_mode_amplitudes"])
    result.update({key: value for key, value in result["growth"].items() if key.startswith("growth_rate_mode")})
    if len(budget_rows) >= 2:
        budget = energy_budget.budget(budget_rows)
        budget["snapshots"] = budget_rows
        result["budget"] = budget
        result.update({key: value for key, value in budget.items() if key.endswith("_final")})
    else:
        result["budget"] = {"reason": "no params.txt beside the output folder" if params is None
                            else "fewer than two snapshots"}
    result["series"] = series
    result["energy"] = energy
    return result


def main(argv=None):
    """Print the kh_jet metrics of OUTDIR as JSON."""
    parser = argparse.ArgumentParser(prog="python -m analysis.kh_jet")
    parser.add_argument("outdir", help="run OutputDir holding snapshot_NNN.hdf5 and conservation.txt")
    parser.add_argument("--dims", type=int, choices=(2, 3), default=None, help="(default: from the snapshot)")
    parser.add_argument("--N", type=int, default=None, help="particles per side of the IC lattice (default: "
                        "the snapshot's particle count ** (1/dims))")
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    dims, N = lattice_of(args.outdir, args.dims, args.N)
    print(json.dumps(analyse(args.outdir, dims, N), indent=2))
    return 0


def lattice_of(outdir, dims=None, N=None):
    """Return (dims, N) of a run: as given, else from its first snapshot (Spatial_Dimension, count)."""
    snap = read_snapshot(list_snapshots(outdir)[0])
    if dims is None:
        dims = int(snap["header"].get("Spatial_Dimension", 3 if np.any(snap["Coordinates"][:, 2]) else 2))
    if N is None:
        N = int(round(len(snap["Masses"]) ** (1.0 / dims)))
    return dims, N


if __name__ == "__main__":
    sys.exit(main())
