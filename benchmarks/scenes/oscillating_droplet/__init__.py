"""Oscillating drop (paper III-B): period and damping of the n = 2 mode against the exact linear theory.

The scene's parts: ic.py (the lattice drop and its constants, `make`), metrics.py (the
deformation signal, its fit, the theory), figures.py (Fig. 2, the signals), cli.py (`main`, the
analysis command line); this module is its interface (flags, params, make_ic, analyse).

Metrics (metrics.oscillation_metrics): period (damped-cosine fit of the semi-axis
signal from FIT_START to PERIODS Lamb periods), period_theory (the exact linear normal mode of
analysis.normal_modes: both fluids viscous and compressible at their Tait sound speeds, with the
drop's mean density and area radius measured from the run's IC and the constants read from its
params.txt), period_rel_error, damping (the fit's decay rate), damping_theory,
damping_rel_error, period_lamb (Lamb's inviscid, incompressible period with R = 0.2 and the
reference densities: the paper's comparison) and period_lamb_rel_error, periods_fitted,
period_quarter, the time series; the run's signal and fit are drawn into
run_dir/oscillation.png. A run whose kinetic energy grows (analysis.blowup, the stability
benchmark's classifier) is marked unstable: true, and its period is not a measurement.

SPH runs are built with SPH_TRANSPORT_VELOCITY (Adami et al. 2010's pressure force on p - p0,
and Adami et al. 2013's transport velocity for the uniform p0; hydro/sph/hydro_sph.h) at
density ratios of at least TV_MIN_DENSITY_RATIO. At density ratio 1000 the paper's (16) misses
the period by +18 % at sigma = 10 with 14400 particles; the 2010 force alone by -3.4 %, and by
-16 % at sigma = 1 (3600 particles), where p0 makes the particle lattice an elastic solid.
Below TV_MIN_DENSITY_RATIO the transport velocity is not stable or not accurate (measured:
kinetic energy x18 at ratio 1 and +23 % period error at ratio 100 on the stability benchmark's
1024-particle drop, benchmarks/results/stability; a blow-up at ratio 10 with 6400 particles,
issue #16), so the scene builds the paper's SPH there and says so. The square drop (density
ratio 1) and the KH jet keep the paper's SPH.

Options read from the setup when present (benchmarks.spec.RunSpec carries them):
  sigma (default SIGMA), surface_tension (default True), density_ratio (rho_d / rho_o; default
  the paper's 1000 with its constants), outer_sound_speed (default: equal B), viscosity_ratio
  (default 100); see ic.constants_for_ratio; shape_amplitude (default 0:
  the paper's velocity start; eps > 0: at rest, deformed by eps cos 2 phi), sph_transport_velocity
  (1 / 0: force SPH_TRANSPORT_VELOCITY on or off whatever the ratio, to measure its range). The end time the runner
  fills in is PERIODS Lamb periods of sigma = 1; benchmarks.sweep sets it per sigma.
"""

import os
import sys
from types import SimpleNamespace

from analysis import blowup
from analysis.normal_modes import lamb_period
from analysis.params import read_params
from benchmarks.scenes import capillary
from benchmarks.scenes.capillary import surface_tension_on

from . import ic
from .cli import main  # noqa: F401 - the scene interface: python -m analysis oscillating_droplet
from .ic import DEFAULT_N, make  # noqa: F401 - the scene interface
from .metrics import deformation_series, drop_theory, oscillation_metrics

ANALYSIS_PARAMS = (("--sigma", "SurfaceTensionCoeff"), ("--rho-drop", "PhaseReferenceDensity"),
                   ("--rho-outer", "PhaseReferenceDensity:1"))
"""Options of `python -m analysis oscillating_droplet` that default to the run's params.txt."""
ANALYSIS_DIMS_FROM_SNAPSHOT = True
"""Its --dims defaults to the snapshots' Spatial_Dimension."""
ANALYSIS_COMMANDS = ("windows",)
"""`python -m analysis oscillating_droplet windows METRICS_JSON` refits a finished run (cli.py)."""
SIGMA = 1.0
"""Default surface tension coefficient (force / length)."""
PERIODS = 2.5
"""Run length in Lamb periods (the fit needs at least two)."""
SNAPSHOTS_PER_PERIOD = 40
"""Snapshots per Lamb period (the signal the period is fitted to)."""
FIT_START = 0.25
"""The fit starts this many Lamb periods in: eqs. (19)-(20) are not the n = 2 mode alone, and
their faster, more damped higher modes dominate the first quarter period (MFM N = 60: fitting
from t = 0 gives +3.6 %, from T/4 or T/2 -0.5 %)."""


TV_MIN_DENSITY_RATIO = 1000.0
"""Lowest density ratio at which SPH runs use SPH_TRANSPORT_VELOCITY (see the module docstring)."""


