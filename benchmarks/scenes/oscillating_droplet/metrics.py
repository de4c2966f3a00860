"""Oscillating-drop metrics (paper III-B): the drop's n = 2 deformation signal from a run's
snapshots, its damped-cosine fit (analysis.damped_fit) and the period and damping against the
exact linear theory (analysis.normal_modes) or Lamb's. Phase 0 is the drop, phase 1 the fluid
around it; lengths and times in code units."""

import numpy as np

from analysis import normal_modes
from analysis.damped_fit import fit_damped_oscillation
from analysis.interface import DROP_PHASE, drop_frame
from analysis.normal_modes import lamb_period
from analysis.snapshot import list_snapshots, read_snapshot


def drop_theory(params, sigma, dims, radius, rho_drop, rho_outer=None, mode=2, nominal_radius=None):
    """Return the exact linear theory of a drop run (analysis.normal_modes): a dict with
    period_theory (time), damping_theory (amplitude decay rate, 1/time) and its inputs, and
    period_lamb, Lamb's inviscid, incompressible period with the phases' reference densities
    and the nominal radius (the paper's comparison; radius if nominal_radius is None), and
    period_theory_outer_incompressible / damping_theory_outer_incompressible, the exact theory
    with the outer fluid's sound speed infinite (no radiation, as in a box much smaller than
    the wavelength).

    params: the run's parameters (read_params or the scene's dict): PhaseReferenceDensity,
    PhaseSoundSpeed, PhasePolytropicIndex, PhaseDynamicViscosity; radius, rho_drop: the drop's
    area (volume) radius and mean density; rho_outer: the outer fluid's (its reference
    density if None). The sound speeds are the Tait EOS's at these densities; the outer fluid
    is unbounded (the box is periodic: see analysis.normal_modes)."""
    result = normal_modes.drop_mode(params, sigma, radius, rho_drop, dims, mode, rho_outer)
    # the same with an incompressible outer fluid: how much the unbounded outer fluid's sound
    # (which a periodic box reflects instead of radiating) moves the answer
    quiet = normal_modes.drop_mode(params, sigma, radius, rho_drop, dims, mode, rho_outer,
                                   outer_acoustic="incompressible")
    rho0 = normal_modes._floats(params, "PhaseReferenceDensity")
    nominal = radius if nominal_radius is None else nominal_radius
    return {"period_theory": result.period, "damping_theory": result.damping,
            "period_lamb": lamb_period(sigma, nominal, rho0[0], rho0[1], dims, mode),
            "theory_radius": radius, "theory_rho_drop": rho_drop,
            "theory_rho_outer": rho0[1] if rho_outer is None else rho_outer,
            "period_theory_outer_incompressible": quiet.period,
            "damping_theory_outer_incompressible": quiet.damping,
            "theory_root_method": result.method}


def deformation_series(outdir, dims):
    """Return (times, axes, quarter): two n = 2 deformation signals per snapshot (length).

    axes: sqrt(<x^2>) - sqrt(<y^2>) over the drop (mass-weighted, about its centre of mass),
    which for an ellipse of semi-axes a, b is (a - b)/2: the semi-axis signal. It is what the
    period is fitted to: it weighs the drop by r^2, so it follows the interface.
    quarter: (X_q - X_c) - (Y_q - Y_c), X_q, Y_q the centre of mass of the drop particles that
    started with x > X_c and y > Y_c (one quarter; Adami et al.'s measure), the difference of
    the two components cancelling a breathing mode. The quarter's particles are Lagrangian,
    and the rotational part of the initial field (19)-(20), concentrated within r0 = R/4 of
    the centre, carries them along for good as it decays: on a lattice drop the signal drifts
    by more than the oscillation's amplitude (U0 = 1 moves the interface by ~R/70), so it is
    reported but not fitted."""
    paths = list_snapshots(outdir)
    if len(paths) < 3:
        raise ValueError(f"{outdir}: need snapshots over the oscillation, found {len(paths)}")
    first = read_snapshot(paths[0])
    drop = first["CompositionType"] == DROP_PHASE
    x0, _ = drop_frame(first, dims)
    quarter = drop & (x0[:, 0] > 0) & (x0[:, 1] > 0)
    times, q_sig, a_sig = [], [], []
    for path in paths:
        snap = read_snapshot(path)
        if not np.array_equal(snap["ParticleIDs"], first["ParticleIDs"]):
            raise ValueError(f"{path}: particle IDs differ from the first snapshot's")
        x, _ = drop_frame(snap, dims)
        m = snap["Masses"]
        q = np.sum(m[quarter, None] * x[quarter], axis=0) / np.sum(m[quarter])
        mx2 = np.sum(m[drop] * x[drop, 0] ** 2) / np.sum(m[drop])
        my2 = np.sum(m[drop] * x[drop, 1] ** 2) / np.sum(m[drop])
        times.append(snap["time"])
        q_sig.append(q[0] - q[1])
        a_sig.append(np.sqrt(mx2) - np.sqrt(my2))
    return np.array(times), np.array(a_sig), np.array(q_sig)


