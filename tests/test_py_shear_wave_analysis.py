"""Shear-wave analysis on synthetic snapshots written with write_ic."""

import numpy as np
import pytest

from benchmarks.scenes import shear_wave
from ics.gizmo_hdf5 import write_ic


def write_decaying_wave(outdir, rate, times, noise=0.0, seed=0):
    """Write snapshot_NNN.hdf5 of u_x = U exp(-rate t) (1 + noise_t) sin(k y), shuffled order."""
    outdir.mkdir(exist_ok=True)
    rng = np.random.default_rng(seed)
    p = shear_wave.make(16, 2, 1.5, 7)
    order = rng.permutation(p.n)
    for i, t in enumerate(times):
        vel = p.vel * np.exp(-rate * t) * (1 + noise * rng.normal())
        write_ic(outdir / f"snapshot_{i:03d}.hdf5", p.pos[order], vel[order], p.mass[order],
                 p.phase[order], p.H[order], p.box_size, time=t, ids=order + 1)


def brute_slope(t, y):
    """Least-squares slope of y against t from its closed form."""
    return np.sum((t - t.mean()) * (y - y.mean())) / np.sum((t - t.mean()) ** 2)


def test_recovers_known_rate(tmp_path):
    """An exact exponential decay gives back its rate to 1e-10 and the amplitudes U e^{-r t}."""
    times = np.arange(0, 1.0001, 0.05)
    write_decaying_wave(tmp_path / "out", 0.4, times)
    t, amps = shear_wave.amplitude_history(tmp_path / "out")
    assert np.allclose(t, times, rtol=0, atol=1e-15)
    assert np.allclose(amps, shear_wave.AMPLITUDE * np.exp(-0.4 * times), rtol=1e-12)
    assert shear_wave.fit_decay_rate(t, amps) == pytest.approx(0.4, rel=1e-10)


def test_fit_matches_brute_least_squares(tmp_path):
    """With noise, the fitted rate is minus the closed-form least-squares slope of log A."""
    times = np.linspace(0, 1, 12)
    write_decaying_wave(tmp_path / "out", 0.3948, times, noise=0.01, seed=3)
    t, amps = shear_wave.amplitude_history(tmp_path / "out")
    rate = shear_wave.fit_decay_rate(t, amps)
    assert rate == pytest.approx(-brute_slope(t, np.log(amps)), rel=1e-12)
    assert abs(rate - 0.3948) < 0.05


def test_analyse_reports_theory(tmp_path):
    """decay_rate_theory = (mu / rho0) (2 pi / L)**2; rel error of a theory-rate wave ~ 0."""
    theory = 0.01 * (2 * np.pi) ** 2
    write_decaying_wave(tmp_path / "out", theory, np.linspace(0, 1, 5))
    result = shear_wave.measure(tmp_path / "out", mu=0.01, rho0=1.0)
    assert result["decay_rate_theory"] == pytest.approx(0.394784176, rel=1e-9)
    assert abs(result["decay_rate_rel_error"]) < 1e-10
