"""Exact linear normal modes of a drop: two viscous, compressible fluids, 2D (cylinder) and 3D (sphere).

    python -m analysis.normal_modes --dims 2 --n 2 --radius 0.2 --sigma 10 \\
        --inner RHO,MU,C --outer RHO,MU,C        (prints s, period and damping as JSON)

The drop (fluid "i", radius R) sits in an unbounded fluid ("o"); both are at rest with
uniform density rho and pressure, the jump being the Laplace one. A mode of order n is
a small perturbation proportional to exp(s t) Theta_n, Theta_n = cos(n theta) in 2D and the
Legendre P_n(cos theta) in 3D; normal_mode returns the complex growth rate
s = -damping + i omega of the capillary mode (period 2 pi / omega, amplitude decay rate
`damping`).

Linearised equations per fluid (rho, shear viscosity mu, nu = mu / rho, sound speed c):
    s rho' + rho div u = 0,    p' = c**2 rho',
    rho s u = -grad p' + div tau,   tau = mu (grad u + grad u^T) + (mu_L - 2 mu) (div u) I,
mu_L the longitudinal viscosity: the coefficient of grad(div u) in the momentum equation.
The default mu_L = 4/3 mu is the Stokes hypothesis of 3D (no bulk viscosity), and it is also
what the engine's MFM applies in 2D (tau = mu (G + G^T - 2/3 tr G I) in both dimensions,
hydro/mfm/hydro_mfm.h); the SPH viscosity of Szewc et al. approximates
nu (lap u + 2 grad div u), i.e. mu_L = 3 mu (pass longitudinal=3). It acts on the acoustic part
only: at the oscillating drop's constants mu_L = 3 mu instead moves the period by 6e-6.

The velocity splits into u = grad phi + u_v:
  * phi solves (lap - q_p**2) phi = 0, q_p**2 = s**2 / (c**2 + s nu_L)  (nu_L = mu_L / rho), and
    carries the pressure p' = -rho s c**2 / (c**2 + s nu_L) phi;
  * u_v is divergence-free and pressure-free with (lap - q_v**2) u_v = 0, q_v**2 = s / nu:
    in 2D u_v = curl(psi z), psi = n C g(r) sin(n theta); in 3D the poloidal field
    curl curl(x chi), chi = C g(r) P_n.
The radial functions are the modified Bessel functions of q r: I_n / K_n (2D), the modified
spherical i_n / k_n (3D); I inside (regular at r = 0), K outside (decaying). Both give, with
Theta' = d Theta / d theta and L = n**2 (2D) or n (n + 1) (3D),
    u_r = (A f' + L C g / r) Theta,   u_theta = (A f / r + C (g' + (d - 2) g / r)) Theta'.
At r = R (interface displacement Z Theta): the kinematic condition u_r = s Z on both sides,
continuity of u_theta (no slip between the fluids), continuity of the shear stress tau_r theta
(uniform sigma), and the normal-stress jump
    (-p' + tau_rr)_o - (-p' + tau_rr)_i = sigma (L - d + 1) Z / R**2,
the perturbation of sigma times the curvature. Z eliminated, this is a 4 x 4 linear system in
(A_i, C_i, A_o, C_o) whose determinant vanishes at the mode's s. Without an outer fluid (a
free drop) the surface is traction-free: 2 x 2 in (A_i, C_i). Inviscid fluids drop the
vortical parts and the tangential conditions (2 x 2, or 1 x 1 for a free drop).

The outer fluid is unbounded, and its acoustic part radiates: q_p = s / sqrt(c**2 + s nu_L), the
outgoing wave exp(s (t - r / c)), growing with r for a damped mode as any leaky mode does
(outer_acoustic="decaying" takes the other root, a wave coming in; "incompressible" sets
q_p = 0 outside). The engine's scene is a periodic box of side L = 5 R: the outer fluid's flow
(~ r**-n) is down to (R / (L/2))**n ~ 0.16 (n = 2) of its interface value at the box's faces,
so its images shift the outer fluid's added mass by O((2R / L)**(2n)) ~ 2.6e-2 of its share
(rho_o / (rho_i + rho_o), 1e-3 at density ratio 1000: nothing; ~1 % of the period at density
ratio 1), and a periodic box radiates nothing: sound comes back. At density ratio 1000 the
outer sound speed (359) makes the outer fluid incompressible on the box's scale (|q_p| L ~ 0.24),
so the choice between radiating and not is immaterial there.

Checked (tests/test_normal_modes.py) against the limits of
  Lamb, H. (1932) Hydrodynamics, 6th ed., Cambridge, §275 (inviscid drop with outer fluid:
      omega**2 = n(n-1)(n+1)(n+2) sigma / (((n+1) rho_i + n rho_o) R**3), and the 2D cylinder
      omega**2 = (n**3 - n) sigma / ((rho_i + rho_o) R**3)) and §355 (viscous decay of a free
      drop's mode by the dissipation of its potential flow: (n-1)(2n+1) nu / R**2 in 3D; the same
      computation in 2D gives 2 n (n-1) nu / R**2);
  Miller, C. A. & Scriven, L. E. (1968) J. Fluid Mech. 32, 417 (the viscous drop in a viscous
      fluid, the interfacial boundary layers);
  Prosperetti, A. (1980) J. Fluid Mech. 100, 333 (the free drop's normal-mode dispersion relation
      and its small-viscosity expansion).
No code from those or elsewhere: the equations above are solved as written.

Numerics: the Bessel functions are scipy's ive / kve (exponentially scaled), each column of
the matrix multiplied by an analytic factor that keeps it O(1): z**-n exp(-z) for I (z = q R),
z**n exp(z) (2D) or z**(n+1) exp(z) (3D) for K; the exponential factor is used where |Re z|
exceeds EXP_SCALE_FROM at the starting guess and kept fixed through the root search (a
column's factor may not switch between iterations). The root is found from Lamb's inviscid
frequency by a complex secant iteration (scipy.optimize.newton), then by a real 2D
Powell hybrid on (Re, Im) (scipy.optimize.root), then by continuation from near-inviscid,
near-incompressible fluids to the given ones (steps shortened where the root is lost); if all
fail, the error lists what each tried.
"""

