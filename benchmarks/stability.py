"""`python -m benchmarks stability [--out DIR] [--quick] [--methods mfm,sph] [--axes a,b,...]
[--N n] [--np k] [--reuse] [--dry-run]`: numerical stability beyond the comfortable range.

Each axis varies one setting away from a base case and keeps the others at their base values;
every run is classified stable or failed, with the reason. The base case is the oscillating
drop of paper III-B (benchmarks.scenes.oscillating_droplet: density ratio 1000, viscosity
ratio 100, impedance-matched sound speeds 30 / 359, gamma 7 / 1) at sigma = 10 (Lamb period
0.0726, three times shorter than at sigma = 1, so that more runs fit the hour), N = 32
particles per side (R/dx = 6.4), h/dx = 1.5, CourantFac 0.25, two Lamb periods. The axes:
  density_ratio    rho_d / rho_o from 1 to 1e4; the outer sound speed follows so that both
                   phases keep the same B (impedance matching), a_o = 359 sqrt(0.001 / rho_o)
  viscosity_ratio  mu_d / mu_o from 1 to 1e4 (mu_d = 0.05)
  sigma            surface tension from 1 to 1e4; above ~500 (N = 32) the capillary limit
                   0.25 sqrt(rhobar h^3 / (2 pi sigma)) sets the step instead of the acoustic one,
                   and above ~100 the Laplace pressure sigma / R nears the drop's B = 129
  courant          CourantFac from 0.1 to 1.0, the most the engine accepts (src/runparams.c)
  courant_sound    the same on the linear sound wave (one phase, inviscid), where the
                   acoustic limit alone sets the step; in the drop the acceleration limit
                   0.25 sqrt(h / |a|) of the light phase takes over above C ~ 0.5
  hdx              h/dx from 1.0 to 3.0
  mach             both sound speeds scaled by a factor 2 ... 1/16: Mach number max|u0| / a_d
                   of the drop's initial field from 0.006 to 0.2
  long             ten Lamb periods
Every run starts from an IC consistent with its own constants: the drop at the density of its
Laplace pressure under its own EOS, the outer phase at its own reference density (the scene's
IC masses scaled per phase).

Classification (first reason found, in this order; all reasons are kept):
  non-finite             the engine stopped on a non-finite position, velocity, acceleration,
                         density, pressure or smoothing length (its message names the step,
                         particle ID and quantity; the state at failure is saved apart)
  time-step collapse     the step fell below MinSizeTimestep, set per run to DT_FLOOR_FACTOR
                         times the estimated initial step (acoustic with the compressed drop's
                         sound speed, viscous, capillary); or the wall-clock cap stopped a run
                         whose last step was below DT_SLOW_FACTOR times its first
  engine error           any other non-zero exit (the first 'error:' line is kept)
  timeout                the wall-clock cap (TimeLimitCPU) stopped a run whose step had not
                         collapsed: slower than WALL_CAP_FACTOR times the estimate
  interpenetration       at some snapshot at least max(1, INTRUDED_FRACTION x the smaller
                         phase's particle count) particles have >= INTRUDED_SHARE of their
                         kernel neighbours (r < H, at least MIN_NEIGHBOURS of them) in the other
                         phase: a particle of one phase about a kernel radius deep in the other
  kinetic-energy growth  the scenes have no forcing. The sound wave's kinetic energy is constant:
                         growth is its largest KE (conservation.txt) above KE_GROWTH_FACTOR times
                         KE(t = 0). The drop's KE is no such reference: the lattice drop's
                         staircase surface and its discrete Laplace balance release energy in the
                         first oscillations (at sigma = 10, N = 32 the KE rises to ~25 x KE(0),
                         the imposed U0 = 1 field being small beside it), the only sources there
                         are; growth is the largest KE over the second half of the run above
                         KE_GROWTH_FACTOR times the largest over the first quarter
  clumping               at some snapshot more than PAIRED_FRACTION of the particles have a
                         neighbour closer than PAIR_DISTANCE times their own spacing (m/rho)^(1/d)
  compressibility        (two phases) at some snapshot the volume sum(m / rho) of a phase differs
                         from its initial value by more than VOLUME_CHANGE: a drop whose area is off by
                         3 % has its radius, and so its Lamb period (~R^1.5), off by ~2 %, an
                         error of the artificial sound speed (bulk modulus gamma B against the
                         Laplace and dynamic pressures) the size of the methods' own
A failed run's outputs are checked: every snapshot written before the failure, conservation.txt
and the failure snapshot must read back (outputs_intact in stability.json).

Writes DIR/stability.json (every run: setup, status, reasons, the engine's failure message,
metrics), DIR/stability.md (criteria, one table per axis, methods side by side),
DIR/stability_map_<method>.png (one row per axis, a cell per value coloured by the reason) and
DIR/command.txt. DIR defaults to benchmarks/results/stability (stability_quick with --quick);
run folders go to benchmarks/results/runs/<DIR name>/ (git-ignored) when DIR is under
benchmarks/results, else DIR/runs. --quick: N = 16, one period, a few values per axis (under a
minute on one core). --dry-run lists the runs with their estimated cost; the defaults (64
distinct runs, the base case once) take about half an hour on one core.
"""