def constants_of(setup):
    """Return the run's ic.Constants (the paper's unless density_ratio,
    outer_sound_speed or viscosity_ratio are set)."""
    ratio = getattr(setup, "density_ratio", None)
    a_o = getattr(setup, "outer_sound_speed", None)
    vr = getattr(setup, "viscosity_ratio", None)
    if ratio is None and a_o is None and vr is None:
        return ic.DEFAULT_CONSTANTS
    return ic.constants_for_ratio(ic.DEFAULT_CONSTANTS.density_ratio if ratio is None else float(ratio),
                                  None if a_o is None else float(a_o), None if vr is None else float(vr))


def transport_velocity(setup):
    """True if the run's SPH takes SPH_TRANSPORT_VELOCITY: at density ratios >= TV_MIN_DENSITY_RATIO,
    unless the option sph_transport_velocity (1 or 0) forces the choice (to measure the range)."""
    forced = getattr(setup, "sph_transport_velocity", None)
    if setup.method != "sph":
        return False
    if forced is not None:
        return bool(forced)
    return constants_of(setup).density_ratio >= TV_MIN_DENSITY_RATIO * (1 - 1e-12)


def flags(setup):
    """Config.sh flags: the capillary scenes' ones, and Adami's transport velocity for SPH at
    density ratios where it is stable (else the paper's SPH, with a note on stderr)."""
    ratio = constants_of(setup).density_ratio
    if transport_velocity(setup) and ratio < TV_MIN_DENSITY_RATIO * (1 - 1e-12):
        print(f"oscillating_droplet: warning: SPH_TRANSPORT_VELOCITY forced at density ratio {ratio:g} < "
              f"{TV_MIN_DENSITY_RATIO:g}, where it is known to blow up or miss the period", file=sys.stderr)
    elif setup.method == "sph" and not transport_velocity(setup) and getattr(setup, "sph_transport_velocity", None) is None:
        print(f"oscillating_droplet: density ratio {constants_of(setup).density_ratio:g} < "
              f"{TV_MIN_DENSITY_RATIO:g}: SPH without SPH_TRANSPORT_VELOCITY (the transport velocity "
              "blows up or misses the period by 20 % there; see benchmarks/scenes/oscillating_droplet/__init__.py)",
              file=sys.stderr)
    extra = ["SPH_TRANSPORT_VELOCITY"] if transport_velocity(setup) else []
    return capillary.flags(setup) + extra


def sigma_of(setup):
    """Return the run's sigma (setup.sigma if set, else SIGMA)."""
    return float(getattr(setup, "sigma", None) or SIGMA)


def theory_period(sigma, dims, constants=ic.DEFAULT_CONSTANTS):
    """Return Lamb's n = 2 period with both reference densities and R = 0.2 (the nominal one:
    snapshot cadence, run length, fit window)."""
    return lamb_period(sigma, ic.RADIUS, constants.density[0], constants.density[1], dims)


def end_time(sigma, dims, periods=PERIODS, constants=ic.DEFAULT_CONSTANTS):
    """Return the end time that covers `periods` Lamb periods of sigma."""
    return periods * theory_period(sigma, dims, constants)


def default_tmax(options, dims):
    """End time of a run with scene options (sigma, density_ratio, ...): PERIODS Lamb periods."""
    return end_time(float(options.get("sigma") or SIGMA), dims, constants=constants_of(SimpleNamespace(**options)))


DEFAULT_TMAX = end_time(SIGMA, 2)
"""Default end time: PERIODS Lamb periods of the 2D drop at sigma = 1."""


def params(setup):
    """Parameter-file tags of the oscillating drop (the paper's III-B constants)."""
    c = constants_of(setup)
    tags = {
        "TimeBegin": 0.0,
        "TimeMax": setup.tmax,
        "TimeBetSnapshot": theory_period(sigma_of(setup), setup.dims, c) / SNAPSHOTS_PER_PERIOD,
        "CourantFac": 0.25,
        "MaxSizeTimestep": 1e-3,
        "MinSizeTimestep": 0.0,
        "BoxSize": ic.BOX_SIZE,
        "DesNumNgb": 0,
        "BackgroundPressure": ic.BACKGROUND_PRESSURE,
        "PhaseReferenceDensity": list(c.density),
        "PhaseSoundSpeed": list(c.sound_speed),
        "PhasePolytropicIndex": list(c.gamma),
        "PhaseDynamicViscosity": list(c.viscosity),
    }
    if surface_tension_on(setup):
        tags["SurfaceTensionCoeff"] = sigma_of(setup)
    return tags


def ic_sigma(setup):
    """The sigma the IC's Laplace pressure is built for (0 without surface tension)."""
    return sigma_of(setup) if surface_tension_on(setup) else 0.0


def make_ic(setup):
    """The lattice drop of ic.make, pressurised to the run's Laplace jump."""
    return ic.make(setup.N, setup.dims, setup.hdx, setup.kernel, sigma=ic_sigma(setup), constants=constants_of(setup),
                   shape_amplitude=shape_amplitude_of(setup))


