"""Droplet analyses: the square droplet's Laplace jump and the oscillating drop's period.

Command line (prints JSON):
  python -m analysis.droplet square OUTDIR [--sigma 1] [--dims 2] [--t-eq 0.4]
  python -m analysis.droplet oscillating OUTDIR [--sigma 1] [--dims 2] [--radius 0.2]
        [--rho-drop 1] [--rho-outer 0.001] [--params PARAMS_TXT]
        (with --params: against the exact linear theory of analysis.normal_modes, else Lamb's)
  python -m analysis.droplet windows METRICS_JSON [--windows 0.25-2.5,0.25-5,...]
        (refits a finished oscillating-drop run's semi-axis signal over windows in Lamb periods,
        period_lamb's where the metrics have it; errors against its period_theory)

Phase 0 is the drop, phase 1 the fluid around it (ics.square_droplet,
ics.oscillating_droplet). Lengths, times and pressures are in code units.
"""

import argparse
import json
import sys

import numpy as np

from .params import read_params
from .snapshot import list_snapshots, read_snapshot

DROP_PHASE = 0
"""CompositionType of the drop."""
T_EQUILIBRIUM = 0.4
"""Time from which the square droplet counts as relaxed (paper III-A)."""
PRESSURE_MARGIN = 1.5
"""The pressure jump compares particles more than this many kernel supports H inside
and outside the interface, beyond the colour-gradient band and the pressure's smoothing."""


# ---------------------------------------------------------------- geometry

def drop_frame(snap, dims):
    """Return (x, r): positions relative to the drop's centre of mass (minimum image) and |x|.

    x is (N, dims); the centre is found from the drop phase about the box centre, so a
    drop that sits anywhere in the periodic box away from the box faces is handled.
    """
    box = snap["box_size"]
    pos = snap["Coordinates"][:, :dims]
    drop = snap["CompositionType"] == DROP_PHASE
    m = snap["Masses"]
    # a first centre from the circular mean of the drop (periodic-safe), then the mass centre
    angle = 2.0 * np.pi * pos[drop] / box
    c0 = np.mod(np.arctan2(np.sin(angle).mean(0), np.cos(angle).mean(0)) * box / (2.0 * np.pi), box)
    rel = pos - c0
    rel -= box * np.round(rel / box)
    centre = c0 + np.sum(m[drop, None] * rel[drop], axis=0) / np.sum(m[drop])
    x = pos - centre
    x -= box * np.round(x / box)
    return x, np.sqrt(np.sum(x**2, axis=1))


def angular_bins(x, dims, nbins):
    """Return the bin index of each direction x (N, dims): nbins angles in 2D, about nbins equal-area cells in 3D."""
    if dims == 2:
        theta = np.arctan2(x[:, 1], x[:, 0])
        return np.minimum(((theta + np.pi) / (2.0 * np.pi) * nbins).astype(int), nbins - 1)
    n_mu = max(int(round(np.sqrt(nbins / 2.0))), 1)
    n_phi = 2 * n_mu
    r = np.maximum(np.sqrt(np.sum(x**2, axis=1)), 1e-300)
    mu = np.clip(x[:, 2] / r, -1.0, 1.0)
    phi = np.arctan2(x[:, 1], x[:, 0])
    i_mu = np.minimum(((mu + 1.0) / 2.0 * n_mu).astype(int), n_mu - 1)
    i_phi = np.minimum(((phi + np.pi) / (2.0 * np.pi) * n_phi).astype(int), n_phi - 1)
    return i_mu * n_phi + i_phi