import json
import math
import os
import shlex
import sys
from dataclasses import dataclass

import numpy as np

from analysis.blowup import KE_GROWTH_FACTOR, kinetic_energy_growth, read_conservation_quietly
from analysis.droplet import analyse_oscillating, lamb_period
from analysis.snapshot import list_snapshots, read_snapshot
from ics import oscillating_droplet as drop_ic
from ics import sound_wave as sound_ic

from . import cli
from .perf import git_revision, machine
from .run_setup import METHOD_FLAGS, PACKAGE_DIR
from .runner import make_setup
from .variant import VariantSetup, run_variant, work_dir

RESULTS_DIR = os.path.join(PACKAGE_DIR, "results")
"""benchmarks/results: tables and figures; run folders under its git-ignored runs/."""

DT_FLOOR_FACTOR = 1e-3
"""MinSizeTimestep = this times the estimated initial step: below it the step has collapsed."""
DT_SLOW_FACTOR = 0.1
"""A run stopped by the wall-clock cap with its last step below this times its first: collapse."""
WALL_CAP_FACTOR = 10.0
"""Wall-clock cap per run: this times the estimated run time, plus WALL_CAP_MIN seconds."""
WALL_CAP_MIN = 60.0
"""Seconds added to every run's wall-clock cap."""
ASSUMED_RATE = 1.5e5
"""Particle updates per second at h/dx = 1.5 used for the run-time estimate (MFM, 2D, one core)."""
INTRUDED_SHARE = 0.9
"""A particle with at least this share of its kernel neighbours in the other phase is intruded."""
INTRUDED_FRACTION = 0.01
"""Interpenetration: intruded particles above this fraction of the smaller phase (at least one)."""
MIN_NEIGHBOURS = 4
"""Fewer kernel neighbours than this and a particle is not judged for intrusion."""
PAIR_DISTANCE = 0.3
"""Clumping: a neighbour closer than this times the particle's own spacing (m/rho)^(1/d)."""
PAIRED_FRACTION = 0.01
"""Clumping: more than this fraction of the particles so close to a neighbour."""
VOLUME_CHANGE = 0.03
"""Compressibility: |V(t) / V(0) - 1| of a phase's volume sum(m / rho) above this."""
MAX_ANALYSED_SNAPSHOTS = 40
"""Snapshots examined for interpenetration, clumping and density (evenly spaced, the last included)."""
SNAPSHOTS_PER_PERIOD = 20
"""Snapshots per Lamb period of the drop runs (the period fit and the checks use them)."""

REASONS = {
    "stable": "#4daf4a",
    "non-finite": "#000000",
    "time-step collapse": "#984ea3",
    "engine error": "#777777",
    "timeout": "#a65628",
    "interpenetration": "#ff7f00",
    "kinetic-energy growth": "#e41a1c",
    "clumping": "#377eb8",
    "compressibility": "#dede00",
    "not run": "#ffffff",
}
"""Outcome classes in order of precedence (after 'stable') and their colours in the maps."""

DROP_BASE = {"N": 32, "hdx": 1.5, "sigma": 10.0, "density_ratio": 1e3, "viscosity_ratio": 100.0,
             "courant": 0.25, "sound_factor": 1.0, "periods": 2.0}
"""Base case of the drop axes."""
SOUND_BASE = {"N": 32, "hdx": 1.5, "courant": 0.25, "periods": 4.0}
"""Base case of the sound-wave axis (periods of L / a)."""
QUICK_DROP_BASE = dict(DROP_BASE, N=16, periods=1.0)
"""The drop base case of --quick."""
QUICK_SOUND_BASE = dict(SOUND_BASE, N=16, periods=4.0)
"""The sound-wave base case of --quick."""


