"""Kernel constants shared by the IC generators (dimensionless).

The code's kernel support radius H and the Dehnen & Aly (2012) smoothing scale h
(h = twice the kernel's standard deviation) are related by H = gamma_K * h.
The table below holds gamma_K for each KERNEL_FUNCTION number of Config.sh
(docs/physics.md, section 1).
"""

import numpy as np

DEFAULT_KERNEL = 7
"""Wendland C4, the paper's kernel and the code's default KERNEL_FUNCTION."""

KERNEL_NAMES = {
    3: "cubic spline (M4)",
    6: "Wendland C2",
    7: "Wendland C4",
    9: "Wendland C6",
}
"""Human-readable name of each KERNEL_FUNCTION number."""

SUPPORT_OVER_H = {
    3: {2: 1.778, 3: 1.826},
    6: {2: 1.897, 3: 1.936},
    7: {2: 2.171, 3: 2.208},
    9: {2: 2.415, 3: 2.449},
}
"""gamma_K = H/h per kernel number, then per spatial dimension (2 or 3)."""


def support_over_h(kernel, dims):
    """Return gamma_K = H/h (dimensionless) for KERNEL_FUNCTION `kernel` in `dims` D."""
    if kernel not in SUPPORT_OVER_H:
        known = ", ".join(str(k) for k in sorted(SUPPORT_OVER_H))
        raise ValueError(f"unknown kernel {kernel!r}; known KERNEL_FUNCTION values: {known}")
    if dims not in (2, 3):
        raise ValueError(f"dims must be 2 or 3, got {dims!r}")
    return SUPPORT_OVER_H[kernel][dims]


def support_radius(kernel, dims, hdx, dx):
    """Return the kernel support radius H = gamma_K * (h/dx) * dx, in length units of dx."""
    return support_over_h(kernel, dims) * hdx * dx


NORMALISATION = {
    3: {2: 40.0 / (7.0 * np.pi), 3: 8.0 / np.pi},
    6: {2: 7.0 / np.pi, 3: 21.0 / (2.0 * np.pi)},
    7: {2: 9.0 / np.pi, 3: 495.0 / (32.0 * np.pi)},
    9: {2: 78.0 / (7.0 * np.pi), 3: 1365.0 / (64.0 * np.pi)},
}
"""C_d of W(r, H) = C_d / H**d w(r / H) per kernel number and dimension."""


def shape(kernel, q):
    """Dimensionless kernel shape w(q), zero for q >= 1 (the polynomials of src/kernel.h; the
    products associated as the lattice masses of every committed IC were computed, which for
    kernels 7 and 9 differs from the C code's in the last bit)."""
    q = np.minimum(np.asarray(q, dtype=float), 1.0)
    u = 1.0 - q
    if kernel == 3:
        return np.where(q < 0.5, 1.0 - 6.0 * q**2 + 6.0 * q**3, 2.0 * u**3)
    if kernel == 6:
        return u**4 * (1.0 + 4.0 * q)
    if kernel == 7:
        return u**6 * (1.0 + 6.0 * q + 35.0 / 3.0 * q**2)
    if kernel == 9:
        return u**8 * (1.0 + 8.0 * q + 25.0 * q**2 + 32.0 * q**3)
    support_over_h(kernel, 2)  # raises the unknown-kernel error
    return None


def shape_derivative(kernel, q):
    """dw/dq of the kernel shape w(q), zero for q >= 1."""
    q = np.minimum(np.asarray(q, dtype=float), 1.0)
    u = 1.0 - q
    if kernel == 3:
        return np.where(q < 0.5, -12.0 * q + 18.0 * q**2, -6.0 * u**2)
    if kernel == 6:
        return -20.0 * q * u**3
    if kernel == 7:
        return -56.0 / 3.0 * q * (1.0 + 5.0 * q) * u**5
    if kernel == 9:
        return -22.0 * q * (1.0 + 7.0 * q + 16.0 * q * q) * u**7
    support_over_h(kernel, 2)  # raises the unknown-kernel error
    return None


def kernel_gradient(kernel, dims, r, H):
    """dW/dr (r, H) with support radius H (1 / length**(dims + 1))."""
    return NORMALISATION[kernel][dims] / np.asarray(H, dtype=float) ** (dims + 1) \
        * shape_derivative(kernel, np.asarray(r) / H)


def kernel_value(kernel, dims, r, H):
    """W(r, H) with support radius H (1 / length**dims)."""
    return NORMALISATION[kernel][dims] / np.asarray(H, dtype=float) ** dims * shape(kernel, np.asarray(r) / H)
