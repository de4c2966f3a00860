"""The kh_jet initial conditions: eqs. (22)-(27) at sample points, phases, masses, the scene's tags."""

import numpy as np
import pytest

from benchmarks.scenes.kh_jet import ic
from ics.kernels import support_radius


def test_velocity_profile_at_sample_points():
    """u_x of eqs. (22)-(24): -U_g/2 + 2 U_l at the axis, 0 (+ u_lam) at the interface, U_g/2 far out."""
    half = 0.5 * ic.U_GAS  # U_g + U_frame
    assert ic.axial_velocity(0.0) == pytest.approx(-half * np.tanh(1e-3 / 5e-5) + 2 * 0.55)
    assert ic.axial_velocity(0.0) == pytest.approx(-29.0 + 1.1, abs=1e-9)
    # just inside the interface u_lam -> 0 and tanh -> 0
    assert ic.axial_velocity(1e-3 - 1e-12) == pytest.approx(0.0, abs=1e-6)
    assert ic.axial_velocity(1e-3) == 0.0
    r = 1e-3 + 5e-5  # one alpha into the gas: tanh(1)
    assert ic.axial_velocity(r) == pytest.approx(29.0 * np.tanh(1.0))
    r = 0.5e-3  # inside: U_bulk + u_lam with 4 r^2 / d^2 = 0.25
    assert ic.axial_velocity(r) == pytest.approx(29.0 * np.tanh(-0.5e-3 / 5e-5) + 1.1 * 0.75)
    assert ic.axial_velocity(2e-3) == pytest.approx(29.0, rel=1e-12)


def test_constants_are_the_papers():
    """Frame velocity, amplitude and wavelengths of section IV-A."""
    assert ic.U_FRAME == -29.0 and ic.AMPLITUDE == pytest.approx(0.58)
    assert ic.WAVELENGTHS == pytest.approx((1e-3, 2e-3, 4e-3))


def test_perturbation_2d():
    """Eq. (25): at the interface r = d/2 the exponentials are 1, so u_y = A sum sin(2 pi x / lambda_k)."""
    x = np.array([0.25e-3, 0.5e-3, 1.3e-3])
    expect = sum(0.58 * np.sin(2 * np.pi * x / lam) for lam in (1e-3, 2e-3, 4e-3))
    assert ic.perturbation_2d(x, 1e-3) == pytest.approx(expect)
    # symmetric in r about the interface, decaying as exp(-2 pi |r - d/2| / lambda)
    r = 1e-3 + 0.3e-3
    expect = sum(0.58 * np.sin(2 * np.pi * 0.7e-3 / lam) * np.exp(-2 * np.pi * 0.3e-3 / lam) for lam in (1e-3, 2e-3, 4e-3))
    assert ic.perturbation_2d(0.7e-3, r) == pytest.approx(expect)
    assert ic.perturbation_2d(0.7e-3, 1e-3 - 0.3e-3) == pytest.approx(expect)


def test_perturbation_3d_as_printed():
    """Eq. (26): the azimuthal factor sum_k sin(2 pi phi / lambda_k) times the 2D sum; phi in radians."""
    phi = 0.3
    factor = sum(np.sin(2 * np.pi * phi / lam) for lam in (1e-3, 2e-3, 4e-3))
    assert ic.perturbation_3d(0.7e-3, 1.2e-3, phi) == pytest.approx(factor * ic.perturbation_2d(0.7e-3, 1.2e-3))
    arc = sum(np.sin(2 * np.pi * 1e-3 * phi / lam) for lam in (1e-3, 2e-3, 4e-3))
    assert ic.perturbation_3d(0.7e-3, 1.2e-3, phi, "arc") == pytest.approx(arc * ic.perturbation_2d(0.7e-3, 1.2e-3))
    with pytest.raises(ValueError, match="reading"):
        ic.azimuthal_factor(0.1, "degrees")


@pytest.mark.parametrize("dims,N", [(2, 40), (3, 20)])
def test_lattice_phases_and_fields(dims, N):
    """The lattice IC: phase volumes, velocities from the formulas, H and masses."""
    p = ic.make(N, dims, 2.0, 7)
    assert p.n == N**dims and p.dims == dims and p.box_size == 4e-3
    liquid = p.phase == ic.LIQUID_PHASE
    dx = 4e-3 / N
    volume = liquid.sum() * dx**dims / (4e-3) ** dims
    if dims == 2:  # the sheet: d / L exactly on this lattice
        assert volume == pytest.approx(ic.liquid_fraction_exact(2))
    else:  # the cylinder: pi d^2 / (4 L^2), to the lattice's staircase
        assert volume == pytest.approx(np.pi * 2e-3**2 / 4 / 4e-3**2, rel=0.05)
    r = ic.radial_coordinate(p.pos, dims)
    assert np.all((r < 1e-3) == liquid)
    assert p.vel[:, 0] == pytest.approx(ic.axial_velocity(r))
    assert np.all(p.vel[:, 2] == 0)
    if dims == 2:
        assert p.vel[:, 1] == pytest.approx(ic.perturbation_2d(p.pos[:, 0], r))
        assert np.all(p.pos[:, 2] == 0)
    assert np.all(p.H == pytest.approx(support_radius(7, dims, 2.0, dx)))
    ratio = p.mass[liquid].mean() / p.mass[~liquid].mean()
    assert ratio == pytest.approx(ic.phase_densities(dims)[0] / 13.25)


def test_masses_do_not_depend_on_hdx():
    """ICs at h/dx 1.5, 2, 3 differ only in SmoothingLength (one IC per h/dx, same particles)."""
    a, b = ic.make(24, 2, 1.5, 7), ic.make(24, 2, 3.0, 7)
    for field in ("pos", "vel", "mass", "phase"):
        assert np.array_equal(getattr(a, field), getattr(b, field))
    assert b.H[0] == pytest.approx(2 * a.H[0])


def test_scene_tags_and_flags(tmp_path):
    """The benchmark scene: SI constants, surface tension by default, and an option to drop it."""
    from benchmarks.compare_plan import Block, make_setup
    from benchmarks.runner import run_flags, run_params

    setup = make_setup(Block(scene="kh_jet", dims=2, tmax=6e-4, runs=[]), "sph", 48, 1.5, str(tmp_path))
    assert "SURFACE_TENSION" in run_flags(setup) and "VISCOSITY" in run_flags(setup)
    params = run_params(setup)
    assert params["SurfaceTensionCoeff"] == 0.0636
    assert params["PhaseReferenceDensity"] == [1233.0, 13.25]
    assert params["PhaseSoundSpeed"] == [150.0, 1450.9]
    assert params["PhasePolytropicIndex"] == [7.0, 1.0]
    assert params["PhaseDynamicViscosity"] == [0.2, 18.61e-6]
    assert params["BackgroundPressure"] == 275e3 and params["BoxSize"] == 4e-3
    assert params["TimeBetSnapshot"] == pytest.approx(0.05e-3)  # 0.3 and 0.6 ms are snapshots
    dry = make_setup(Block(scene="kh_jet", dims=2, tmax=6e-4, surface_tension=False, runs=[]), "sph", 48, 1.5,
                     str(tmp_path))
    assert "SURFACE_TENSION" not in run_flags(dry) and "SurfaceTensionCoeff" not in run_params(dry)