@dataclass
class Axis:
    """One stability axis: the scene ("drop" or "sound"), the knob it varies, its values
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
}
"""The axes, in the order of the tables and maps."""


# ---------------------------------------------------------------- the runs

def drop_constants(knobs):
    """Return the drop case's per-phase constants: rho0, a, gamma, mu (lists, phase 0 the drop)."""
    rho_o = drop_ic.DENSITY[0] / knobs["density_ratio"]
    a_d = drop_ic.SOUND_SPEED[0] * knobs["sound_factor"]
    a_o = drop_ic.SOUND_SPEED[1] * knobs["sound_factor"] * math.sqrt(drop_ic.DENSITY[1] / rho_o)
    mu_d = drop_ic.VISCOSITY[0]
    return {"rho0": [drop_ic.DENSITY[0], rho_o], "a": [a_d, a_o], "gamma": list(drop_ic.POLYTROPIC_INDEX),
            "mu": [mu_d, mu_d / knobs["viscosity_ratio"]]}


def tait_density(p, rho0, a, gamma, p0=drop_ic.BACKGROUND_PRESSURE):
    """Density at pressure p of the Tait EOS p = p0 + B ((rho/rho0)^gamma - 1), B = rho0 a^2 / gamma."""
    return rho0 * (1.0 + (p - p0) * gamma / (rho0 * a**2)) ** (1.0 / gamma)


def drop_mach(knobs):
    """Return max|u0| / a_d of the drop's initial velocity field (eqs. 19-20) on a fine grid."""
    x = np.linspace(-drop_ic.RADIUS, drop_ic.RADIUS, 401)
    X, Y = np.meshgrid(x, x)
    R = np.hypot(X, Y)
    ux, uy = drop_ic.initial_velocity(X, Y, R)
    speed = np.where(R < drop_ic.RADIUS, np.hypot(ux, uy), 0.0)
    return float(speed.max() / drop_constants(knobs)["a"][0])


def drop_timestep_estimate(knobs):
    """Estimated initial step of the drop case (acoustic with the compressed drop's sound speed,
    viscous, capillary; the engine's criteria of src/timestep.h and surface_tension/)."""
    c = drop_constants(knobs)
    dx = drop_ic.BOX_SIZE / knobs["N"]
    h = 1.5 * dx  # the step limits use h = 1.5 dx whatever the kernel size
    p_in = drop_ic.BACKGROUND_PRESSURE + knobs["sigma"] / drop_ic.RADIUS
    rho_d = tait_density(p_in, c["rho0"][0], c["a"][0], c["gamma"][0])
    c_d = c["a"][0] * (rho_d / c["rho0"][0]) ** (0.5 * (c["gamma"][0] - 1.0))
    dt = knobs["courant"] * h / max(c_d, c["a"][1])
    nu = max(mu / rho for mu, rho in zip(c["mu"], c["rho0"]))
    dt = min(dt, 0.125 * h * h / nu)
    rhobar = 0.5 * (rho_d + c["rho0"][1])
    return min(dt, 0.25 * math.sqrt(rhobar * h**3 / (2.0 * math.pi * knobs["sigma"])))


def drop_period(knobs):
    """Lamb's n = 2 period of the drop case with both of its densities."""
    rho = drop_constants(knobs)["rho0"]
    return lamb_period(knobs["sigma"], drop_ic.RADIUS, rho[0], rho[1], 2)


def drop_setup(method, knobs, run_dir, nranks=1):
    """Return the VariantSetup of one drop run with the knobs' values."""
    c = drop_constants(knobs)
    period = drop_period(knobs)
    dt0 = drop_timestep_estimate(knobs)
    tmax = knobs["periods"] * period
    # the scene's IC puts the drop at rho_d(p0 + sigma/R) of the scene's EOS and the outer
    # phase at 0.001: scale each phase's masses to this case's densities
    p_in = drop_ic.BACKGROUND_PRESSURE + knobs["sigma"] / drop_ic.RADIUS
    scale_d = tait_density(p_in, c["rho0"][0], c["a"][0], c["gamma"][0]) / drop_ic.tait_density(p_in, 0)
    scale_o = c["rho0"][1] / drop_ic.DENSITY[1]
    base = make_setup("oscillating_droplet", method, N=knobs["N"], dims=2, hdx=knobs["hdx"], nranks=nranks,
                      run_dir=run_dir, tmax=tmax)
    params = {"CourantFac": knobs["courant"], "TimeBetSnapshot": period / SNAPSHOTS_PER_PERIOD,
              "MaxSizeTimestep": period / SNAPSHOTS_PER_PERIOD,
              "MinSizeTimestep": DT_FLOOR_FACTOR * dt0, "PhaseReferenceDensity": c["rho0"],
              "PhaseSoundSpeed": c["a"], "PhasePolytropicIndex": c["gamma"], "PhaseDynamicViscosity": c["mu"],
              "TimeLimitCPU": wall_cap(tmax / dt0, knobs["N"] ** 2, knobs["hdx"])}
    return VariantSetup(**base.as_dict(), options={"sigma": knobs["sigma"]}, set_params=params,
                        mass_scale={0: scale_d, 1: scale_o})