import argparse
import json
import math
import sys
from dataclasses import dataclass, field

import numpy as np
from scipy import optimize, special

EXP_SCALE_FROM = 30.0
"""|Re(q R)| above which a column's Bessel functions are taken exponentially scaled."""
STOKES_LONGITUDINAL = 4.0 / 3.0
"""Default mu_L / mu: no bulk viscosity in 3D's Stokes form, the engine's MFM stress in 2D and 3D."""
ROOT_TOL = 1e-13
"""Relative tolerance on s of the root search."""


@dataclass(frozen=True)
class Fluid:
    """One fluid at its base state: density rho (mass/length^d), dynamic viscosity mu
    (mass/(length^(d-2) time)), sound speed c (length/time; math.inf: incompressible)."""

    rho: float
    mu: float = 0.0
    c: float = math.inf

    @property
    def nu(self):
        """Kinematic viscosity mu / rho (length^2/time)."""
        return self.mu / self.rho


@dataclass
class NormalMode:
    """A root s = -damping + i omega (1/time) of the dispersion relation and how it was found."""

    s: complex
    method: str
    attempts: list = field(default_factory=list)

    @property
    def omega(self):
        """Angular frequency (1/time)."""
        return float(self.s.imag)

    @property
    def damping(self):
        """Amplitude decay rate (1/time)."""
        return float(-self.s.real)

    @property
    def period(self):
        """Oscillation period 2 pi / omega (time)."""
        return float(2.0 * math.pi / self.s.imag)


# ---------------------------------------------------------------- closed forms (the checks' references)

