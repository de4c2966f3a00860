"""End to end: build mfmsph, run the 2D SPH shear wave, check decay, momentum and yt.

These tests run the real binary; they are skipped only where mpicc is missing.
"""

import shutil

import pytest

from analysis.snapshot import list_snapshots
from benchmarks.runner import make_setup, run_scene

N = 48
"""Particles per side of the run."""

pytestmark = pytest.mark.skipif(shutil.which("mpicc") is None,
                                reason="mpicc not found: cannot build the mfmsph binary")


@pytest.fixture(scope="module")
def shear_run(tmp_path_factory):
    """Run `benchmarks run shear_wave --method sph --N 48 --dims 2` once: (setup, metrics)."""
    setup = make_setup("shear_wave", "sph", N=N, dims=2,
                       run_dir=tmp_path_factory.mktemp("shear_wave_sph"))
    return setup, run_scene(setup, timeout=1200)


def test_decay_rate_matches_theory(shear_run):
    """The fitted decay rate is within 3 % of nu k**2 = 0.3948."""
    _, metrics = shear_run
    assert metrics["n_particles"] == N * 56  # hexagonal: 56 rows of 48
    assert abs(metrics["decay_rate_rel_error"]) < 0.03, metrics


def test_momentum_conserved(shear_run):
    """Total momentum changes by less than 1e-12 of sum(m |u|) (pairwise forces)."""
    _, metrics = shear_run
    assert metrics["momentum_drift"] < 1e-12, metrics
    assert metrics["mass_drift"] < 1e-14, metrics


def test_yt_reads_snapshot(shear_run):
    """yt recognises a snapshot as a Gizmo dataset with one Density value per particle."""
    yt = pytest.importorskip("yt")
    setup, _ = shear_run
    ds = yt.load(list_snapshots(setup.output_dir)[-1])
    assert "Gizmo" in type(ds).__name__
    assert ds.all_data()["PartType0", "Density"].size == N * 56
