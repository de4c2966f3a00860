"""The exact linear drop modes of analysis.normal_modes against the limits they must reproduce.

References: Lamb (1932) §275 (inviscid drop with an outer fluid, 2D and 3D) and §355 (viscous
decay of a free drop); Prosperetti (1980) (the free drop's small-nu expansion: the decay rate's
correction is O(nu^(1/2)) relative); Miller & Scriven (1968) (two viscous fluids: the period's
shift from the interfacial boundary layers is O(nu^(1/2))).
"""

import math

import numpy as np
import pytest

from analysis import normal_modes as nm
from benchmarks.scenes.oscillating_droplet import ic

R, SIGMA = 0.2, 10.0


@pytest.mark.parametrize("dims", (2, 3))
@pytest.mark.parametrize("n", (2, 3))
@pytest.mark.parametrize("rho_o", (0.001, 0.5, 2.0))
def test_inviscid_incompressible_is_lamb(dims, n, rho_o):
    """Inviscid, incompressible fluids: Lamb's frequency with both densities to 1e-10."""
    mode = nm.normal_mode(n, dims, R, SIGMA, nm.Fluid(1.0), nm.Fluid(rho_o))
    w = nm.lamb_omega(n, dims, R, SIGMA, 1.0, rho_o)
    assert abs(mode.omega / w - 1.0) < 1e-10
    assert abs(mode.damping) < 1e-10 * w


@pytest.mark.parametrize("dims", (2, 3))
def test_lamb_as_nu_to_zero_and_c_to_infinity(dims):
    """Viscous, compressible fluids of ratio 2 tend to Lamb's period: to 1e-6 at nu = 1e-12,
    c = 1e7, and the error falls like nu^(1/2) (the interfacial boundary layer)."""
    rho_i, rho_o = 1.0, 0.5
    w = nm.lamb_omega(2, dims, R, SIGMA, rho_i, rho_o)
    errors = []
    for nu in (1e-8, 1e-10, 1e-12):
        mode = nm.normal_mode(2, dims, R, SIGMA, nm.Fluid(rho_i, nu * rho_i, 1e7), nm.Fluid(rho_o, nu * rho_o, 1e7))
        errors.append(abs(mode.omega / w - 1.0))
    assert errors[-1] < 1e-6
    assert errors[0] / errors[1] == pytest.approx(10.0, rel=0.05)
    assert errors[1] / errors[2] == pytest.approx(10.0, rel=0.05)


@pytest.mark.parametrize("dims", (2, 3))
def test_free_drop_damping(dims):
    """A free drop's small-nu decay rate: 2 n (n-1) nu / R^2 (2D, the dissipation of the potential
    flow, r^n cos n theta, over twice its energy) and (n-1)(2n+1) nu / R^2 (3D, Lamb §355), to
    2e-3 at nu = 1e-5, the correction shrinking like nu^(1/2)."""
    rel = []
    for nu in (1e-4, 1e-5):
        mode = nm.normal_mode(2, dims, R, SIGMA, nm.Fluid(1.0, nu))
        rel.append(mode.damping / nm.free_drop_damping(2, dims, R, nu) - 1.0)
        assert abs(mode.omega / nm.lamb_omega(2, dims, R, SIGMA, 1.0) - 1.0) < 1e-3
    assert abs(rel[1]) < 2e-3
    assert rel[0] / rel[1] == pytest.approx(math.sqrt(10.0), rel=0.1)


def test_free_cylinder_damping_is_not_the_sphere_formula():
    """The 2D free drop's n = 2 decay rate is 4 nu / R^2, not the sphere's 5 nu / R^2."""
    nu = 1e-5
    mode = nm.normal_mode(2, 2, R, SIGMA, nm.Fluid(1.0, nu))
    assert mode.damping * R**2 / nu == pytest.approx(4.0, rel=3e-3)


@pytest.mark.parametrize("dims", (2, 3))
def test_incompressible_limit_converges(dims):
    """As c grows the compressible root tends to the incompressible one like 1/c^2."""
    inner, outer = (1.0, 0.05), (0.001, 0.0005)
    ref = nm.normal_mode(2, dims, R, SIGMA, nm.Fluid(*inner), nm.Fluid(*outer)).s
    diffs = []
    for c in (100.0, 1000.0, 10000.0):
        s = nm.normal_mode(2, dims, R, SIGMA, nm.Fluid(*inner, c), nm.Fluid(*outer, 12.0 * c)).s
        diffs.append(abs(s - ref) / abs(ref))
    assert diffs[-1] < 3e-7
    assert diffs[0] / diffs[1] == pytest.approx(100.0, rel=0.1)


def test_compressibility_lengthens_the_scene_period():
    """The oscillating drop's constants at sigma = 10 (drop at its Laplace density, Tait sound
    speeds at it): the compressible period is longer than the incompressible one, by about 1 %
    (measured 0.97 %: the drop's lowest acoustic mode is only a few times the capillary one's
    frequency)."""
    rho_d = ic.tait_density(ic.BACKGROUND_PRESSURE + SIGMA / R, 0)
    c_d = nm.tait_sound_speed(rho_d, ic.DENSITY[0], ic.SOUND_SPEED[0], ic.POLYTROPIC_INDEX[0])
    mu_d, mu_o = ic.VISCOSITY
    comp = nm.normal_mode(2, 2, R, SIGMA, nm.Fluid(rho_d, mu_d, c_d), nm.Fluid(ic.DENSITY[1], mu_o, ic.SOUND_SPEED[1]))
    incomp = nm.normal_mode(2, 2, R, SIGMA, nm.Fluid(rho_d, mu_d), nm.Fluid(ic.DENSITY[1], mu_o))
    shift = comp.period / incomp.period - 1.0
    assert 0.005 < shift < 0.02


