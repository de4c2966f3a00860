"""The stability sweep's judgement of one run: the snapshot checks (interpenetration, clumping,
compressibility; the tank's spurious flow and pressure profile) and the classification of the
outcome, most severe reason first.

Wall particles (WallFlag 1 in the snapshots of BOX_BND_PARTICLES builds) are not fluid: they
are left out of every check before anything is counted, so a wall row is neither a phase's
neighbours, nor a pair, nor part of a phase's volume (they are the scene's fixed boundary; a
fluid particle's missing neighbours across the wall leave its share of the other phase as it is
inside the fluid)."""

import math

import numpy as np

from analysis.blowup import KE_GROWTH_FACTOR, kinetic_energy_growth  # noqa: F401 - the one classifier
from analysis.snapshot import list_snapshots, read_snapshot
from analysis.walls import wall_surfaces
DT_SLOW_FACTOR = 0.1
"""A run stopped by the wall-clock cap with its last step below this times its first: collapse."""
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
ESCAPED_PARTICLES = 1
"""Wall penetration (tank): this many fluid particles past a wall surface at some snapshot. The
fluid starts half a spacing inside; none of the stable tank runs (N = 16 and 32) has one past."""
MAX_ANALYSED_SNAPSHOTS = 40
"""Snapshots examined for interpenetration, clumping and density (evenly spaced, the last included)."""
SPURIOUS_MACH = 0.01
"""Spurious flow (tank at rest): the largest fluid speed over its phase's sound speed above this.
The tank's a = 10 sqrt(g H) in both phases, so Mach 0.01 is a speed whose dynamic pressure
rho u^2 / 2 is 1 % of the phase's own hydrostatic difference rho g D (D = 0.5 for either phase):
as large as the methods' pressure-profile error (walls_2d, N = 32: 0.5 % MFM, 1.0 % SPH), where
their stable runs stay near Mach 1e-5 (walls_2d: |u| <= 1.3e-4 at t = 5)."""
PRESSURE_PROFILE_ERROR = 0.1
"""Pressure-profile error (tank): the RMS of p - p_exact(y) over the fluid, relative to the exact
bottom-to-top difference, above this at some snapshot. Almost four times the coarsest committed error
(SPH, N = 16, t = 5: 2.7 %): the profile is lost, not poorly resolved."""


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


def fluid_only(snap):
    """Return the snapshot's fluid particles: the per-particle arrays less the wall particles
    (WallFlag 1), the other entries as they are; a snapshot without WallFlag is all fluid."""
    if "WallFlag" not in snap:
        return snap
    fluid = np.asarray(snap["WallFlag"]) == 0
    n = len(fluid)
    return {k: (v[fluid] if isinstance(v, np.ndarray) and v.ndim and len(v) == n else v) for k, v in snap.items()}


def snapshot_checks(outdir, dims=2):
    """Interpenetration, clumping and density measures over the run's snapshots (check_snapshots)."""
    paths = evenly_spaced(list_snapshots(outdir))
    return check_snapshots((read_snapshot(p) for p in paths), len(paths), dims)


def check_snapshots(snaps, count, dims=2):
    """Interpenetration, clumping and density measures over snapshot dicts, fluid particles only.

    Returns {"intruded_max", "intruded_threshold", "intruded_time", "paired_fraction_max",
    "paired_time", "volume_change_max", "density_noise_max" (informative), "snapshots_checked"}."""
    out = {"intruded_max": 0, "intruded_threshold": None, "intruded_time": None, "paired_fraction_max": 0.0,
           "paired_time": None, "volume_change_max": 0.0, "density_noise_max": 0.0,
           "snapshots_checked": count}
    rho0 = volumes0 = None
    for snap in snaps:
        snap = fluid_only(snap)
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


def tank_checks(outdir, density_ratio):
    """The tank's spurious flow and pressure profile over its snapshots (check_tank)."""
    paths = evenly_spaced(list_snapshots(outdir))
    return check_tank([read_snapshot(p) for p in paths], density_ratio)