def sound_setup(method, knobs, run_dir, nranks=1):
    """Return the VariantSetup of one sound-wave run with the knobs' values."""
    dx = sound_ic.BOX_SIZE / knobs["N"]
    period = sound_ic.BOX_SIZE / sound_ic.SOUND_SPEED
    dt0 = knobs["courant"] * 1.5 * dx / sound_ic.SOUND_SPEED
    tmax = knobs["periods"] * period
    base = make_setup("sound_wave", method, N=knobs["N"], dims=2, hdx=knobs["hdx"], nranks=nranks,
                      run_dir=run_dir, tmax=tmax)
    params = {"CourantFac": knobs["courant"], "TimeBetSnapshot": period / 8, "MaxSizeTimestep": period / 8,
              "MinSizeTimestep": DT_FLOOR_FACTOR * dt0,
              "TimeLimitCPU": wall_cap(tmax / dt0, knobs["N"] ** 2, knobs["hdx"])}
    return VariantSetup(**base.as_dict(), set_params=params)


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
    setup: VariantSetup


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
            base = dict((QUICK_DROP_BASE if quick else DROP_BASE) if axis.scene == "drop"
                        else (QUICK_SOUND_BASE if quick else SOUND_BASE))
            if N:
                base["N"] = N
            for value in values:
                knobs = dict(base, **{axis.knob: value})
                run_dir = os.path.join(work, method, f"{name}_{value_slug(value)}")
                maker = drop_setup if axis.scene == "drop" else sound_setup
                cases.append(Case(method, name, value, knobs, maker(method, knobs, run_dir, nranks)))
    return cases


# ---------------------------------------------------------------- the checks

def pair_statistics(pos, phase, H, box, dims, chunk=512):
    """Per particle: kernel neighbours (0 < r < H_i), those of another phase, and the nearest
    neighbour distance, by brute force over the periodic box (minimum image)."""
    x = pos[:, :dims]
    n = len(x)
    n_ngb, n_other, nearest = np.zeros(n, int), np.zeros(n, int), np.full(n, np.inf)
    for start in range(0, n, chunk):
        stop = min(start + chunk, n)
        d = x[start:stop, None, :] - x[None, :, :]
        d -= box * np.round(d / box)
        r = np.sqrt(np.sum(d * d, axis=2))
        r[np.arange(stop - start), np.arange(start, stop)] = np.inf  # no self pair
        inside = r < H[start:stop, None]
        n_ngb[start:stop] = inside.sum(axis=1)
        n_other[start:stop] = (inside & (phase[None, :] != phase[start:stop, None])).sum(axis=1)
        nearest[start:stop] = r.min(axis=1)
    return n_ngb, n_other, nearest


def intruded(n_ngb, n_other):
    """Mask of the particles with at least INTRUDED_SHARE of their kernel neighbours of another phase."""
    return (n_ngb >= MIN_NEIGHBOURS) & (n_other >= INTRUDED_SHARE * np.maximum(n_ngb, 1))


def intrusion_threshold(phase):
    """Intruded particles that make interpenetration: max(1, INTRUDED_FRACTION x smaller phase)."""
    counts = np.bincount(phase)
    counts = counts[counts > 0]
    if len(counts) < 2:
        return None  # one phase: nothing to interpenetrate
    return max(1, int(math.ceil(INTRUDED_FRACTION * counts.min())))


def paired_fraction(nearest, mass, rho, dims):
    """Fraction of the particles with a neighbour closer than PAIR_DISTANCE (m/rho)^(1/d)."""
    spacing = (mass / rho) ** (1.0 / dims)
    return float(np.mean(nearest < PAIR_DISTANCE * spacing))


def phase_volumes(mass, rho, phase):
    """Volume sum(m / rho) of each phase (array indexed by phase)."""
    return np.bincount(phase, weights=mass / rho)


def volume_change(mass, rho, phase, volumes0):
    """Largest over the phases of |V / V0 - 1|, V = sum(m / rho) of the phase, V0 at t = 0."""
    volumes = phase_volumes(mass, rho, phase)
    present = volumes0 > 0
    return float(np.max(np.abs(volumes[present] / volumes0[present] - 1.0)))


def density_noise(rho, rho0, phase):
    """Largest over the phases of mean |rho / rho0 - 1| per particle (rho0: its density at t = 0)."""
    rel = np.abs(rho / rho0 - 1.0)
    return float(max(rel[phase == p].mean() for p in np.unique(phase)))


def evenly_spaced(paths, most=MAX_ANALYSED_SNAPSHOTS):
    """Return at most `most` of `paths`, evenly spaced, the first and last included."""
    if len(paths) <= most:
        return list(paths)
    keep = np.unique(np.round(np.linspace(0, len(paths) - 1, most)).astype(int))
    return [paths[k] for k in keep]