def interface_radii(snap, dims, nbins=None):
    """Return the interface radius in each angular bin: midway between the outermost drop
    particle and the innermost outside particle of the bin (length). Bins without both are dropped."""
    x, r = drop_frame(snap, dims)
    drop = snap["CompositionType"] == DROP_PHASE
    if nbins is None:  # about two particle spacings of interface per bin
        volumes = snap["Masses"] / snap["Density"]
        dx = float(np.mean(volumes)) ** (1.0 / dims)
        unit = np.pi if dims == 2 else 4.0 * np.pi / 3.0
        r_eq = (np.sum(volumes[drop]) / unit) ** (1.0 / dims)
        nbins = max(8, int(np.pi * r_eq / dx)) if dims == 2 else max(16, int(np.pi * r_eq**2 / dx**2))
    bins = angular_bins(x, dims, nbins)
    nb = int(bins.max()) + 1
    r_in = np.full(nb, -np.inf)
    r_out = np.full(nb, np.inf)
    np.maximum.at(r_in, bins[drop], r[drop])
    np.minimum.at(r_out, bins[~drop], r[~drop])
    ok = np.isfinite(r_in) & np.isfinite(r_out)
    return 0.5 * (r_in[ok] + r_out[ok])


def radius_spread(snap, dims):
    """Return std/mean of the interface radii (0 for a circle or sphere)."""
    radii = interface_radii(snap, dims)
    return float(np.std(radii) / np.mean(radii))


def pressure_jump(snap, dims, radius, margin=PRESSURE_MARGIN, min_inside=8):
    """Return (p_in - p_out, n_in, n_out, margin_used): mean pressures of drop particles with
    r < R - margin H and of outside particles with r > R + margin H (H the median kernel support).

    Where fewer than `min_inside` drop particles lie that deep (coarse runs), the margin is
    lowered in steps of 0.25 H down to 0.5 H, and the margin used is returned."""
    x, r = drop_frame(snap, dims)
    drop = snap["CompositionType"] == DROP_PHASE
    H = float(np.median(snap["SmoothingLength"]))
    p = snap["Pressure"]
    for m in np.arange(margin, 0.49, -0.25):
        inner = drop & (r < radius - m * H)
        outer = ~drop & (r > radius + m * H)
        if inner.sum() >= min_inside and outer.any():
            return float(p[inner].mean() - p[outer].mean()), int(inner.sum()), int(outer.sum()), float(m)
    raise ValueError(f"fewer than {min_inside} drop particles more than 0.5 H = {0.5 * H:.4g} inside the "
                     f"interface (R = {radius:.4g}): raise the resolution")


def max_speed(snap, dims):
    """Return the largest particle speed |u| (length/time)."""
    return float(np.max(np.sqrt(np.sum(snap["Velocities"][:, :dims] ** 2, axis=1))))


# ---------------------------------------------------------------- square droplet

def equal_area_radius_of(snap, dims):
    """Return the radius of the circle (sphere) with the drop's share of the box (length).

    The drop's area (volume) is BoxSize**d sum_drop V / sum_all V, V = m / rho: the fraction of
    the box that its particles fill, which on the initial lattice is its particle count over
    all (l**d when l/dx is whole), free of the kernel sum's lattice error in V itself."""
    drop = snap["CompositionType"] == DROP_PHASE
    V = snap["Masses"] / snap["Density"]
    volume = float(snap["box_size"] ** dims * np.sum(V[drop]) / np.sum(V))
    return float(np.sqrt(volume / np.pi) if dims == 2 else (3.0 * volume / (4.0 * np.pi)) ** (1.0 / 3.0))