def lamb_omega(n, dims, R, sigma, rho_i, rho_o=0.0):
    """Lamb's inviscid, incompressible angular frequency of mode n with both densities (1/time)."""
    if dims == 2:
        w2 = (n**3 - n) * sigma / ((rho_i + rho_o) * R**3)
    else:
        w2 = n * (n - 1) * (n + 1) * (n + 2) * sigma / (((n + 1) * rho_i + n * rho_o) * R**3)
    return math.sqrt(w2)


def lamb_period(sigma, radius, rho_drop, rho_outer, dims, mode=2):
    """Return Lamb's period 2 pi / omega_n of a drop's mode n with both densities (time), omega_n
    of lamb_omega: 2D omega**2 = (n**3 - n) sigma / ((rho_d + rho_o) R**3), 3D
    omega**2 = n (n-1)(n+1)(n+2) sigma / (((n+1) rho_d + n rho_o) R**3)."""
    return float(2.0 * math.pi / lamb_omega(mode, dims, radius, sigma, rho_drop, rho_outer))


def free_drop_damping(n, dims, R, nu):
    """Small-nu amplitude decay rate of a free drop's mode n (1/time): the dissipation of the
    potential flow over twice its energy, 2 n (n-1) nu / R**2 (2D), (n-1)(2n+1) nu / R**2 (3D)."""
    return (2.0 * n * (n - 1) if dims == 2 else (n - 1) * (2.0 * n + 1.0)) * nu / R**2


def tait_sound_speed(rho, rho0, a, gamma):
    """Sound speed of the Tait EOS p = B ((rho/rho0)^gamma - 1) + p0, B = rho0 a^2 / gamma, at
    density rho: c = a (rho / rho0)^((gamma - 1) / 2) (src/eos.h)."""
    return a * (rho / rho0) ** (0.5 * (gamma - 1.0))


# ---------------------------------------------------------------- radial functions

def _radial(kind, dims, n, q, R, exp_scaled):
    """Return (f, f', f'') at r = R of the radial function of kind "I" (regular) or "K"
    (decaying) with wavenumber q, times an analytic factor that keeps them O(1) (see the
    module docstring). q = 0 gives the Laplace solutions r**n, r**-n (2D), r**-(n+1) (3D)."""
    if q == 0:
        if kind == "I":
            p = n
        else:
            p = -n if dims == 2 else -(n + 1)
        return 1.0 + 0j, p / R + 0j, p * (p - 1) / R**2 + 0j
    z = q * R
    v = n if dims == 2 else n + 0.5
    if kind == "I":
        if exp_scaled:  # ive = I exp(-|Re z|); times exp(|Re z| - z) = I exp(-z)
            a0, a1 = special.ive(v, z), special.ive(v + 1, z)
            fac = np.exp(abs(z.real) - z) * z**-n
        else:
            a0, a1 = special.iv(v, z), special.iv(v + 1, z)
            fac = z**-n
        sign = 1.0
    else:
        if exp_scaled:  # kve = K exp(z)
            a0, a1 = special.kve(v, z), special.kve(v + 1, z)
            fac = 1.0 + 0j
        else:
            a0, a1 = special.kv(v, z), special.kv(v + 1, z)
            fac = 1.0 + 0j
        fac = fac * z ** (n if dims == 2 else n + 1)
        sign = -1.0
    if dims == 3:  # modified spherical Bessel functions: sqrt(pi / (2 z)) Z_{n+1/2}
        fac = fac * np.sqrt(np.pi / (2.0 * z))
    w0, w1 = a0 * fac, a1 * fac
    L = n * n if dims == 2 else n * (n + 1)
    dw = sign * w1 + n / z * w0  # w_n' = +-w_{n+1} + (n / z) w_n (both dimensions, both kinds)
    d2w = (1.0 + L / z**2) * w0 - (dims - 1) / z * dw  # the modified Bessel equation
    return complex(w0), complex(q * dw), complex(q * q * d2w)