def snapshot_checks(outdir, dims=2):
    """Interpenetration, clumping and density measures over the run's snapshots.

    Returns {"intruded_max", "intruded_threshold", "intruded_time", "paired_fraction_max",
    "paired_time", "volume_change_max", "density_noise_max" (informative), "snapshots_checked"}."""
    paths = evenly_spaced(list_snapshots(outdir))
    out = {"intruded_max": 0, "intruded_threshold": None, "intruded_time": None, "paired_fraction_max": 0.0,
           "paired_time": None, "volume_change_max": 0.0, "density_noise_max": 0.0,
           "snapshots_checked": len(paths)}
    rho0 = volumes0 = None
    for path in paths:
        snap = read_snapshot(path)
        phase = snap["CompositionType"].astype(int)
        if rho0 is None:
            rho0 = snap["Density"]
            volumes0 = phase_volumes(snap["Masses"], rho0, phase)
            out["intruded_threshold"] = intrusion_threshold(phase)
        n_ngb, n_other, nearest = pair_statistics(snap["Coordinates"], phase, snap["SmoothingLength"],
                                                  snap["box_size"], dims)
        count = int(intruded(n_ngb, n_other).sum()) if out["intruded_threshold"] else 0
        if count > out["intruded_max"]:
            out["intruded_max"], out["intruded_time"] = count, snap["time"]
        paired = paired_fraction(nearest, snap["Masses"], snap["Density"], dims)
        if paired > out["paired_fraction_max"]:
            out["paired_fraction_max"], out["paired_time"] = paired, snap["time"]
        if out["intruded_threshold"]:  # two phases: one phase alone fills the box whatever it does
            out["volume_change_max"] = max(out["volume_change_max"],
                                           volume_change(snap["Masses"], snap["Density"], phase, volumes0))
        out["density_noise_max"] = max(out["density_noise_max"], density_noise(snap["Density"], rho0, phase))
    return out


def classify(outcome, checks, growth):
    """Return the run's reasons, most severe first (empty: stable).

    outcome: run_variant's dict; checks: snapshot_checks (or None); growth:
    kinetic_energy_growth (or None)."""
    reasons = []
    failure = outcome.get("failure") or {}
    if outcome["status"] == "failed":
        kind = failure.get("kind")
        reasons.append({"non-finite": "non-finite", "time-step floor": "time-step collapse"}.get(kind, "engine error"))
    elif outcome["status"] == "timeout":
        slowed = outcome.get("dt_last") is not None and outcome["dt_last"] < DT_SLOW_FACTOR * outcome["dt_first"]
        reasons.append("time-step collapse" if slowed else "timeout")
    elif outcome["status"] != "ok":
        reasons.append("engine error")
    if checks:
        threshold = checks["intruded_threshold"]
        if threshold and checks["intruded_max"] >= threshold:
            reasons.append("interpenetration")
    if growth is not None and growth > KE_GROWTH_FACTOR and outcome["status"] == "ok":
        reasons.append("kinetic-energy growth")
    if checks and checks["paired_fraction_max"] > PAIRED_FRACTION:
        reasons.append("clumping")
    if checks and checks["volume_change_max"] > VOLUME_CHANGE:
        reasons.append("compressibility")
    return reasons


def describe_failure(failure):
    """Return one line of what the engine said: step, particle, quantity (or the message)."""
    if not failure:
        return ""
    if failure.get("kind") == "non-finite":
        return (f"step {failure['step']}, t = {failure['time']:.4g}: particle ID {failure['particle_id']} "
                f"non-finite {failure['quantity']}")
    if failure.get("kind") == "time-step floor":
        return f"step {failure['step']}, t = {failure['time']:.4g}: dt = {failure['dt']:.3g} below the floor"
    return (failure.get("message") or failure.get("kind") or "")[:160]