def analyse_square(outdir, sigma, dims, radius=None, t_eq=T_EQUILIBRIUM, margin=PRESSURE_MARGIN, block=0.2):
    """Square-droplet metrics of a run's OutputDir.

    pressure_jump: mean over the snapshots with t >= t_eq of p_in - p_out (pressure_jump
    function); pressure_jump_final: the last snapshot's; pressure_jump_laplace: (d-1) sigma / R
    with R the equal-area (volume) radius of the drop in the first snapshot (the initial
    square's l/sqrt(pi) when l/dx is whole) unless `radius` is given; *_rel_error: (measured -
    Laplace) / Laplace; pressure_jump_block_std: the standard deviation of the means over
    blocks of `block` time units, relative to the Laplace jump (the slow wander that a single
    snapshot or a short window would show); max_spurious_speed: max |u| at the last snapshot
    (max_spurious_speed_window: over t >= t_eq); radius_spread: std/mean of the interface
    radius at the last snapshot; plus the time series.
    """
    paths = list_snapshots(outdir)
    R = equal_area_radius_of(read_snapshot(paths[0]), dims) if radius is None else radius
    laplace = (dims - 1) * sigma / R
    times, jumps, spreads, speeds = [], [], [], []
    counts = None
    for path in paths:
        snap = read_snapshot(path)
        jump, n_in, n_out, margin_used = pressure_jump(snap, dims, R, margin)
        times.append(snap["time"])
        jumps.append(jump)
        spreads.append(radius_spread(snap, dims))
        speeds.append(max_speed(snap, dims))
        counts = (n_in, n_out, margin_used)
    times, jumps = np.array(times), np.array(jumps)
    window = times >= t_eq - 1e-12
    if not window.any():
        raise ValueError(f"{outdir}: no snapshot at t >= {t_eq} (last at t = {times[-1]:.4g})")
    jump_mean = float(jumps[window].mean())
    edges = np.arange(t_eq, times[-1] + 1e-12, block)
    blocks = [jumps[window & (times >= a) & (times < a + block)] for a in edges]
    block_means = [b.mean() for b in blocks if len(b) > 1]
    return {
        "pressure_jump": jump_mean,
        "pressure_jump_final": float(jumps[-1]),
        "pressure_jump_laplace": laplace,
        "pressure_jump_rel_error": (jump_mean - laplace) / laplace,
        "pressure_jump_final_rel_error": (float(jumps[-1]) - laplace) / laplace,
        "pressure_jump_block_std": float(np.std(block_means) / laplace) if len(block_means) > 1 else None,
        "radius_equal_area": R,
        "max_spurious_speed": speeds[-1],
        "max_spurious_speed_window": float(np.max(np.array(speeds)[window])),
        "radius_spread": spreads[-1],
        "radius_spread_initial": spreads[0],
        "equilibrium_window": [float(times[window][0]), float(times[-1])],
        "pressure_particles_in_out": list(counts[:2]),
        "pressure_margin_H": counts[2],
        "times": times.tolist(),
        "pressure_jumps": jumps.tolist(),
        "radius_spreads": spreads,
        "max_speeds": speeds,
    }


# ---------------------------------------------------------------- oscillating drop

def lamb_period(sigma, radius, rho_drop, rho_outer, dims, mode=2):
    """Return Lamb's period 2 pi / omega_n of a drop's mode n with both densities (time).

    2D: omega**2 = (n**3 - n) sigma / ((rho_d + rho_o) R**3);
    3D: omega**2 = n (n-1)(n+1)(n+2) sigma / (((n+1) rho_d + n rho_o) R**3).
    """
    n = mode
    if dims == 2:
        omega2 = (n**3 - n) * sigma / ((rho_drop + rho_outer) * radius**3)
    else:
        omega2 = n * (n - 1) * (n + 1) * (n + 2) * sigma / (((n + 1) * rho_drop + n * rho_outer) * radius**3)
    return float(2.0 * np.pi / np.sqrt(omega2))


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
    from . import normal_modes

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


def _damped_fit_linear(t, s, omega, lam):
    """Least squares of s = c + d t + exp(-lam t)(A cos omega t + B sin omega t) for fixed omega, lam.

    The linear term takes up the slow drift of the drop's shape as its particles settle.
    Returns (coefficients (c, A, B, d), sum of squared residuals)."""
    e = np.exp(-lam * t)
    basis = np.stack([np.ones_like(t), e * np.cos(omega * t), e * np.sin(omega * t), t], axis=1)
    coef, *_ = np.linalg.lstsq(basis, s, rcond=None)
    return coef, float(np.sum((basis @ coef - s) ** 2))


