"""The energy budget of analysis.energy_budget against answers known exactly:

- the corrected kernel gradient is exact for a linear velocity field and gives zero
  dissipation for a uniform translation;
- the dissipation of u_x = U sin(k y) on a periodic lattice is mu U^2 k^2 L^2 / 2 (2D);
- the elastic energy per mass e(rho) has de/drho = (p - p0) / rho^2 and e(rho0) = 0;
- the interval bookkeeping closes (numerical = -dK - dE_el - dE_s - viscous) and the
  exponential rule integrates an exponential rate exactly;
- a decaying shear wave run (MFM and SPH, N = 32): the physical viscous dissipation accounts
  for the kinetic energy lost, the numerical remainder is a few per cent of it;
- the seeded-mode growth fit returns the rate of an exponential and refuses a window
  without enough linear-phase points.
"""

import shutil

import numpy as np
import pytest

from analysis import energy_budget as eb
from benchmarks.scenes.kh_jet import growth as kh_growth
from ics.kernels import support_over_h


def lattice(n, box=1.0):
    """Positions (n*n, 2) of a square lattice in a periodic box, and the spacing."""
    dx = box / n
    g = (np.arange(n) + 0.5) * dx
    x, y = np.meshgrid(g, g, indexing="ij")
    return np.column_stack([x.ravel(), y.ravel()]), dx


def snapshot(pos, vel, box, rho=1.0, phase=None):
    """A snapshot dict as analysis.snapshot.read_snapshot returns it (2D, unit-density lattice)."""
    n = len(pos)
    volume = box * box / n
    return {"Coordinates": np.column_stack([pos, np.zeros(n)]), "Velocities": np.column_stack([vel, np.zeros(n)]),
            "Masses": np.full(n, rho * volume), "Density": np.full(n, rho), "box_size": box, "time": 0.0,
            "CompositionType": np.zeros(n, int) if phase is None else phase, "header": {}}


PARAMS = {"PhaseReferenceDensity": 1.0, "PhaseSoundSpeed": 10.0, "PhasePolytropicIndex": 1.0,
          "PhaseDynamicViscosity": 0.01}


def test_gradient_exact_for_linear_field_and_zero_for_translation():
    """Interior particles of a jittered lattice: grad u of u = A x + c is A to round-off."""
    rng = np.random.default_rng(3)
    pos, dx = lattice(24)
    pos = pos + rng.uniform(-0.2, 0.2, pos.shape) * dx
    A = np.array([[0.3, -1.2], [0.7, 0.1]])
    vel = pos @ A.T + np.array([2.0, -1.0])
    volume = np.full(len(pos), dx * dx)
    H = support_over_h(7, 2) * 1.5 * dx
    grad, _, without = eb.velocity_gradients(pos, vel, volume, 10.0, H, 2)  # big box: no periodic images
    assert without == 0
    interior = np.all((pos > H + dx) & (pos < 1.0 - H - dx), axis=1)
    assert interior.sum() > 100
    assert np.max(np.abs(grad[interior] - A)) < 1e-12
    snap = snapshot(pos, np.tile([3.0, -4.0], (len(pos), 1)), 1.0)
    assert eb.snapshot_energies(snap, 2, PARAMS)["viscous_rate"] < 1e-20


def test_particle_without_same_phase_neighbours_has_no_strain():
    """A solitary particle of phase 1 in a lattice of phase 0: no gradient estimate (counted), zero
    strain, and the others' gradients are still exact."""
    pos, dx = lattice(16)
    phase = np.zeros(len(pos), int)
    phase[100] = 1
    A = np.array([[0.0, 1.0], [0.0, 0.0]])
    vel = pos @ A.T
    H = support_over_h(7, 2) * 1.5 * dx
    grad, _, without = eb.velocity_gradients(pos, vel, np.full(len(pos), dx * dx), 10.0, H, 2, phase)
    assert without == 1 and np.all(grad[100] == 0.0)
    interior = np.all((pos > H + dx) & (pos < 1.0 - H - dx), axis=1) & (phase == 0)
    assert np.max(np.abs(grad[interior] - A)) < 1e-12


def test_shear_wave_dissipation_rate():
    """sum V 2 mu S:S of u_x = U sin(2 pi y / L) is mu U^2 k^2 L^2 / 2 within 0.6 % at N = 64, and
    the estimate converges at second order (its error falls 4x from N = 32 to 64, +-10 %)."""
    L, U, mu = 1.0, 1e-3, 0.01
    k = 2 * np.pi / L
    exact = mu * U * U * k * k * L * L / 2
    errors = []
    for n in (32, 64):
        pos, _ = lattice(n, L)
        vel = np.column_stack([U * np.sin(k * pos[:, 1]), np.zeros(len(pos))])
        errors.append(eb.snapshot_energies(snapshot(pos, vel, L), 2, PARAMS)["viscous_rate"] / exact - 1)
    assert abs(errors[1]) < 6e-3, errors
    assert 3.6 < errors[0] / errors[1] < 4.4, errors