def examine(case, timeout_margin=60.0):
    """Run one case and classify it; return its stability.json entry."""
    setup = case.setup
    cap = setup.set_params["TimeLimitCPU"]
    outcome = run_variant(setup, timeout=cap + timeout_margin, analyse=False)
    entry = {"method": case.method, "axis": case.axis, "value": case.value, "knobs": case.knobs,
             "run_dir": setup.run_dir, "status": outcome["status"], "exit": outcome["exit"],
             "failure": outcome["failure"], "failure_text": describe_failure(outcome["failure"]),
             "outputs": outcome["outputs"], "log_tail": outcome["log_tail"] if outcome["status"] != "ok" else "",
             "min_timestep": setup.set_params["MinSizeTimestep"], "wall_cap": cap}
    summary = outcome["summary"] or {}
    entry.update({k: summary.get(k) for k in ("steps", "cpu_seconds", "wall_seconds", "max_rss_bytes")})
    if AXES[case.axis].scene == "drop":
        entry["mach"] = drop_mach(case.knobs)
        entry["period_theory"] = drop_period(case.knobs)
    checks, growth = None, None
    try:
        table = read_conservation_quietly(setup.output_dir)
        steps = len(table["dt"]) > 1  # row 0 is the initial state, with dt = 0
        outcome["dt_first"] = float(table["dt"][1]) if steps else None
        outcome["dt_last"] = float(table["dt"][-1]) if steps else None
        entry["dt_first"], entry["dt_last"] = outcome["dt_first"], outcome["dt_last"]
        entry["dt_min"] = float(table["dt"][1:].min()) if steps else None
        entry["t_reached"] = float(table["time"][-1]) if len(table["time"]) else None
        reference = "first quarter" if AXES[case.axis].scene == "drop" else "initial"
        growth = kinetic_energy_growth(table["time"], table["kinetic_energy"], reference)
        checks = snapshot_checks(setup.output_dir)
    except (OSError, ValueError, KeyError) as err:
        entry["check_error"] = str(err)
    entry["ke_growth"] = growth
    entry["checks"] = checks
    if outcome["status"] == "ok" and AXES[case.axis].scene == "drop" and case.knobs["periods"] >= 2:
        c = drop_constants(case.knobs)
        try:
            fit = analyse_oscillating(setup.output_dir, case.knobs["sigma"], 2, drop_ic.RADIUS, c["rho0"][0],
                                      c["rho0"][1], t_fit_start=0.25 * entry["period_theory"])
            entry["period_rel_error"] = fit["period_rel_error"]
        except (ValueError, IndexError, FloatingPointError) as err:
            entry["period_error_note"] = str(err)[:120]
    entry["reasons"] = classify(outcome, checks, growth)
    entry["outcome"] = entry["reasons"][0] if entry["reasons"] else "stable"
    with open(os.path.join(setup.run_dir, "outcome.json"), "w") as f:
        json.dump(entry, f, indent=2, default=float)
        f.write("\n")
    return entry


# ---------------------------------------------------------------- report

def value_text(axis, entry):
    """Return the axis value as the tables and maps print it."""
    text = f"{entry['value']:g}"
    if axis == "mach":
        text += f" (Ma {entry['mach']:.2g})"
    return text


def cell_text(entry):
    """Return a table cell: the outcome, with the engine's words or the measure that decided it."""
    if entry is None:
        return "not run"
    out = entry["outcome"]
    checks = entry.get("checks") or {}
    detail = {
        "interpenetration": f"{checks.get('intruded_max')} intruded at t = {checks.get('intruded_time') or 0:.3g}",
        "kinetic-energy growth": f"KE x{entry.get('ke_growth') or 0:.3g}",
        "clumping": f"{100 * checks.get('paired_fraction_max', 0):.2g} % paired",
        "compressibility": f"volume change {100 * checks.get('volume_change_max', 0):.2g} %",
    }.get(out, entry.get("failure_text", ""))
    if out == "stable":
        period = entry.get("period_rel_error")
        detail = f"period error {100 * period:+.2g} %" if period is not None else ""
    return f"**{out}** {detail}".strip() + (f" (+ {', '.join(entry['reasons'][1:])})" if len(entry['reasons']) > 1 else "")