def _nelder_mead(f, x0, step, tol=1e-10, max_iter=2000):
    """Minimise f over R^n from x0 with initial simplex steps `step` (a plain Nelder-Mead)."""
    n = len(x0)
    simplex = [np.array(x0, dtype=float)]
    for k in range(n):
        x = np.array(x0, dtype=float)
        x[k] += step[k]
        simplex.append(x)
    values = [f(x) for x in simplex]
    for _ in range(max_iter):
        order = np.argsort(values)
        simplex = [simplex[i] for i in order]
        values = [values[i] for i in order]
        if abs(values[-1] - values[0]) <= tol * (abs(values[0]) + 1e-300):
            break
        centroid = np.mean(simplex[:-1], axis=0)
        worst = simplex[-1]
        reflected = centroid + (centroid - worst)
        fr = f(reflected)
        if fr < values[0]:
            expanded = centroid + 2.0 * (centroid - worst)
            fe = f(expanded)
            simplex[-1], values[-1] = (expanded, fe) if fe < fr else (reflected, fr)
        elif fr < values[-2]:
            simplex[-1], values[-1] = reflected, fr
        else:
            contracted = centroid + 0.5 * (worst - centroid)
            fc = f(contracted)
            if fc < values[-1]:
                simplex[-1], values[-1] = contracted, fc
            else:
                best = simplex[0]
                simplex = [best + 0.5 * (x - best) for x in simplex]
                values = [f(x) for x in simplex]
    i = int(np.argmin(values))
    return simplex[i], values[i]


def fit_damped_oscillation(t, s, period_guess):
    """Fit s = c + d t + exp(-lam t)(A cos w t + B sin w t); return a dict with period 2 pi/w
    (time), damping lam (1/time), amplitude sqrt(A^2+B^2), offset c, drift d, cos A, sin B and
    the rms residual over the amplitude.

    The frequency is scanned from 0.5 to 2 times 2 pi/period_guess, then refined jointly with lam."""
    t = np.asarray(t, float)
    s = np.asarray(s, float)
    w0 = 2.0 * np.pi / period_guess
    best = None
    for w in np.linspace(0.5 * w0, 2.0 * w0, 301):
        for lam in np.linspace(0.0, 2.0 * w0, 41):
            _, res = _damped_fit_linear(t, s, w, lam)
            if best is None or res < best[0]:
                best = (res, w, lam)
    _, w, lam = best

    def objective(p):
        if p[0] <= 0.0 or p[1] < 0.0:  # keep to a positive frequency and a non-negative damping
            return np.inf
        return _damped_fit_linear(t, s, p[0], p[1])[1]

    (w, lam), res = _nelder_mead(objective, [w, lam], [0.02 * w, 0.05 * w + 0.1])
    coef, res = _damped_fit_linear(t, s, w, lam)
    amp = float(np.hypot(coef[1], coef[2]))
    return {"period": float(2.0 * np.pi / w), "damping": float(lam), "amplitude": amp,
            "offset": float(coef[0]), "cos": float(coef[1]), "sin": float(coef[2]), "drift": float(coef[3]),
            "residual": float(np.sqrt(res / len(t)) / amp) if amp > 0 else float("inf")}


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


def fit_windows(times, signal, period_theory, windows, period_unit=None):
    """Fit the damped cosine (fit_damped_oscillation) over each window of the series; return a
    list of dicts: start and end (in units of period_unit, period_theory if None), period,
    period_rel_error against period_theory, damping (1/time), residual (rms over amplitude) and
    the number of samples.

    windows: [(start, end), ...] in units of period_theory, each end > start; a window with
    fewer than eight samples is an error (no fit of five parameters means anything there)."""
    times = np.asarray(times, float)
    signal = np.asarray(signal, float)
    unit = period_theory if period_unit is None else period_unit
    rows = []
    for start, end in windows:
        if not end > start:
            raise ValueError(f"fit window {start:g}-{end:g}: the end must come after the start")
        sel = (times >= start * unit - 1e-12) & (times <= end * unit + 1e-12)
        samples = int(np.count_nonzero(sel))
        if samples < 8:
            raise ValueError(f"fit window {start:g}-{end:g} (Lamb periods) holds {samples} "
                             f"samples of the series (t = {times[0]:g} .. {times[-1]:g}); it needs 8")
        fit = fit_damped_oscillation(times[sel], signal[sel], unit)
        rows.append({"start": start, "end": end, "period": fit["period"],
                     "period_rel_error": (fit["period"] - period_theory) / period_theory,
                     "damping": fit["damping"], "residual": fit["residual"],
                     "samples": samples})
    return rows


