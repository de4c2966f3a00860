"""Growth of the KH jet's seeded interface modes (paper eq. (25): lambda_k = 2**k L/4, k = 0, 1, 2).

Per snapshot the amplitude of each seeded wavelength is the Fourier amplitude 2 |FFT_m| / N of
the jet's equivalent radius (metrics.equivalent_radius: the interface displacement per
lattice column, averaged over the sectors), m = L / lambda_k.

The growth rate of mode k is the least-squares slope of ln A_k(t) over its linear phase, the
window of snapshots with t > 0 and k_k A_k <= LINEAR_STEEPNESS (k_k = 2 pi / lambda_k), from the
first snapshot after t = 0 to the last one before A_k first exceeds that bound; it needs at least
MIN_FIT_POINTS snapshots, else the rate is None with the reason. The window and its number of
points are reported with the rate.

Reference: the inviscid vortex sheet between liquid and gas moving at dU (Drazin & Reid,
Hydrodynamic Stability, sec. 4) grows at
    s_k = sqrt( k^2 rho_l rho_g dU^2 / (rho_l + rho_g)^2 - sigma k^3 / (rho_l + rho_g) ),
an upper limit here: the jet's shear layer has thickness alpha (k alpha = 0.08 ... 0.31 for the
three modes), the liquid is viscous and the perturbation starts as a velocity, not a
displacement, so the early amplitude is not yet exponential.
"""

import numpy as np

from .ic import ALPHA, BOX_SIZE, DENSITY, SIGMA, U_GAS, WAVELENGTHS

LINEAR_STEEPNESS = 0.1
"""Largest k A of the linear phase."""
MIN_FIT_POINTS = 3
"""Fewest snapshots a growth-rate fit uses."""


def mode_amplitudes(eta, box_size=BOX_SIZE, wavelengths=WAVELENGTHS):
    """Return the amplitude of each wavelength (m) in eta (sectors, N) displacements, sector-averaged."""
    n = eta.shape[1]
    spectrum = 2.0 * np.abs(np.fft.rfft(eta, axis=1)) / n
    out = []
    for lam in wavelengths:
        m = int(round(box_size / lam))
        out.append(float(spectrum[:, m].mean()) if m < spectrum.shape[1] else float("nan"))
    return out


def vortex_sheet_rate(wavelength, rho_l=DENSITY[0], rho_g=DENSITY[1], sigma=SIGMA, du=U_GAS):
    """Inviscid vortex-sheet growth rate s_k (1/s) of the module docstring; 0 if stable.

    du: the velocity jump across the sheet (m/s); the jet's is U_g (gas at +U_g/2, liquid
    at -U_g/2 in the box frame, eq. (23))."""
    k = 2.0 * np.pi / wavelength
    total = rho_l + rho_g
    s2 = k * k * rho_l * rho_g * du * du / total**2 - sigma * k**3 / total
    return float(np.sqrt(s2)) if s2 > 0 else 0.0


def fit_growth(times, amplitudes, wavelength):
    """Return the growth-rate fit of one mode: {rate (1/s) or None, window, points, reason}."""
    t = np.asarray(times, float)
    a = np.asarray(amplitudes, float)
    limit = LINEAR_STEEPNESS * wavelength / (2.0 * np.pi)
    keep = []
    for k in range(len(t)):
        if t[k] <= 0.0:
            continue
        if not (a[k] > 0.0) or a[k] > limit:
            break
        keep.append(k)
    out = {"amplitude_limit": limit, "points": len(keep),
           "window": [float(t[keep[0]]), float(t[keep[-1]])] if keep else None}
    if len(keep) < MIN_FIT_POINTS:
        out.update(rate=None, reason=f"{len(keep)} snapshot(s) in the linear phase (k A <= {LINEAR_STEEPNESS}), "
                                     f"fewer than {MIN_FIT_POINTS}")
        return out
    slope, _ = np.polyfit(t[keep], np.log(a[keep]), 1)
    out.update(rate=float(slope), reason=None)
    return out


def growth_metrics(times, amplitudes):
    """Return the seeded modes' series and fits for k = 0, 1, 2: mode_amplitudes {k: [...]},
    growth_rate_mode<k> (1/s or None), growth_fit_mode<k> (window, points, reason) and
    growth_rate_vortex_sheet_mode<k> (the upper limit of the module docstring).

    amplitudes: per snapshot, the three amplitudes of mode_amplitudes (m)."""
    amps = np.asarray(amplitudes, float).reshape(len(times), len(WAVELENGTHS))
    out = {"mode_wavelengths": list(WAVELENGTHS), "mode_amplitudes": {},
           "shear_layer_k_alpha": [2.0 * np.pi / lam * ALPHA for lam in WAVELENGTHS]}
    for k, lam in enumerate(WAVELENGTHS):
        fit = fit_growth(times, amps[:, k], lam)
        out["mode_amplitudes"][str(k)] = amps[:, k].tolist()
        out[f"growth_rate_mode{k}"] = fit["rate"]
        out[f"growth_fit_mode{k}"] = fit
        out[f"growth_rate_vortex_sheet_mode{k}"] = vortex_sheet_rate(lam)
    return out