@pytest.mark.parametrize("gamma", [1.0, 7.0])
def test_elastic_energy_derivative(gamma):
    """de/drho = (p - p0) / rho^2 (central difference) and e(rho0) = 0, e > 0 elsewhere."""
    rho0, a = 2.0, 3.0
    B = rho0 * a * a / gamma
    rho = np.linspace(0.9, 1.1, 9) * rho0
    h = 1e-6
    de = (eb.elastic_energy_density(rho + h, rho0, B, gamma) - eb.elastic_energy_density(rho - h, rho0, B, gamma)) / (2 * h)
    p = B * ((rho / rho0) ** gamma - 1.0)
    assert np.allclose(de, p / rho**2, rtol=1e-6, atol=1e-9)
    assert abs(eb.elastic_energy_density(rho0, rho0, B, gamma)) < 1e-15
    assert np.all(eb.elastic_energy_density(rho[rho != rho0], rho0, B, gamma) > 0)


def test_budget_bookkeeping_and_exponential_rule():
    """Synthetic rows: the remainder closes the budget; an exponential rate integrates exactly."""
    t = np.array([0.0, 0.1, 0.2])
    rate = 5.0 * np.exp(-2.0 * t)
    regions = {r: 0.0 for r in eb.REGIONS}
    rows = [{"time": float(tk), "kinetic": 10.0 - k, "kinetic_by_region": dict(regions), "elastic": 0.01 * k,
             "surface": 0.1 * k, "viscous_rate": float(rk), "viscous_rate_by_region": dict(regions, liquid=float(rk))}
            for k, (tk, rk) in enumerate(zip(t, rate))]
    out = eb.budget(rows)
    exact = 5.0 / 2.0 * (1 - np.exp(-0.4))
    assert abs(out["totals"]["viscous"] - exact) < 1e-12
    assert abs(out["viscous_by_region"]["liquid"] - exact) < 1e-12
    assert abs(out["totals"]["numerical"] - (2.0 - 0.02 - 0.2 - exact)) < 1e-12
    assert abs(out["numerical_dissipation_fraction_final"] - out["totals"]["numerical"] / 10.0) < 1e-15
    assert out["unresolved_intervals"] == 0 and out["first_resolved"] == 0.0
    rows[1]["viscous_rate"] = 50.0  # a spike the snapshots cannot resolve
    assert eb.budget(rows)["unresolved_intervals"] == 2


def shear_wave_budget(method, n, run_dir):
    """The energy budget of a shear wave run of `method` at N = n to t = 0.3."""
    from benchmarks.runner import make_setup, run_scene

    setup = make_setup("shear_wave", method, N=n, dims=2, run_dir=run_dir, tmax=0.3)
    run_scene(setup, timeout=300)
    out = eb.analyse(setup.output_dir)
    lost = out["totals"]["kinetic_lost"]
    print(f"{method} N={n}: kinetic lost {lost:.4e}, viscous {out['totals']['viscous']:.4e}, "
          f"numerical {out['totals']['numerical']:+.3e} ({out['totals']['numerical'] / lost:+.4f} of the loss)")
    assert lost > 0 and out["unresolved_intervals"] == 0
    return out["totals"]["numerical"] / lost


@pytest.mark.skipif(shutil.which("mpicc") is None, reason="mpicc not found")
def test_shear_wave_run_budget_closes(tmp_path):
    """Viscous shear wave runs: at N = 64 the physical viscous dissipation is the kinetic energy
    lost within 3 % for both methods; MFM's numerical remainder shrinks from N = 32 to 64."""
    sph = shear_wave_budget("sph", 64, tmp_path / "sph64")
    mfm64 = shear_wave_budget("mfm", 64, tmp_path / "mfm64")
    mfm32 = shear_wave_budget("mfm", 32, tmp_path / "mfm32")
    assert abs(sph) < 0.03 and abs(mfm64) < 0.03
    assert abs(mfm64) < abs(mfm32)


def test_growth_fit():
    """An exponential mode gives its rate; past k A = 0.1 the window stops; too few points: None."""
    lam = 1e-3
    t = np.linspace(0.0, 1e-4, 11)
    amp = 1e-7 * np.exp(2e4 * t)
    fit = kh_growth.fit_growth(t, amp, lam)
    assert abs(fit["rate"] / 2e4 - 1) < 1e-9 and fit["points"] == 10
    amp_big = amp.copy()
    amp_big[5:] = 1.0
    fit = kh_growth.fit_growth(t, amp_big, lam)
    assert fit["points"] == 4 and fit["window"] == [t[1], t[4]]
    assert kh_growth.fit_growth(t[:3], amp[:3], lam)["rate"] is None


def test_mode_amplitudes_and_vortex_sheet():
    """A pure sin of each seeded wavelength is read back with its amplitude; the sheet rate limit."""
    n, box = 100, 4e-3
    x = (np.arange(n) + 0.5) * box / n
    eta = np.stack([3e-6 * np.sin(2 * np.pi * x / kh_growth.WAVELENGTHS[1])] * 2)
    amps = kh_growth.mode_amplitudes(eta, box)
    assert abs(amps[1] - 3e-6) < 1e-12 and amps[0] < 1e-15 and amps[2] < 1e-15
    # without surface tension, equal densities: s = k dU / 2
    assert abs(kh_growth.vortex_sheet_rate(1e-3, 1.0, 1.0, 0.0, 2.0) - 2 * np.pi / 1e-3) < 1e-6