# ---------------------------------------------------------------- the dispersion relation

class Dispersion:
    """The determinant D(s) of the interface conditions of mode n (see the module docstring)."""

    def __init__(self, n, dims, R, sigma, inner, outer=None, longitudinal=STOKES_LONGITUDINAL,
                 outer_acoustic="outgoing"):
        if dims not in (2, 3):
            raise ValueError(f"dims = {dims}: 2 or 3")
        if n < 2 or int(n) != n:
            raise ValueError(f"mode n = {n}: a whole number >= 2 (n = 0 is the breathing mode, 1 a translation)")
        if not (R > 0 and sigma > 0):
            raise ValueError(f"radius {R} and sigma {sigma} must be positive")
        for name, fl in (("inner", inner), ("outer", outer)):
            if fl is None:
                continue
            if not (fl.rho > 0 and fl.mu >= 0 and fl.c > 0):
                raise ValueError(f"{name} fluid {fl}: rho > 0, mu >= 0 and c > 0 needed")
        if outer_acoustic not in ("outgoing", "decaying", "incompressible"):
            raise ValueError(f"outer_acoustic = {outer_acoustic!r}: outgoing, decaying or incompressible")
        if outer is not None and (inner.mu > 0) != (outer.mu > 0):
            raise ValueError("one viscous and one inviscid fluid: give both a viscosity (or neither)")
        self.n, self.dims, self.R, self.sigma = int(n), dims, R, sigma
        self.inner, self.outer = inner, outer
        self.longitudinal = longitudinal
        self.outer_acoustic = outer_acoustic
        self.viscous = inner.mu > 0
        self.L = self.n**2 if dims == 2 else self.n * (self.n + 1)
        self.exp_flags = None  # fixed per root search (pin_scaling)

    def wavenumbers(self, s, fluid, outside):
        """Return (q_p, q_v) of `fluid` at growth rate s (q_v = None when inviscid)."""
        nuL = self.longitudinal * fluid.nu
        if math.isinf(fluid.c) or (outside and self.outer_acoustic == "incompressible"):
            qp = 0j
        elif outside and self.outer_acoustic == "outgoing":
            qp = s / np.sqrt(fluid.c**2 + s * nuL + 0j)
        else:
            qp = np.sqrt(s * s / (fluid.c**2 + s * nuL) + 0j)
        qv = np.sqrt(s / fluid.nu + 0j) if fluid.mu > 0 else None
        return complex(qp), (None if qv is None else complex(qv))

    def pin_scaling(self, s):
        """Fix, from s, which columns take exponentially scaled Bessel functions."""
        flags = []
        for fluid, outside in ((self.inner, False), (self.outer, True)):
            if fluid is None:
                continue
            for q in self.wavenumbers(s, fluid, outside):
                flags.append(q is not None and abs((q * self.R).real) > EXP_SCALE_FROM)
        self.exp_flags = flags

    def _columns(self, s, fluid, outside, flags):
        """Return the columns (U, V, T, S) of the potential and vortical parts of one fluid at r = R:
        radial velocity, tangential velocity, shear stress, normal stress amplitudes."""
        R, L, d = self.R, self.L, self.dims
        kind = "K" if outside else "I"
        qp, qv = self.wavenumbers(s, fluid, outside)
        mu = fluid.mu
        lam = (self.longitudinal - 2.0) * mu  # mu_L - 2 mu: the isotropic part of tau
        cols = []
        # potential: U = f', V = f / r, div u = q_p^2 f, p' = (-rho s + mu_L q_p^2) f
        if qp != 0 and kind == "I" and qp.real < 0:
            qp = -qp  # I_n(-z) = (-1)^n I_n(z): the same solution; keep Re q >= 0 for the scaling
        f, f1, f2 = _radial(kind, d, self.n, qp, R, flags[0])
        U, V = f1, f / R
        dU, dV = f2, f1 / R - f / R**2
        T = mu * (dV - V / R + U / R)
        p = (-fluid.rho * s + self.longitudinal * mu * qp * qp) * f
        S = -p + 2.0 * mu * dU + lam * qp * qp * f
        cols.append((U, V, T, S))
        if qv is not None:  # vortical: U = L g / r, V = g' + (d - 2) g / r, divergence-free, no pressure
            g, g1, g2 = _radial(kind, d, self.n, qv, R, flags[1])
            U = L * g / R
            V = g1 + (d - 2) * g / R
            dU = L * (g1 / R - g / R**2)
            dV = g2 + (d - 2) * (g1 / R - g / R**2)
            T = mu * (dV - V / R + U / R)
            S = 2.0 * mu * dU
            # divide by q_v: the column's V and T grow like q_v and q_v^2 nu (= s) otherwise
            cols.append(tuple(x / qv for x in (U, V, T, S)))
        return cols

    def matrix(self, s):
        """Return the interface conditions' matrix at growth rate s (complex)."""
        s = complex(s)
        if self.exp_flags is None:
            self.pin_scaling(s)
        nf = 2 if self.viscous else 1
        inner = self._columns(s, self.inner, False, self.exp_flags[:nf])
        kappa = self.sigma * (self.L - self.dims + 1) / self.R**2
        if self.outer is None:  # traction-free surface: T_i = 0, s S_i + kappa U_i = 0
            rows = [[s * S + kappa * U for (U, V, T, S) in inner]]
            if self.viscous:
                rows.insert(0, [T for (U, V, T, S) in inner])
            return np.array(rows, dtype=complex)
        outer = self._columns(s, self.outer, True, self.exp_flags[nf:])
        # unknowns (inner..., outer...): the outer columns enter with a minus sign
        rows = [[U for (U, V, T, S) in inner] + [-U for (U, V, T, S) in outer]]
        if self.viscous:
            rows.append([V for (U, V, T, S) in inner] + [-V for (U, V, T, S) in outer])
            rows.append([T for (U, V, T, S) in inner] + [-T for (U, V, T, S) in outer])
        # s (S_o - S_i) - kappa U_i = 0
        rows.append([-s * S - kappa * U for (U, V, T, S) in inner] + [s * S for (U, V, T, S) in outer])
        return np.array(rows, dtype=complex)

    def __call__(self, s):
        """The determinant D(s)."""
        return complex(np.linalg.det(self.matrix(s)))

    def with_scale(self, t):
        """Return this problem with the viscosities times t and 1/c^2 times t (continuation)."""
        def scaled(fl):
            if fl is None:
                return None
            return Fluid(fl.rho, fl.mu * t, fl.c / math.sqrt(t) if t > 0 else math.inf)
        return Dispersion(self.n, self.dims, self.R, self.sigma, scaled(self.inner), scaled(self.outer),
                          self.longitudinal, self.outer_acoustic)


