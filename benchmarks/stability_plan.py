"""The stability sweep's plan: the base cases, the axes and one RunSpec per (method, axis, value).

See benchmarks.stability for what the axes are and how a run is judged. Every run starts from an
IC consistent with its own constants: the drop at the density of its Laplace pressure under its
own EOS, the outer phase at its own reference density (the scene's IC masses scaled per phase).
"""

import math
import os
from dataclasses import dataclass

import numpy as np

from analysis.normal_modes import lamb_period
from ics.kernels import DEFAULT_KERNEL

from . import timestep
from .runner import make_setup
from .scenes import hydrostatic as tank_ic
from .scenes import sound_wave as sound_ic
from .scenes.oscillating_droplet import ic as drop_ic
from .spec import RunSpec
DT_FLOOR_FACTOR = 1e-3
"""MinSizeTimestep = this times the estimated initial step: below it the step has collapsed."""
WALL_CAP_FACTOR = 10.0
"""Wall-clock cap per run: this times the estimated run time, plus WALL_CAP_MIN seconds."""
WALL_CAP_MIN = 60.0
"""Seconds added to every run's wall-clock cap."""
ASSUMED_RATE = 1.5e5
"""Particle updates per second at h/dx = 1.5 used for the run-time estimate (MFM, 2D, one core)."""
SNAPSHOTS_PER_PERIOD = 20
"""Snapshots per Lamb period of the drop runs (the period fit and the checks use them)."""
DROP_BASE = {"N": 32, "hdx": 1.5, "sigma": 10.0, "density_ratio": 1e3, "viscosity_ratio": 100.0,
             "courant": 0.25, "sound_factor": 1.0, "periods": 2.0}
"""Base case of the drop axes."""
SOUND_BASE = {"N": 32, "hdx": 1.5, "courant": 0.25, "periods": 4.0}
"""Base case of the sound-wave axis (periods of L / a)."""
QUICK_DROP_BASE = dict(DROP_BASE, N=16, periods=1.0)
"""The drop base case of --quick."""
QUICK_SOUND_BASE = dict(SOUND_BASE, N=16, periods=4.0)
"""The sound-wave base case of --quick."""
TANK_BASE = {"N": 32, "hdx": 1.5, "density_ratio": tank_ic.DENSITY_RATIO, "courant": 0.25,
             "tmax": tank_ic.DEFAULT_TMAX}
"""Base case of the tank axes: the hydrostatic scene's own (walls_2d), to t = 5 (50 sound crossings)."""
QUICK_TANK_BASE = dict(TANK_BASE, N=16, tmax=1.0)
"""The tank base case of --quick (the tradeoff's quick tank end time)."""
TANK_SNAPSHOTS = 20
"""Snapshots of a tank run (the spurious-flow and pressure-profile checks read them all)."""
BASES = {"drop": (DROP_BASE, QUICK_DROP_BASE), "sound": (SOUND_BASE, QUICK_SOUND_BASE),
         "tank": (TANK_BASE, QUICK_TANK_BASE)}
"""Per scene of the axes: the base case (default, --quick)."""


@dataclass
class Axis:
    """One stability axis: the scene ("drop", "sound" or "tank"), the knob it varies, its values
    (default and --quick; None: not in --quick) and a label for tables and maps."""

    scene: str
    knob: str
    values: tuple
    quick_values: tuple
    label: str


AXES = {
    "density_ratio": Axis("drop", "density_ratio", (1.0, 10.0, 100.0, 1e3, 1e4), (10.0, 1e4),
                          "density ratio rho_d / rho_o"),
    "viscosity_ratio": Axis("drop", "viscosity_ratio", (1.0, 10.0, 100.0, 1e3, 1e4), None,
                            "viscosity ratio mu_d / mu_o"),
    "sigma": Axis("drop", "sigma", (1.0, 10.0, 100.0, 1e3, 1e4), (1e4,), "surface tension sigma"),
    "courant": Axis("drop", "courant", (0.1, 0.25, 0.5, 1.0), (1.0,), "CourantFac (drop)"),
    "courant_sound": Axis("sound", "courant", (0.25, 0.4, 0.5, 0.6, 0.8, 1.0), (0.25, 1.0),
                          "CourantFac (sound wave)"),
    "hdx": Axis("drop", "hdx", (1.0, 1.25, 1.5, 2.0, 3.0), (1.0,), "h/dx"),
    "mach": Axis("drop", "sound_factor", (2.0, 1.0, 0.5, 0.25, 0.125, 0.0625), (0.125,),
                 "sound speeds x factor (Mach number)"),
    "long": Axis("drop", "periods", (10.0,), None, "run length in Lamb periods"),
    "density_ratio_tank": Axis("tank", "density_ratio", (1.0, 10.0, 100.0, 1e3, 1e4), (10.0, 1e4),
                               "density ratio rho_l / rho_g (tank)"),
    "courant_tank": Axis("tank", "courant", (0.1, 0.25, 0.5, 0.75, 1.0), (0.25, 1.0), "CourantFac (tank)"),
}
"""The axes, in the order of the tables and maps."""