def oscillation_metrics(times, axes, quarter, theory, t_fit_start=0.0):
    """Oscillating-drop metrics of a deformation series (deformation_series's).

    theory: {"period_theory", "damping_theory", "period_lamb"} (drop_theory's; without
    "period_lamb" the period_theory serves as it). The fit starts at t_fit_start and is guessed
    from period_lamb. period: the damped-oscillation period fitted to the semi-axis signal
    (time); period_rel_error against period_theory, the exact linear period; damping, its fitted
    decay rate lam (1/time), and damping_rel_error against damping_theory; period_lamb_rel_error
    against Lamb's nominal period (the paper's comparison); periods_fitted (>= 2 wanted);
    period_quarter: the same fit to the quarter-drop signal (biased by its drift, see
    deformation_series); and the time series."""
    times, axes, quarter = (np.asarray(v, float) for v in (times, axes, quarter))
    T = theory["period_theory"]
    lamb = theory.get("period_lamb", T)
    sel = times >= t_fit_start
    fit = fit_damped_oscillation(times[sel], axes[sel], lamb)
    fit_q = fit_damped_oscillation(times[sel], quarter[sel], lamb)
    span = float(times[sel][-1] - times[sel][0])
    lam_t = theory.get("damping_theory")
    result = dict(theory)
    result.update({
        "period": fit["period"],
        "period_theory": T,
        "period_rel_error": (fit["period"] - T) / T,
        "period_lamb": lamb,
        "period_lamb_rel_error": (fit["period"] - lamb) / lamb,
        "damping": fit["damping"],
        "damping_theory": lam_t,
        "damping_rel_error": (fit["damping"] - lam_t) / lam_t if lam_t else None,
        "amplitude": fit["amplitude"],
        "fit_residual": fit["residual"],
        "periods_fitted": span / fit["period"],
        "fit_start": float(t_fit_start),
        "period_quarter": fit_q["period"],
        "period_quarter_rel_error": (fit_q["period"] - T) / T,
        "fit": fit,
        "times": times.tolist(),
        "axes_signal": axes.tolist(),
        "quarter_signal": quarter.tolist(),
    })
    return result


def analyse_oscillating(outdir, sigma, dims, radius, rho_drop, rho_outer, t_fit_start=0.0, theory=None):
    """Oscillating-drop metrics of a run's OutputDir (oscillation_metrics of its deformation_series).

    theory: drop_theory's dict (the exact linear period and damping). Without it the reference is
    Lamb's inviscid period with radius and both densities, and no damping_theory: only for
    runs whose parameters are not at hand."""
    times, axes, quarter = deformation_series(outdir, dims)
    if theory is None:
        lamb = lamb_period(sigma, radius, rho_drop, rho_outer, dims)
        theory = {"period_theory": lamb, "damping_theory": None, "period_lamb": lamb}
    return oscillation_metrics(times, axes, quarter, theory, t_fit_start)