# ---------------------------------------------------------------- root search

def _lamb_guess(D):
    """Starting point: Lamb's frequency with the free drop's small-nu damping times the drop's share
    of the mode's inertia (rho_i / (rho_i + rho_o) in 2D; the outer fluid carries the rest)."""
    rho_o = D.outer.rho if D.outer is not None else 0.0
    w = lamb_omega(D.n, D.dims, D.R, D.sigma, D.inner.rho, rho_o)
    share = D.inner.rho / (D.inner.rho + rho_o) if D.dims == 2 else \
        (D.n + 1) * D.inner.rho / ((D.n + 1) * D.inner.rho + D.n * rho_o)
    lam = share * free_drop_damping(D.n, D.dims, D.R, D.inner.nu) if D.viscous else 0.0
    return complex(-min(lam, 0.5 * w), w)


def _accept(D, s, s0):
    """Return None if s is a capillary root (Im s > 0, D small beside its neighbourhood), else why not."""
    if not np.isfinite(s):
        return "not finite"
    if s.imag <= 0:
        return f"Im s = {s.imag:.3g} <= 0 (not an oscillating mode)"
    if abs(s) > 50.0 * abs(s0) or abs(s) < abs(s0) / 50.0:
        return f"s = {s:.6g} is far from the guess {s0:.6g}: another root"
    ref = max(abs(D(s * (1 + 1e-3))), abs(D(s * (1 - 1e-3))))
    if not abs(D(s)) <= 1e-6 * ref:
        return f"|D(s)| = {abs(D(s)):.3g} is not small beside {ref:.3g} a 1e-3 step away"
    return None