def drop_constants(knobs):
    """Return the drop case's per-phase constants: rho0, a, gamma, mu (lists, phase 0 the drop)."""
    rho_o = drop_ic.DENSITY[0] / knobs["density_ratio"]
    a_d = drop_ic.SOUND_SPEED[0] * knobs["sound_factor"]
    a_o = drop_ic.SOUND_SPEED[1] * knobs["sound_factor"] * math.sqrt(drop_ic.DENSITY[1] / rho_o)
    mu_d = drop_ic.VISCOSITY[0]
    return {"rho0": [drop_ic.DENSITY[0], rho_o], "a": [a_d, a_o], "gamma": list(drop_ic.POLYTROPIC_INDEX),
            "mu": [mu_d, mu_d / knobs["viscosity_ratio"]]}


def drop_density(knobs):
    """Density of the drop at its Laplace pressure p0 + sigma / R under the case's Tait EOS."""
    c = drop_constants(knobs)
    p_in = drop_ic.BACKGROUND_PRESSURE + knobs["sigma"] / drop_ic.RADIUS
    return timestep.tait_density(p_in, c["rho0"][0], c["a"][0], c["gamma"][0], drop_ic.BACKGROUND_PRESSURE)


def drop_mach(knobs):
    """Return max|u0| / a_d of the drop's initial velocity field (eqs. 19-20) on a fine grid."""
    x = np.linspace(-drop_ic.RADIUS, drop_ic.RADIUS, 401)
    X, Y = np.meshgrid(x, x)
    R = np.hypot(X, Y)
    ux, uy = drop_ic.initial_velocity(X, Y, R)
    speed = np.where(R < drop_ic.RADIUS, np.hypot(ux, uy), 0.0)
    return float(speed.max() / drop_constants(knobs)["a"][0])


def drop_timestep_estimate(knobs):
    """Estimated initial step of the drop case: benchmarks.timestep's acoustic limit with the
    compressed drop's sound speed and the outer phase's, the viscous and the capillary limits
    (the acceleration limit needs the forces), on the lattice spacing L/N."""
    c = drop_constants(knobs)
    dx = drop_ic.BOX_SIZE / knobs["N"]
    c_d = timestep.tait_sound_speed(drop_density(knobs), c["rho0"][0], c["a"][0], c["gamma"][0])
    nu = max(mu / rho for mu, rho in zip(c["mu"], c["rho0"]))
    return min(timestep.acoustic(knobs["courant"], dx, max(c_d, c["a"][1])), float(timestep.viscous(dx, nu)),
               float(timestep.capillary(dx, timestep.capillary_coefficients(c["rho0"], knobs["sigma"]).min())))


def drop_period(knobs):
    """Lamb's n = 2 period of the drop case with both of its densities."""
    rho = drop_constants(knobs)["rho0"]
    return lamb_period(knobs["sigma"], drop_ic.RADIUS, rho[0], rho[1], 2)


def drop_setup(method, knobs, run_dir, nranks=1):
    """Return the RunSpec of one drop run with the knobs' values."""
    c = drop_constants(knobs)
    period = drop_period(knobs)
    dt0 = drop_timestep_estimate(knobs)
    tmax = knobs["periods"] * period
    # the scene's IC puts the drop at rho_d(p0 + sigma/R) of the scene's EOS and the outer
    # phase at 0.001: scale each phase's masses to this case's densities
    p_in = drop_ic.BACKGROUND_PRESSURE + knobs["sigma"] / drop_ic.RADIUS
    scale_d = drop_density(knobs) / drop_ic.tait_density(p_in, 0)
    scale_o = c["rho0"][1] / drop_ic.DENSITY[1]
    params = {"CourantFac": knobs["courant"], "TimeBetSnapshot": period / SNAPSHOTS_PER_PERIOD,
              "MaxSizeTimestep": period / SNAPSHOTS_PER_PERIOD,
              "MinSizeTimestep": DT_FLOOR_FACTOR * dt0, "PhaseReferenceDensity": c["rho0"],
              "PhaseSoundSpeed": c["a"], "PhasePolytropicIndex": c["gamma"], "PhaseDynamicViscosity": c["mu"],
              "TimeLimitCPU": wall_cap(tmax / dt0, knobs["N"] ** 2, knobs["hdx"])}
    return make_setup("oscillating_droplet", method, N=knobs["N"], dims=2, hdx=knobs["hdx"], nranks=nranks,
                      run_dir=run_dir, tmax=tmax, options={"sigma": knobs["sigma"]}, set_params=params,
                      mass_scale={0: scale_d, 1: scale_o})


