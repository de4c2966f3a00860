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
The smoothing, the liquid-fraction grid and its contour are analysis.fields'.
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

Command line: python -m analysis kh_jet RUN_DIR [--dims 2] [--N 100]  (prints JSON; the scene's main)
"""

import numpy as np

from analysis import energy_budget
from analysis.fields import coarea_measure, contour_length, liquid_fraction_grid, smoothed_at_particles
from analysis.fragments import LINK_DX, MIN_DISPLAY_SIZE, snapshot_fragments
from analysis.params import find_params, read_params
from analysis.snapshot import list_snapshots, read_conservation, read_snapshot
from ics.kernels import support_over_h

from . import growth
from .ic import BOX_SIZE, GAS_PHASE, JET_DIAMETER, LIQUID_PHASE, OUTPUT_TIMES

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
SERIES_POINTS = 400
"""Points kept of the per-step conservation series."""


# ---------------------------------------------------------------- kernel smoothing

def smoothed_velocity(snap, dims, N, hdx=NOISE_HDX):
    """Return (u, u~): the velocities (n, dims) and their kernel-smoothed field (h = hdx L/N)."""
    u = snap["Velocities"][:, :dims]
    H = support_over_h(KERNEL, dims) * hdx * BOX_SIZE / N
    volume = snap["Masses"] / snap["Density"]
    return u, smoothed_at_particles(snap["Coordinates"][:, :dims], u, volume, snap["box_size"], H, dims, KERNEL)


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


def snapshot_fraction_grid(snap, dims, N):
    """Return (f, grid spacing) of the liquid fraction of a snapshot (kernel h = FRACTION_HDX dx)."""
    nodes = grid_nodes(N, dims)
    H = support_over_h(KERNEL, dims) * FRACTION_HDX * BOX_SIZE / N
    volume = snap["Masses"] / snap["Density"]
    liquid = (snap["CompositionType"] == LIQUID_PHASE).astype(float)
    f = liquid_fraction_grid(snap["Coordinates"][:, :dims], liquid, volume, snap["box_size"], nodes, H, dims,
                             KERNEL)
    return f, snap["box_size"] / nodes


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
        "seeded_mode_amplitudes": growth.mode_amplitudes(eta, snap["box_size"]),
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


def measure(outdir, dims, N, params=None):
    """Return the jet metrics: per-snapshot series, scalars at the end and at the paper's times.

    Top-level scalars: <key>_final for SCALAR_KEYS, energy_dissipated_fraction_final,
    resolved_energy_lost_fraction_final, interface_initial. "at_times" maps each paper output time the run reached ("0.3 ms") to
    that snapshot's scalars; "series" holds the per-snapshot lists; "energy" the per-step
    kinetic energy of conservation.txt; "growth" the seeded modes' amplitudes and growth rates
    (growth.py; also growth_rate_mode<k> at the top level); "budget" the energy budget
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
    result["growth"] = growth.growth_metrics(times, series["seeded_mode_amplitudes"])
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


def lattice_of(outdir, dims=None, N=None):
    """Return (dims, N) of a run: as given, else from its first snapshot (Spatial_Dimension, count)."""
    snap = read_snapshot(list_snapshots(outdir)[0])
    if dims is None:
        dims = int(snap["header"].get("Spatial_Dimension", 3 if np.any(snap["Coordinates"][:, 2]) else 2))
    if N is None:
        N = int(round(len(snap["Masses"]) ** (1.0 / dims)))
    return dims, N