def _secant(D, s0):
    """Complex secant from s0; return s or raise."""
    D.pin_scaling(s0)
    return complex(optimize.newton(D, s0, x1=s0 * (1 + 1e-4) + 1e-6j * abs(s0), tol=ROOT_TOL * abs(s0),
                                   maxiter=200))


def _hybrid(D, s0):
    """Powell hybrid on (Re, Im) of D scaled by |D(s0)|; return s or raise."""
    D.pin_scaling(s0)
    scale = abs(D(s0)) or 1.0
    w = abs(s0)

    def f(x):
        v = D(complex(x[0], x[1]) * w) / scale
        return [v.real, v.imag]

    sol = optimize.root(f, [s0.real / w, s0.imag / w], method="hybr", tol=1e-14)
    if not sol.success:
        raise RuntimeError(sol.message)
    return complex(sol.x[0], sol.x[1]) * w


def _continuation(D, s0, t0=1e-6, factor=10.0 ** 0.25, halvings=8):
    """Secant along viscosities and 1/c^2 scaled by t from t0 to 1, each step from the last root;
    a step whose root is lost is retried shorter (its log-factor halved, up to `halvings` times)."""
    s, t = s0, t0
    Dt = D.with_scale(t)
    s = _secant(Dt, s)
    while t < 1.0:
        f = factor
        for _ in range(halvings + 1):
            t_next = min(1.0, t * f)
            Dn = D.with_scale(t_next)
            try:
                s_next = _secant(Dn, s)
                why = _accept(Dn, s_next, s)
            except (RuntimeError, ArithmeticError) as err:
                why = str(err)
            if why is None:
                break
            f = math.sqrt(f)
        else:
            raise RuntimeError(f"lost the root at scale t = {t:.3g} (s = {s:.6g}): {why}")
        s, t = s_next, t_next
    return s


def normal_mode(n, dims, R, sigma, inner, outer=None, longitudinal=STOKES_LONGITUDINAL,
                outer_acoustic="outgoing", guess=None):
    """Return the NormalMode of the capillary mode n of a drop (see the module docstring).

    inner, outer: Fluid (outer None: a free drop in vacuum). guess: a starting s (default
    Lamb's frequency with the free drop's small-nu damping). Raises RuntimeError, listing
    each method tried and why it failed, when no root is found."""
    D = Dispersion(n, dims, R, sigma, inner, outer, longitudinal, outer_acoustic)
    s0 = complex(guess) if guess is not None else _lamb_guess(D)
    attempts = []
    for name, method in (("secant", _secant), ("hybrid (Re, Im)", _hybrid), ("continuation", _continuation)):
        try:
            s = method(D, s0)
        except (RuntimeError, ValueError, ArithmeticError, np.linalg.LinAlgError) as err:
            attempts.append(f"{name}: " + " ".join(str(err).split()))
            continue
        D.pin_scaling(s)
        why = _accept(D, s, s0)
        if why is None:
            return NormalMode(s=s, method=name, attempts=attempts)
        attempts.append(f"{name}: {why}")
    raise RuntimeError(f"no capillary root of mode n = {n} (dims {dims}, R = {R}, sigma = {sigma}, inner {inner}, "
                       f"outer {outer}) from s0 = {s0:.6g}; tried: " + "; ".join(attempts))


