"""MFM on the benchmark scenes (2D, Wendland C4, h/dx = 1.5, the scenes' own parameters
and the limiter settings every scene uses), through `benchmarks.runner` as
`python -m benchmarks run SCENE --method mfm` does:

- sound wave: the L1 velocity error after one period falls at order >= 1.5 from N = 32
  to N = 64 (the benchmark at N = 32, 64, 128 is the >= 1.8 check of issue 3);
- shear wave: the decay rate is within 3 % of nu k^2 at N = 48, with momentum conserved.
"""

import math
import shutil

import pytest

from benchmarks.runner import make_setup, run_scene

pytestmark = pytest.mark.skipif(shutil.which("mpicc") is None, reason="mpicc not found")


def run(scene, n, tmp_path_factory):
    """Metrics of one MFM run of `scene` with N particles per side."""
    setup = make_setup(scene, "mfm", N=n, dims=2, run_dir=tmp_path_factory.mktemp(f"{scene}_mfm_{n}"))
    return run_scene(setup, timeout=600)


def test_sound_wave_converges_at_second_order(tmp_path_factory):
    """L1(N=32) / L1(N=64) >= 2^1.5; momentum and mass conserved."""
    errors = {}
    for n in (32, 64):
        metrics = run("sound_wave", n, tmp_path_factory)
        errors[n] = metrics["l1_error"]
        assert metrics["momentum_drift"] < 1e-11 and metrics["mass_drift"] < 1e-14, metrics
    order = math.log2(errors[32] / errors[64])
    print(f"sound wave L1: N=32 {errors[32]:.4e}, N=64 {errors[64]:.4e}, order {order:.3f}")
    assert order >= 1.5


def test_shear_wave_decay_rate(tmp_path_factory):
    """|decay rate / (nu k^2) - 1| < 0.03 at N = 48."""
    metrics = run("shear_wave", 48, tmp_path_factory)
    print(f"shear wave N=48: decay rate {metrics['decay_rate']:.5f} against {metrics['decay_rate_theory']:.5f} "
          f"({metrics['decay_rate_rel_error']:+.4f}), momentum drift {metrics['momentum_drift']:.2e}")
    assert abs(metrics["decay_rate_rel_error"]) < 0.03
    assert metrics["momentum_drift"] < 1e-12 and metrics["mass_drift"] < 1e-14