def test_inviscid_compressible_matches_the_acoustic_correction():
    """A free inviscid drop with a finite sound speed (2D): the interior potential is I_n(k r),
    k = s / c, and the kinematic and normal-stress conditions give
    s^2 = -(n^2 - 1) sigma x I_n'(x) / (rho R^3 I_n(x)), x = k R; with x I_n'(x) / I_n(x) =
    n + x^2 / (2 (n + 1)) + O(x^4) and x^2 = -(omega R / c)^2 this is
    omega^2 = omega_L^2 (1 - (omega R / c)^2 / (2 n (n + 1))): the shift to 2 % of itself."""
    n, c = 2, 400.0
    w_l = nm.lamb_omega(n, 2, R, SIGMA, 1.0)
    mode = nm.normal_mode(n, 2, R, SIGMA, nm.Fluid(1.0, 0.0, c))
    eps = (w_l * R / c) ** 2
    predicted = 1.0 - eps / (2 * n * (n + 1))
    assert (mode.omega / w_l) ** 2 - 1.0 == pytest.approx(predicted - 1.0, rel=2e-2)


def test_failure_says_what_was_tried():
    """A guess on the negative real axis (an overdamped, non-oscillating region) finds no capillary
    root, and the error lists the methods tried."""
    with pytest.raises(RuntimeError, match="secant.*hybrid.*continuation"):
        nm.normal_mode(2, 2, R, SIGMA, nm.Fluid(1.0, 0.05), nm.Fluid(0.001, 0.0005), guess=-1e4 + 0j)


def test_bad_input_is_named():
    with pytest.raises(ValueError, match="mode n"):
        nm.normal_mode(1, 2, R, SIGMA, nm.Fluid(1.0))
    with pytest.raises(ValueError, match="viscous"):
        nm.normal_mode(2, 2, R, SIGMA, nm.Fluid(1.0, 0.05), nm.Fluid(0.001))


def test_scaled_bessel_columns_at_large_argument():
    """The exponentially scaled columns (|q_v R| ~ 200 at nu = 1e-4) give the root the unscaled
    Bessel functions give (finite there: I_n(200) ~ 1e85), and stay finite where the unscaled
    ones overflow (nu = 1e-10, |q_v R| ~ 2e5)."""
    from scipy import optimize

    inner, outer = nm.Fluid(1.0, 1e-4, 50.0), nm.Fluid(0.1, 1e-5, 50.0)
    mode = nm.normal_mode(2, 3, R, SIGMA, inner, outer)
    D = nm.Dispersion(2, 3, R, SIGMA, inner, outer)
    D.pin_scaling(mode.s)
    assert any(D.exp_flags)
    D.exp_flags = [False] * len(D.exp_flags)
    s = complex(optimize.newton(D, mode.s * (1 + 1e-3), x1=mode.s * (1 - 1e-3), tol=1e-14, maxiter=100))
    assert abs(s - mode.s) < 1e-9 * abs(mode.s)
    tiny = nm.normal_mode(2, 3, R, SIGMA, nm.Fluid(1.0, 1e-10, 50.0), nm.Fluid(0.1, 1e-11, 50.0))
    assert np.isfinite(tiny.s) and tiny.omega > 0


def test_command_line_prints_the_mode(capsys):
    """python -m analysis.normal_modes: the inviscid, incompressible drop's period is Lamb's."""
    import json

    assert nm.main(["--radius", "0.2", "--sigma", "10", "--inner", "1", "--outer", "0.5"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["period"] == pytest.approx(out["period_lamb"], rel=1e-10)
    assert out["period_lamb"] == pytest.approx(2 * math.pi / nm.lamb_omega(2, 2, R, SIGMA, 1.0, 0.5), rel=1e-12)


def test_equal_densities_low_sigma_is_found():
    """Density ratio 1, sigma = 1, viscosity ratio 100 (the density-ratio sweep's lowest corner):
    the root search holds (the first of its methods may run off); the root is the one
    root reached by hand along fine steps of the viscosity (-2.1968 + 18.4334i, incompressible)."""
    R1 = 0.20046601490203664
    mode = nm.normal_mode(2, 2, R1, 1.0, nm.Fluid(1.0054651319259107, 0.05), nm.Fluid(1.0, 0.0005))
    assert mode.s == pytest.approx(complex(-2.196766189356, 18.433370885141), rel=1e-9)
    comp = nm.normal_mode(2, 2, R1, 1.0, nm.Fluid(1.0054651319259107, 0.05, 30.4945548603),
                          nm.Fluid(1.0, 0.0005, 11.3389341903))
    assert comp.omega < mode.omega  # compressibility lengthens the period here too