def check_tank(snaps, density_ratio):
    """The hydrostatic tank's physics over snapshot dicts (the first at t = 0), fluid only: the
    largest speed over its phase's sound speed (the tank should stay at rest) and the RMS error of
    the pressure against the exact Tait profile at the density ratio, relative to its bottom-to-top
    difference; the fluid particles past the wall surfaces of the first snapshot (in y as
    analysis.walls.wall_surfaces finds them, in x the same way: half-way between the outermost
    fluid site and the next wall site, a quarter column beyond the outer sites of the hexagonal
    lattice's rows, which alternate by half a column); the largest of each, its time, and the
    last snapshot's profile error. A snapshot with a non-finite speed or pressure gives
    nonfinite_time, and no number."""
    from .scenes import hydrostatic

    out = {"spurious_mach_max": 0.0, "spurious_time": None, "profile_error_max": 0.0, "profile_time": None,
           "profile_error_last": None, "nonfinite_time": None, "escaped_max": 0, "escaped_time": None}
    if not snaps:  # nothing written: no number
        return dict(out, spurious_mach_max=None, profile_error_max=None, escaped_max=None)
    y0, y1 = wall_surfaces(snaps[0], "hydrostatic")
    x0, x1 = wall_surfaces(dict(snaps[0], Coordinates=snaps[0]["Coordinates"][:, [1, 0, 2]]), "hydrostatic")
    scale = float(hydrostatic.pressure(0.0, density_ratio) - hydrostatic.pressure(hydrostatic.FLUID_HEIGHT,
                                                                                   density_ratio))
    sound = np.asarray(hydrostatic.SOUND_SPEED)
    for snap in snaps:
        snap = fluid_only(snap)
        speed = np.sqrt((snap["Velocities"] ** 2).sum(axis=1))
        err = snap["Pressure"] - hydrostatic.pressure(snap["Coordinates"][:, 1] - y0, density_ratio)
        if not (np.all(np.isfinite(speed)) and np.all(np.isfinite(err))):
            out.update(nonfinite_time=snap["time"], spurious_mach_max=None, profile_error_max=None,
                       profile_error_last=None)
            return out
        x, y = snap["Coordinates"][:, 0], snap["Coordinates"][:, 1]
        escaped = int(((x < x0) | (x > x1) | (y < y0) | (y > y1)).sum())  # past a wall surface
        if escaped > out["escaped_max"]:
            out["escaped_max"], out["escaped_time"] = escaped, snap["time"]
        mach = float((speed / sound[snap["CompositionType"].astype(int)]).max())
        profile = float(np.sqrt((err**2).mean()) / scale)
        if mach > out["spurious_mach_max"]:
            out["spurious_mach_max"], out["spurious_time"] = mach, snap["time"]
        if profile > out["profile_error_max"]:
            out["profile_error_max"], out["profile_time"] = profile, snap["time"]
        out["profile_error_last"] = profile
    return out


def classify(outcome, checks, growth):
    """Return the run's reasons, most severe first (empty: stable).

    outcome: {"status", "failure" (a benchmarks.failure record), "dt_first", "dt_last"};
    checks: snapshot_checks (or None), with check_tank's entries for a tank; growth:
    kinetic_energy_growth (or None)."""
    reasons = []
    failure = outcome.get("failure") or {}
    if outcome["status"] == "failed":
        kind = failure.get("kind")
        reasons.append({"nonfinite": "non-finite", "timestep_floor": "time-step collapse"}.get(kind, "engine error"))
    elif (checks or {}).get("nonfinite_time") is not None:  # a snapshot the engine wrote without stopping
        reasons.append("non-finite")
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
    if checks and (checks.get("escaped_max") or 0) >= ESCAPED_PARTICLES:
        reasons.append("wall penetration")
    if checks and (checks.get("spurious_mach_max") or 0.0) > SPURIOUS_MACH:
        reasons.append("spurious flow")
    if checks and (checks.get("profile_error_max") or 0.0) > PRESSURE_PROFILE_ERROR:
        reasons.append("pressure-profile error")
    return reasons