def sound_setup(method, knobs, run_dir, nranks=1):
    """Return the RunSpec of one sound-wave run with the knobs' values."""
    dx = sound_ic.BOX_SIZE / knobs["N"]
    period = sound_ic.BOX_SIZE / sound_ic.SOUND_SPEED
    dt0 = timestep.acoustic(knobs["courant"], dx, sound_ic.SOUND_SPEED)  # gamma = 1: c = a, the wave is slow
    tmax = knobs["periods"] * period
    params = {"CourantFac": knobs["courant"], "TimeBetSnapshot": period / 8, "MaxSizeTimestep": period / 8,
              "MinSizeTimestep": DT_FLOOR_FACTOR * dt0,
              "TimeLimitCPU": wall_cap(tmax / dt0, knobs["N"] ** 2, knobs["hdx"])}
    return make_setup("sound_wave", method, N=knobs["N"], dims=2, hdx=knobs["hdx"], nranks=nranks,
                      run_dir=run_dir, tmax=tmax, set_params=params)


def tank_timestep_estimate(knobs):
    """Estimated initial step of the tank: the acoustic limit with the sound speed of the liquid
    compressed at the bottom (the gas's, gamma = 1, is its a), the viscous limit and the scene's
    MaxSizeTimestep, on the lattice spacing sqrt(dx dy) (gravity's 0.25 sqrt(h / g) is far above)."""
    geom = tank_ic.tank_geometry(knobs["N"], knobs["hdx"], DEFAULT_KERNEL)[2]
    dx = math.sqrt(geom["dx"] * geom["dy"])
    ratio = knobs["density_ratio"]
    rho0, mu = tank_ic.phase_constants(ratio)
    bottom = tank_ic.density(0, tank_ic.pressure(0.0, ratio), ratio)
    c = max(timestep.tait_sound_speed(bottom, rho0[0], tank_ic.SOUND_SPEED[0], tank_ic.GAMMA[0]),
            tank_ic.SOUND_SPEED[1])
    nu = max(m / r for m, r in zip(mu, rho0))
    return float(min(timestep.acoustic(knobs["courant"], dx, c), timestep.viscous(dx, nu), tank_ic.MAX_STEP))


def tank_setup(method, knobs, run_dir, nranks=1):
    """Return the RunSpec of one tank run: the hydrostatic scene at the knobs' density ratio
    (option density_ratio: the gas's rho0 and mu, the IC's exact profile) and CourantFac."""
    dt0 = tank_timestep_estimate(knobs)
    particles = len(tank_ic.tank_geometry(knobs["N"], knobs["hdx"], DEFAULT_KERNEL)[0])  # walls too
    tmax = knobs["tmax"]
    params = {"CourantFac": knobs["courant"], "TimeBetSnapshot": tmax / TANK_SNAPSHOTS,
              "MinSizeTimestep": DT_FLOOR_FACTOR * dt0,
              "TimeLimitCPU": wall_cap(tmax / dt0, particles, knobs["hdx"])}
    return make_setup("hydrostatic", method, N=knobs["N"], dims=2, hdx=knobs["hdx"], nranks=nranks,
                      run_dir=run_dir, tmax=tmax, options={"density_ratio": knobs["density_ratio"]},
                      set_params=params)


def estimated_seconds(steps, particles, hdx):
    """Return the estimated CPU seconds of `steps` steps of `particles` particles at h/dx."""
    return steps * particles * (hdx / 1.5) ** 2 / ASSUMED_RATE


def wall_cap(steps, particles, hdx):
    """Return the wall-clock cap (s) of a run of `steps` steps of `particles` particles."""
    return round(WALL_CAP_MIN + WALL_CAP_FACTOR * estimated_seconds(steps, particles, hdx), 1)


@dataclass
class Case:
    """One planned run: method, axis name, the knob's value, all knob values, its setup."""

    method: str
    axis: str
    value: float
    knobs: dict
    setup: RunSpec


def value_slug(value):
    """Return a folder-safe text of an axis value (e.g. 1e+04 -> 1e4, 0.25 -> 0.25)."""
    return f"{value:g}".replace("+0", "").replace("+", "")


def plan(methods, axes, quick, N=None, work=".", nranks=1):
    """Return the Cases of the sweep: every method x axis x value."""
    cases = []
    for method in methods:
        for name in axes:
            axis = AXES[name]
            values = axis.quick_values if quick else axis.values
            if not values:
                continue
            base = dict(BASES[axis.scene][1 if quick else 0])
            if N:
                base["N"] = N
            for value in values:
                knobs = dict(base, **{axis.knob: value})
                run_dir = os.path.join(work, method, f"{name}_{value_slug(value)}")
                maker = {"drop": drop_setup, "sound": sound_setup, "tank": tank_setup}[axis.scene]
                cases.append(Case(method, name, value, knobs, maker(method, knobs, run_dir, nranks)))
    return cases


def run_key(case):
    """What makes two cases the same run: method, scene and every knob value."""
    return case.method, AXES[case.axis].scene, tuple(sorted(case.knobs.items()))
