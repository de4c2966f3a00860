"""Kelvin-Helmholtz liquid jet (paper IV): a liquid sheet (2D) or jet (3D) in fast gas, SI units.

Metrics (analysis.kh_jet): per snapshot the gas u_y noise about its kernel-smoothed field,
the gas kinetic energy, the kinetic energy dissipated (also per step from
conservation.txt), the interface length (2D) or area (3D), the amplitude and wavelength
of the dominant surface wave, and the liquid fragments (friends-of-friends); scalars at
each of the paper's output times that the run reaches, and the final time.

Options read from the setup when present (benchmarks.compare.SceneSetup carries them):
  surface_tension (default True; False builds without SURFACE_TENSION, for developing
  while the module does not build), perturbation_3d ("printed" (default) or "arc", see
  ics.kh_jet), snapshot_interval (s; default SNAPSHOT_INTERVAL, or tmax/8 when shorter).
"""

import numpy as np

from analysis import kh_jet as analysis
from ics import kh_jet as ic

from .capillary import flags, surface_tension_on  # noqa: F401 - flags is the scene interface

DEFAULT_N = ic.DEFAULT_N
"""Default particles per side."""
DEFAULT_TMAX = 0.6e-3
"""Default end time (s): the paper's second output time."""
COURANT = 0.25
"""Acoustic Courant factor C (the engine's dt <= C 1.5 dx / (c + |u|))."""
SNAPSHOT_INTERVAL = 0.05e-3
"""Time between snapshots (s): every paper output time (0.3, 0.6, 1.0, 2.0 ms) is a multiple."""
SNAPSHOTS_SHORT_RUN = 8
"""Snapshots over a run shorter than a few SNAPSHOT_INTERVALs."""
MIN_STEP_FRACTION = 1e-2
"""MinSizeTimestep as a fraction of the initial acoustic step: a run whose step collapses stops."""


def snapshot_interval(setup):
    """Return the run's TimeBetSnapshot (s)."""
    chosen = getattr(setup, "snapshot_interval", None)
    if chosen:
        return float(chosen)
    if setup.tmax >= 3 * SNAPSHOT_INTERVAL:
        return SNAPSHOT_INTERVAL
    return setup.tmax / SNAPSHOTS_SHORT_RUN


def acoustic_step(N, dims):
    """Return the engine's initial acoustic step C 1.5 dx / max(c + |u|) on the IC lattice (s)."""
    dx = ic.BOX_SIZE / N
    speed = max(a + ic.U_GAS * 0.5 + ic.AMPLITUDE * 3 for a in ic.SOUND_SPEED)
    return COURANT * 1.5 * dx / speed


def params(setup):
    """Parameter-file tags of the jet (paper IV-A constants)."""
    tags = {
        "TimeBegin": 0.0,
        "TimeMax": setup.tmax,
        "TimeBetSnapshot": snapshot_interval(setup),
        "CourantFac": COURANT,
        "MaxSizeTimestep": 1e-6,
        "MinSizeTimestep": MIN_STEP_FRACTION * acoustic_step(setup.N, setup.dims),
        "BoxSize": ic.BOX_SIZE,
        "DesNumNgb": 0,
        "BackgroundPressure": ic.BACKGROUND_PRESSURE,
        "PhaseReferenceDensity": list(ic.DENSITY),
        "PhaseSoundSpeed": list(ic.SOUND_SPEED),
        "PhasePolytropicIndex": list(ic.POLYTROPIC_INDEX),
        "PhaseDynamicViscosity": list(ic.VISCOSITY),
    }
    if surface_tension_on(setup):
        tags["SurfaceTensionCoeff"] = ic.SIGMA
    return tags


def make_ic(setup):
    """The lattice jet of ics.kh_jet (sigma 0 without surface tension: no Laplace pressure)."""
    sigma = ic.SIGMA if surface_tension_on(setup) else 0.0
    return ic.make(setup.N, setup.dims, setup.hdx, setup.kernel, sigma=sigma,
                   perturbation_3d_reading=getattr(setup, "perturbation_3d", "printed"))


def analyse(outdir, setup):
    """The kh_jet metrics of analysis.kh_jet.analyse."""
    result = analysis.analyse(outdir, setup.dims, setup.N)
    result["surface_tension"] = surface_tension_on(setup)
    if setup.dims == 3:
        result["perturbation_3d"] = getattr(setup, "perturbation_3d", "printed")
    return result


def compare_figures(runs, fig_dir):
    """Draw the comparison figures (analysis.kh_figures) of `runs` into fig_dir.

    runs: list of (label, outdir, metrics) with metrics as analyse returned them.
    Returns a list of (caption, png path)."""
    from analysis import kh_figures

    return kh_figures.all_figures(runs, fig_dir)


def estimated_steps(N, dims, tmax):
    """Return the number of steps the shared time-step criterion takes to tmax (acoustic limit)."""
    return int(np.ceil(tmax / acoustic_step(N, dims)))


TABLE_ROWS = (
    ("uy_noise_gas", "gas u_y noise RMS (m/s)"),
    ("uy_rms_gas", "gas u_y RMS (m/s)"),
    ("ke_gas_transverse", "gas transverse kinetic energy (J)"),
    ("energy_dissipated_fraction", "kinetic energy dissipated (fraction of E0)"),
    ("ke_small_scale", "kinetic energy about the kernel-smoothed velocity (J)"),
    ("resolved_energy_lost_fraction", "kinetic energy lost by the kernel-resolved flow (fraction)"),
    ("interface", "interface length (m) / area (m^2)"),
    ("wave_amplitude", "dominant wave amplitude (m)"),
    ("wave_wavelength", "dominant wavelength (m)"),
    ("fragments", "liquid clusters"),
    ("fragments_displayed", f"liquid clusters of >= {analysis.MIN_DISPLAY_SIZE} particles"),
    ("solitary_particles", "solitary liquid particles"),
    ("largest_cluster_fraction", "share of liquid in the largest cluster"),
)
"""Rows of the per-time tables: metric key and its description."""


def compare_tables(runs):
    """Return [(title, header, rows)]: the jet metrics side by side at each paper output time the
    runs reached, and at the end. runs: list of (label, outdir, metrics)."""
    header = ["metric"] + [label for label, _, _ in runs]
    times = []
    for _, _, m in runs:
        times += [t for t in m.get("at_times", {}) if t not in times]
    tables = []
    for t in times:
        rows = [[text] + [m.get("at_times", {}).get(t, {}).get(key) for _, _, m in runs] for key, text in TABLE_ROWS]
        tables.append((f"Jet metrics at t = {t}", header, rows))
    final = []
    for key, text in TABLE_ROWS:
        name = f"{key}_final"
        final.append([text] + [m.get(name) for _, _, m in runs])
    ends = {f"{m.get('time_final', float('nan')) * 1e3:.4g} ms" for _, _, m in runs}
    tables.append((f"Jet metrics at the end (t = {', '.join(sorted(ends))})", header, final))
    return tables