def shape_amplitude_of(setup):
    """The run's shape_amplitude option (0: the paper's velocity start; see ic.make)."""
    return float(getattr(setup, "shape_amplitude", None) or 0.0)


def run_params(setup):
    """The run's parameters: its params.txt when the run folder has one, else the scene's."""
    path = os.path.join(setup.run_dir, "params.txt")
    return read_params(path) if os.path.exists(path) else params(setup)


def theory(setup, sigma=None):
    """Return drop_theory (metrics.py) for the run: the drop's area radius and mean density
    measured from its IC (rebuilt: the IC builder is deterministic), the constants from its
    params.txt. sigma: another surface tension for the same IC construction (the figure's curve)."""
    sigma = sigma_of(setup) if sigma is None else sigma
    c = constants_of(setup)
    ic_sig = sigma if surface_tension_on(setup) else 0.0
    particles = ic.make(setup.N, setup.dims, setup.hdx, setup.kernel, sigma=ic_sig, constants=c,
                        shape_amplitude=shape_amplitude_of(setup))
    radius, rho_drop = ic.drop_measures(particles, ic.initial_densities(ic_sig, setup.dims, c))
    return drop_theory(run_params(setup), sigma, setup.dims, radius, rho_drop, nominal_radius=ic.RADIUS)


def analyse_series(metrics, setup, verdict=None):
    """Return the oscillating-drop metrics recomputed from a metrics dict's series (times,
    axes_signal, quarter_signal) against the exact theory: what --reanalyse does where the
    snapshots are gone. verdict: analysis.blowup's (the metrics' own unstable / ke_growth kept if None)."""
    sigma = sigma_of(setup)
    th = theory(setup)
    result = oscillation_metrics(metrics["times"], metrics["axes_signal"], metrics["quarter_signal"], th,
                                 t_fit_start=FIT_START * th["period_lamb"])
    result["sigma"] = sigma
    result["density_ratio"] = constants_of(setup).density_ratio
    result["sph_transport_velocity"] = transport_velocity(setup)
    if verdict is None:
        verdict = {k: metrics.get(k) for k in ("ke_growth", "unstable", "instability")}
        if verdict["unstable"] is None and verdict["instability"] is None:
            verdict["instability"] = "not judged (no kinetic-energy series kept)"
    result.update(verdict)
    return result


def rescore(entry, setup):
    """Return the theory and errors of a sweep entry's fitted period and damping (its run folder,
    and so its series, gone): what --reanalyse does for such a run."""
    th = theory(setup)
    period, damping = entry["period"], entry.get("damping")
    out = dict(th)
    out.update({"period_rel_error": (period - th["period_theory"]) / th["period_theory"],
                "period_lamb_rel_error": (period - th["period_lamb"]) / th["period_lamb"],
                "damping_rel_error": (damping - th["damping_theory"]) / th["damping_theory"]
                if damping is not None else None,
                "density_ratio": constants_of(setup).density_ratio,
                "rescored_from": "sweep.json entry (fitted period and damping; run folder gone)"})
    if "unstable" not in entry:
        out.update({"unstable": None, "instability": "not judged (no kinetic-energy series kept)"})
    return out


STALE_METRICS = ("period_theory_viscous", "period_viscous_rel_error", "period_undamped", "period_undamped_rel_error",
                 "period_theory_lattice_radius", "radius_lattice")
"""Metrics of the earlier analysis (Lamb's period, the damped-oscillator viscous one) that a
reanalysis drops: period_lamb and period_theory replace them."""


def analyse(outdir, setup):
    """The oscillating-drop metrics against the exact theory (analyse_series of the run's
    deformation series), the blow-up verdict from its conservation.txt, and the signal's figure."""
    from .figures import fig_oscillation

    times, axes, quarter = deformation_series(outdir, setup.dims)
    series = {"times": times.tolist(), "axes_signal": axes.tolist(), "quarter_signal": quarter.tolist()}
    result = analyse_series(series, setup, verdict=blowup.run_verdict(outdir))
    figure = os.path.join(setup.run_dir, "oscillation.png")
    state = "UNSTABLE, " if result["unstable"] else ""
    fig_oscillation(result["times"], result["axes_signal"], figure, fit=result.get("fit"),
                    title=f"{state}{setup.method.upper()}, sigma = {sigma_of(setup):g}, N = {setup.N}, "
                          f"ratio {result['density_ratio']:g}")
    result["figure"] = figure
    return result


def compare_figures(runs, fig_dir):
    """Every run's semi-axis signal in one figure (runs: list of (label, outdir, metrics)); [(caption, path)]."""
    from .figures import fig_oscillation_compare

    path = fig_oscillation_compare([(label, m) for label, _, m in runs],
                                   os.path.join(fig_dir, "oscillation_signals.png"))
    return [("Oscillating drop: semi-axis signal and its damped-cosine fit per run", path)]
