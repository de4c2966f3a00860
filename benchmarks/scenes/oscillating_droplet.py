"""Oscillating drop (paper III-B): period of the n = 2 mode against Lamb's, density ratio 1000.

Metrics (analysis.droplet.analyse_oscillating): period (damped-cosine fit of the semi-axis
signal from FIT_START to PERIODS Lamb periods), period_theory (Lamb with both densities, R = 0.2),
period_rel_error, period_undamped (the fit with its damping put back), damping,
periods_fitted, period_quarter (the same fit on the quarter-drop signal), and the time
series; the run's signal and fit are drawn into run_dir/oscillation.png. Beside Lamb's
inviscid period: damping_theory (the drop viscosity's decay rate of the mode, 4 nu / R^2 in
2D), period_theory_viscous (Lamb's frequency damped by it, the period a correct viscous drop
has: +3.5 % over Lamb's at sigma = 0.5, +0.2 % at 10) and period_viscous_rel_error.

SPH runs are built with SPH_TRANSPORT_VELOCITY (Adami et al. 2010's pressure force on p - p0,
and Adami et al. 2013's transport velocity for the uniform p0; hydro/sph/hydro_sph.h). At
density ratio 1000 the paper's (16) misses the period by +18 % at sigma = 10 with 14400
particles; the 2010 force alone by -3.4 %, and by -16 % at sigma = 1 (3600 particles), where
p0 makes the particle lattice an elastic solid. The square drop (density ratio 1) and the
KH jet keep the paper's SPH.

Options read from the setup when present (benchmarks.sweep.SceneSetup carries them):
  sigma (default SIGMA) and surface_tension (default True). The end time the runner
  fills in is PERIODS Lamb periods of sigma = 1; benchmarks.sweep sets it per sigma.
"""

import os

from analysis import droplet as analysis
from analysis.droplet_figures import fig_oscillation
from ics import oscillating_droplet as ic

from . import capillary
from .capillary import surface_tension_on

DEFAULT_N = ic.DEFAULT_N
"""Default particles per side (14400 particles in 2D)."""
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


def flags(setup):
    """Config.sh flags: the capillary scenes' ones, and Adami's transport velocity for SPH."""
    extra = ["SPH_TRANSPORT_VELOCITY"] if setup.method == "sph" else []
    return capillary.flags(setup) + extra


def sigma_of(setup):
    """Return the run's sigma (setup.sigma if set, else SIGMA)."""
    return float(getattr(setup, "sigma", None) or SIGMA)


def theory_period(sigma, dims):
    """Return Lamb's n = 2 period with both densities for the drop of ics.oscillating_droplet."""
    return analysis.lamb_period(sigma, ic.RADIUS, ic.DENSITY[0], ic.DENSITY[1], dims)


def end_time(sigma, dims, periods=PERIODS):
    """Return the end time that covers `periods` Lamb periods of sigma."""
    return periods * theory_period(sigma, dims)


DEFAULT_TMAX = end_time(SIGMA, 2)
"""Default end time: PERIODS Lamb periods of the 2D drop at sigma = 1."""


def params(setup):
    """Parameter-file tags of the oscillating drop (the paper's III-B constants)."""
    tags = {
        "TimeBegin": 0.0,
        "TimeMax": setup.tmax,
        "TimeBetSnapshot": theory_period(sigma_of(setup), setup.dims) / SNAPSHOTS_PER_PERIOD,
        "CourantFac": 0.25,
        "MaxSizeTimestep": 1e-3,
        "MinSizeTimestep": 0.0,
        "BoxSize": ic.BOX_SIZE,
        "DesNumNgb": 0,
        "BackgroundPressure": ic.BACKGROUND_PRESSURE,
        "PhaseReferenceDensity": list(ic.DENSITY),
        "PhaseSoundSpeed": list(ic.SOUND_SPEED),
        "PhasePolytropicIndex": list(ic.POLYTROPIC_INDEX),
        "PhaseDynamicViscosity": list(ic.VISCOSITY),
    }
    if surface_tension_on(setup):
        tags["SurfaceTensionCoeff"] = sigma_of(setup)
    return tags


def make_ic(setup):
    """The lattice drop of ics.oscillating_droplet, pressurised to the run's Laplace jump."""
    sigma = sigma_of(setup) if surface_tension_on(setup) else 0.0
    return ic.make(setup.N, setup.dims, setup.hdx, setup.kernel, sigma=sigma)


def analyse(outdir, setup):
    """The oscillating-drop metrics of analysis.droplet.analyse_oscillating and the signal's figure."""
    sigma = sigma_of(setup)
    result = analysis.analyse_oscillating(outdir, sigma, setup.dims, ic.RADIUS, ic.DENSITY[0],
                                          ic.DENSITY[1], t_fit_start=FIT_START * theory_period(sigma, setup.dims))
    r_area = ic.area_radius(setup.N, setup.dims)
    result["sigma"] = sigma
    result["radius_lattice"] = r_area
    result["period_theory_lattice_radius"] = analysis.lamb_period(sigma, r_area, ic.DENSITY[0],
                                                                  ic.DENSITY[1], setup.dims)
    # the drop is viscous: its physical period is longer than Lamb's inviscid one
    nu = ic.DROP_KINEMATIC_VISCOSITY
    viscous = analysis.viscous_lamb_period(sigma, ic.RADIUS, ic.DENSITY[0], ic.DENSITY[1], nu, setup.dims)
    result["damping_theory"] = analysis.viscous_damping_rate(nu, ic.RADIUS, setup.dims)
    result["period_theory_viscous"] = viscous
    result["period_viscous_rel_error"] = (result["period"] - viscous) / viscous
    figure = os.path.join(setup.run_dir, "oscillation.png")
    fig_oscillation(result["times"], result["axes_signal"], figure, fit=result.get("fit"),
                    title=f"{setup.method.upper()}, sigma = {sigma:g}, N = {setup.N}")
    result["figure"] = figure
    return result


def compare_figures(runs, fig_dir):
    """Every run's semi-axis signal in one figure (runs: list of (label, outdir, metrics)); [(caption, path)]."""
    from analysis.droplet_figures import fig_oscillation_compare

    path = fig_oscillation_compare([(label, m) for label, _, m in runs],
                                   os.path.join(fig_dir, "oscillation_signals.png"))
    return [("Oscillating drop: semi-axis signal and its damped-cosine fit per run", path)]