def markdown(record):
    """The markdown summary: criteria, then one table per axis with the methods side by side."""
    methods = record["methods"]
    lines = [f"# Stability at the extremes ({'quick' if record['quick'] else 'full'})", "",
             f"Command: `{record['command']}`; git {record['git'][:10]}; {record['machine']['cpu']}.", "",
             "Base case: " + ", ".join(f"{k} = {v:g}" for k, v in record["drop_base"].items()) +
             " (oscillating drop); sound wave " + ", ".join(f"{k} = {v:g}" for k, v in record["sound_base"].items()) +
             ". One axis varies at a time.", "",
             "Classification (first reason shown, further ones in brackets):", ""]
    lines += [f"- {k}: {v}" for k, v in record["criteria"].items()]
    by_key = {(e["method"], e["axis"], e["value"]): e for e in record["runs"]}
    for name in record["axes"]:
        values = sorted({e["value"] for e in record["runs"] if e["axis"] == name})
        if not values:
            continue
        lines += ["", f"## {AXES[name].label}", "", "| value | " + " | ".join(m.upper() for m in methods) +
                  " | steps | CPU s |", "|---|" + "---|" * (len(methods) + 2)]
        for v in values:
            entries = [by_key.get((m, name, v)) for m in methods]
            first = next(e for e in entries if e)
            steps = " / ".join(str(e["steps"]) if e and e.get("steps") is not None else "-" for e in entries)
            cpu = " / ".join(f"{e['cpu_seconds']:.1f}" if e and e.get("cpu_seconds") is not None else "-"
                             for e in entries)
            lines.append(f"| {value_text(name, first)} | " + " | ".join(cell_text(e) for e in entries) +
                         f" | {steps} | {cpu} |")
    failed = [e for e in record["runs"] if e["status"] != "ok"]
    if failed:
        lines += ["", "## Failed runs: what the engine said, and the outputs", "",
                  "| method | axis | value | status | engine message | outputs intact |", "|---|---|---|---|---|---|"]
        for e in failed:
            intact = (e.get("outputs") or {}).get("intact")
            n = (e.get("outputs") or {}).get("snapshots")
            lines.append(f"| {e['method']} | {e['axis']} | {e['value']:g} | {e['status']} | "
                         f"{(e['failure'] or {}).get('message') or ''} | {intact} ({n} snapshots) |")
    lines += ["", "Maps: " + ", ".join(f"stability_map_{m}.png" for m in methods), ""]
    return "\n".join(lines)


def map_figure(record, method, path):
    """Draw one method's map: a row per axis, a cell per value coloured by the outcome, the base
    case's value framed."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Patch, Rectangle

    rows = [a for a in record["axes"] if any(e["axis"] == a for e in record["runs"])]
    width = max(len({e["value"] for e in record["runs"] if e["axis"] == a}) for a in rows) if rows else 1
    fig, ax = plt.subplots(figsize=(3.5 + 1.1 * width, 1.2 + 0.55 * len(rows)))
    for r, name in enumerate(rows):
        axis = AXES[name]
        base = record["drop_base" if axis.scene == "drop" else "sound_base"][axis.knob]
        entries = sorted((e for e in record["runs"] if e["axis"] == name and e["method"] == method),
                         key=lambda e: e["value"])
        for c, e in enumerate(entries):
            framed = e["value"] == base
            ax.add_patch(Rectangle((c, -r - 1), 1, 1, facecolor=REASONS[e["outcome"]],
                                   edgecolor="black" if framed else "white", linewidth=2 if framed else 1))
            colour = "white" if e["outcome"] in ("non-finite", "time-step collapse", "engine error") else "black"
            ax.text(c + 0.5, -r - 0.5, value_text(name, e).replace(" (", "\n("), ha="center", va="center",
                    fontsize=6.5, color=colour)
    ax.set_xlim(0, width)
    ax.set_ylim(-len(rows), 0)
    ax.set_yticks([-r - 0.5 for r in range(len(rows))])
    ax.set_yticklabels([AXES[a].label for a in rows], fontsize=8)
    ax.set_xticks([])
    used = {e["outcome"] for e in record["runs"] if e["method"] == method}
    ax.legend(handles=[Patch(color=col, label=name) for name, col in REASONS.items() if name in used],
              loc="upper center", bbox_to_anchor=(0.5, -0.02), ncol=4, fontsize=7, frameon=False)
    ax.set_title(f"{method.upper()}: outcome per value, one axis at a time (base framed)", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def criteria():
    """The classification thresholds as the report prints them."""
    return {
        "non-finite": "the engine stopped on a non-finite value (its message: step, particle ID, quantity)",
        "time-step collapse": f"dt below MinSizeTimestep = {DT_FLOOR_FACTOR:g} x the estimated initial step, "
                              f"or stopped by the wall cap with the last dt below {DT_SLOW_FACTOR:g} x the first",
        "engine error": "any other non-zero exit",
        "timeout": f"stopped by the wall cap ({WALL_CAP_FACTOR:g} x the estimate + {WALL_CAP_MIN:g} s), dt not collapsed",
        "interpenetration": f">= max(1, {INTRUDED_FRACTION:g} x smaller phase) particles with >= "
                            f"{100 * INTRUDED_SHARE:g} % of their kernel neighbours in the other phase",
        "kinetic-energy growth": f"sound wave: peak KE > {KE_GROWTH_FACTOR:g} x KE(0); drop: peak KE of the second "
                                 f"half > {KE_GROWTH_FACTOR:g} x peak KE of the first quarter (which holds the release "
                                 "of the lattice drop's excess surface energy; no forcing in the scenes)",
        "clumping": f"> {100 * PAIRED_FRACTION:g} % of particles with a neighbour closer than {PAIR_DISTANCE:g} (m/rho)^(1/d)",
        "compressibility": f"volume sum(m/rho) of a phase off its initial value by > {100 * VOLUME_CHANGE:g} %",
    }


# ---------------------------------------------------------------- command

def default_out(quick):
    """benchmarks/results/stability, or stability_quick with --quick."""
    return os.path.join(RESULTS_DIR, "stability_quick" if quick else "stability")


def add_parser(subparsers):
    """Add the `stability` command's arguments."""
    p = subparsers.add_parser("stability", help="stability maps at the extremes, failure reasons")
    p.add_argument("--out", default=None, help="folder for stability.json, stability.md and the maps")
    p.add_argument("--quick", action="store_true", help="N = 16, short runs, a few values (CI)")
    cli.add_methods(p)
    p.add_argument("--axes", default=",".join(AXES), help=f"comma-separated axes ({', '.join(AXES)})")
    p.add_argument("--N", type=int, default=None, help="particles per side of every case (base case's)")
    cli.add_nranks(p)
    p.add_argument("--reuse", action="store_true", help="keep runs whose outcome.json exists")
    p.add_argument("--dry-run", action="store_true", help="list the runs and their estimated CPU seconds only")