# ---------------------------------------------------------------- the engine's drop

def drop_mode(params, sigma, radius, rho_drop, dims, n=2, rho_outer=None, longitudinal=STOKES_LONGITUDINAL,
              outer_acoustic="outgoing"):
    """Return the NormalMode of a two-phase drop run from its parameters.

    params: the run's params.txt as a dict (PhaseReferenceDensity, PhaseSoundSpeed,
    PhasePolytropicIndex, PhaseDynamicViscosity: phase 0 the drop, 1 the outer fluid);
    rho_drop, rho_outer: the base densities (the drop's measured mean density; the outer
    fluid's defaults to its reference density). Each fluid's sound speed is the Tait EOS's at
    its base density."""
    rho0 = _floats(params, "PhaseReferenceDensity")
    a = _floats(params, "PhaseSoundSpeed")
    gamma = _floats(params, "PhasePolytropicIndex")
    mu = _floats(params, "PhaseDynamicViscosity") if "PhaseDynamicViscosity" in params else [0.0, 0.0]
    rho = [rho_drop, rho0[1] if rho_outer is None else rho_outer]
    fluids = [Fluid(rho[k], mu[k], tait_sound_speed(rho[k], rho0[k], a[k], gamma[k])) for k in (0, 1)]
    return normal_mode(n, dims, radius, sigma, fluids[0], fluids[1], longitudinal, outer_acoustic)


def _floats(params, key):
    """Return the two-phase list params[key] as floats (a clear error when absent or short)."""
    if key not in params:
        raise KeyError(f"params has no {key}: not a two-phase run's params.txt")
    value = params[key]
    values = [float(v) for v in (value if isinstance(value, (list, tuple)) else str(value).replace(",", " ").split())]
    if len(values) < 2:
        raise ValueError(f"params {key} = {value!r}: two phases needed")
    return values


# ---------------------------------------------------------------- command line

def _fluid(text):
    """Parse RHO[,MU[,C]] (C 'inf' for incompressible)."""
    parts = [float(v) for v in text.split(",")]
    if not 1 <= len(parts) <= 3:
        raise argparse.ArgumentTypeError(f"{text!r}: RHO[,MU[,C]]")
    return Fluid(*parts)


def main(argv=None):
    """Print the mode's s, period and damping as JSON."""
    p = argparse.ArgumentParser(prog="python -m analysis.normal_modes")
    p.add_argument("--dims", type=int, choices=(2, 3), default=2)
    p.add_argument("--n", type=int, default=2, help="mode order (>= 2)")
    p.add_argument("--radius", type=float, required=True)
    p.add_argument("--sigma", type=float, required=True)
    p.add_argument("--inner", type=_fluid, required=True, help="RHO[,MU[,C]] of the drop")
    p.add_argument("--outer", type=_fluid, default=None, help="RHO[,MU[,C]] of the outer fluid (none: free drop)")
    p.add_argument("--longitudinal", type=float, default=STOKES_LONGITUDINAL, help="mu_L / mu (4/3: no bulk viscosity)")
    p.add_argument("--outer-acoustic", choices=("outgoing", "decaying", "incompressible"), default="outgoing")
    args = p.parse_args(sys.argv[1:] if argv is None else argv)
    mode = normal_mode(args.n, args.dims, args.radius, args.sigma, args.inner, args.outer, args.longitudinal,
                       args.outer_acoustic)
    rho_o = args.outer.rho if args.outer else 0.0
    lamb = 2 * math.pi / lamb_omega(args.n, args.dims, args.radius, args.sigma, args.inner.rho, rho_o)
    print(json.dumps({"s": [mode.s.real, mode.s.imag], "period": mode.period, "damping": mode.damping,
                      "period_lamb": lamb, "method": mode.method, "attempts": mode.attempts}, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
