"""Least-squares fit of a damped oscillation s = c + d t + exp(-lam t)(A cos w t + B sin w t)
to a sampled signal, over the whole series or over windows of it (a plain Nelder-Mead refines
the frequency and the decay rate; numpy only)."""

import numpy as np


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