def run_key(case):
    """What makes two cases the same run: method, scene and every knob value."""
    return case.method, AXES[case.axis].scene, tuple(sorted(case.knobs.items()))


def dry_run(cases):
    """Print the planned runs with their estimated CPU seconds (at ASSUMED_RATE); return 0."""
    total, seen = 0.0, set()
    for case in cases:
        cap = case.setup.set_params["TimeLimitCPU"]
        seconds = (cap - WALL_CAP_MIN) / WALL_CAP_FACTOR
        repeat = run_key(case) in seen
        seen.add(run_key(case))
        total += 0.0 if repeat else seconds
        print(f"{case.method} {case.axis} = {case.value:g}: " +
              ("the base case, run once" if repeat else f"about {seconds:.0f} CPU s (cap {cap:.0f} s)"))
    print(f"{len(seen)} distinct runs, about {total / 60:.0f} CPU minutes at {ASSUMED_RATE:.2g} updates per "
          "second (MFM's rate; SPH runs about twice as fast)")
    return 0


def command(args):
    """Run the sweep; write stability.json, stability.md, the maps and command.txt."""
    methods = [m.strip() for m in args.methods.split(",") if m.strip()]
    axes = [a.strip() for a in args.axes.split(",") if a.strip()]
    for m in methods:
        if m not in METHOD_FLAGS:
            raise ValueError(f"unknown method {m!r}; known: {', '.join(sorted(METHOD_FLAGS))}")
    for a in axes:
        if a not in AXES:
            raise ValueError(f"unknown axis {a!r}; known: {', '.join(AXES)}")
    out_dir = os.path.abspath(args.out or default_out(args.quick))
    cases = plan(methods, axes, args.quick, N=args.N, work=work_dir(out_dir, RESULTS_DIR), nranks=args.nranks)
    if args.dry_run:
        return dry_run(cases)
    os.makedirs(out_dir, exist_ok=True)
    cmdline = "python -m benchmarks " + " ".join(shlex.quote(a) for a in sys.argv[1:])
    with open(os.path.join(out_dir, "command.txt"), "a") as f:
        f.write(cmdline + "\n")
    runs, done = [], {}
    for k, case in enumerate(cases, 1):
        path = os.path.join(case.setup.run_dir, "outcome.json")
        print(f"== [{k}/{len(cases)}] {case.method} {case.axis} = {case.value:g}", flush=True)
        # the base case sits on every axis: run each distinct (method, scene, knobs) once
        key = run_key(case)
        if key in done:
            entry = dict(done[key], axis=case.axis, value=case.value, same_run_as=done[key]["run_dir"])
        elif args.reuse and os.path.exists(path):
            with open(path) as f:
                entry = json.load(f)
        else:
            entry = examine(case)
        done.setdefault(key, entry)
        runs.append(entry)
        print(f"   {entry['outcome']}: {cell_text(entry)}", flush=True)
    record = {"quick": args.quick, "command": cmdline, "git": git_revision(), "machine": machine(),
              "methods": methods, "axes": axes, "criteria": criteria(),
              "drop_base": QUICK_DROP_BASE if args.quick else DROP_BASE,
              "sound_base": QUICK_SOUND_BASE if args.quick else SOUND_BASE, "runs": runs}
    record["maps"] = [map_figure(record, m, os.path.join(out_dir, f"stability_map_{m}.png")) for m in methods]
    with open(os.path.join(out_dir, "stability.json"), "w") as f:
        json.dump(record, f, indent=2, default=float)
        f.write("\n")
    text = markdown(record)
    with open(os.path.join(out_dir, "stability.md"), "w") as f:
        f.write(text)
    print(text)
    return 0