def parse_windows(text):
    """Return [(start, end), ...] from 'a-b,c-d' (Lamb periods)."""
    windows = []
    for item in text.split(","):
        parts = item.strip().split("-")
        try:
            if len(parts) != 2:
                raise ValueError
            windows.append((float(parts[0]), float(parts[1])))
        except ValueError:
            raise ValueError(f"--windows: '{item}' is not START-END in Lamb periods (e.g. 0.25-2.5)") from None
    return windows


# ---------------------------------------------------------------- command line

def main(argv=None):
    """Print the square or oscillating droplet metrics of OUTDIR as JSON."""
    parser = argparse.ArgumentParser(prog="python -m analysis.droplet")
    sub = parser.add_subparsers(dest="case", required=True)
    sq = sub.add_parser("square", help="square droplet: Laplace jump, spurious speed, roundness")
    osc = sub.add_parser("oscillating", help="oscillating drop: period against Lamb's")
    win = sub.add_parser("windows", help="refit a finished oscillating-drop run over windows; "
                                         "prints a Markdown table and the rows as JSON")
    win.add_argument("metrics", help="the run's metrics.json (with times, axes_signal, period_theory)")
    win.add_argument("--windows", default="0.25-2.5,0.25-5,0.5-5,1-5,2.5-5",
                     help="comma-separated START-END, in Lamb periods")
    for p in (sq, osc):
        p.add_argument("outdir", help="run OutputDir holding snapshot_NNN.hdf5")
        p.add_argument("--sigma", type=float, default=1.0, help="surface tension coefficient")
        p.add_argument("--dims", type=int, choices=(2, 3), default=2)
    sq.add_argument("--t-eq", type=float, default=T_EQUILIBRIUM, help="start of the equilibrium window")
    osc.add_argument("--radius", type=float, default=0.2)
    osc.add_argument("--rho-drop", type=float, default=1.0)
    osc.add_argument("--rho-outer", type=float, default=0.001)
    osc.add_argument("--params", default=None,
                     help="the run's params.txt: compare with the exact linear theory (analysis.normal_modes) "
                          "at --radius and --rho-drop instead of Lamb's")
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    if args.case == "windows":
        return _print_windows(args)
    if args.case == "square":
        result = analyse_square(args.outdir, args.sigma, args.dims, t_eq=args.t_eq)
    else:
        theory = None
        if args.params:
            theory = drop_theory(read_params(args.params), args.sigma, args.dims, args.radius, args.rho_drop,
                                 args.rho_outer)
        result = analyse_oscillating(args.outdir, args.sigma, args.dims, args.radius, args.rho_drop,
                                     args.rho_outer, theory=theory)
    print(json.dumps(result, indent=2))
    return 0


def _print_windows(args):
    """The windows subcommand: refit the series of args.metrics; print the table and JSON."""
    with open(args.metrics) as f:
        metrics = json.load(f)
    for key in ("times", "axes_signal", "period_theory"):
        if key not in metrics:
            raise SystemExit(f"error: {args.metrics} has no '{key}': not an oscillating-drop metrics.json")
    try:
        rows = fit_windows(metrics["times"], metrics["axes_signal"], metrics["period_theory"],
                           parse_windows(args.windows), period_unit=metrics.get("period_lamb"))
    except ValueError as err:
        raise SystemExit(f"error: {args.metrics}: {err}") from None
    against = "exact theory" if "period_lamb" in metrics else "period_theory"
    print(f"| fit window (Lamb periods) | period error vs {against} | fitted damping (1/time) | rms residual / amplitude |")
    print("|---|---|---|---|")
    for r in rows:
        print(f"| {r['start']:g}–{r['end']:g} | {100 * r['period_rel_error']:+.2f} % | "
              f"{r['damping']:.2f} | {r['residual']:.3f} |")
    print(json.dumps(rows, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
