"""`mfmsph params.txt --dry-run`: the first step's dt and its limit, neighbour counts, memory and the
cost estimate as JSON on stdout, with nothing written.

On a uniform lattice at rest the engine's first step is the acoustic limit C 1.5 dx' / a exactly
(gamma = 1: c = a), dx' = (m/rho)^(1/2) the engine's spacing, every particle has the lattice's
neighbour count, and a real run takes the same first step."""

import json
import shutil

import numpy as np
import pytest

from ics.gizmo_hdf5 import write_ic
from ics.kernels import support_radius
from ics.lattice import lattice_kernel_sum
from tests.cbuild import mpirun
from tests.engine_run import binary, params_text

pytestmark = pytest.mark.skipif(shutil.which("mpicc") is None, reason="mpicc not found")

N = 16
A = 10.0


def lattice_case(tmp_path, tmax=0.05):
    """A periodic N x N lattice at rest, masses giving rho0 = 1 from the kernel sum; returns params.txt."""
    dx = 1.0 / N
    g = (np.arange(N) + 0.5) * dx
    x, y = np.meshgrid(g, g, indexing="ij")
    pos = np.column_stack([x.ravel(), y.ravel(), np.zeros(N * N)])
    H = support_radius(7, 2, 1.5, dx)
    mass = np.full(N * N, dx * dx / lattice_kernel_sum(2, 1.5, 7))
    write_ic(tmp_path / "ic.hdf5", pos, np.zeros_like(pos), mass, np.zeros(N * N, int), np.full(N * N, H), box_size=1.0)
    par = tmp_path / "params.txt"
    par.write_text(params_text(tmp_path / "out", tmp_path / "ic.hdf5", tmax, tmax, [(1.0, A, 1.0, 0.01)]))
    return par, dx


@pytest.mark.parametrize("nranks", [1, 2])
def test_dry_run_reports_the_first_step_and_writes_nothing(tmp_path, nranks):
    """dt = 0.25 * 1.5 dx / a (acoustic) to round-off, neighbours 33.4 (WC4, h/dx 1.5) at every
    particle, the estimate's steps = TimeMax / dt, no OutputDir; the JSON alone on stdout."""
    par, dx = lattice_case(tmp_path)
    proc = mpirun(nranks, binary("sph2d"), par, "--dry-run", timeout=120)
    assert proc.returncode == 0, proc.stderr
    report = json.loads(proc.stdout)
    assert report["dry_run"] is True and report["particles"] == N * N and report["ranks"] == nranks
    assert report["dt_limit"] == "acoustic"
    # the engine's spacing is (m / rho)^(1/2) = dx / sqrt(S), S the lattice's kernel sum omega dx^2
    h = 1.5 * dx / np.sqrt(lattice_kernel_sum(2, 1.5, 7))
    assert report["dt"] == pytest.approx(0.25 * h / A, rel=1e-10)
    assert report["dt_limits"]["viscous"] == pytest.approx(0.125 * h * h / 0.01, rel=1e-10)
    nb = report["neighbours"]
    assert nb["min"] == pytest.approx(nb["max"], rel=1e-9) and 32.0 < nb["mean"] < 35.0
    assert report["steps_estimate"] == np.ceil(0.05 / report["dt"])
    assert report["particle_updates_estimate"] == report["steps_estimate"] * N * N
    assert report["memory_bytes"] > 0 and report["cpu_seconds_estimate"] > 0
    assert not (tmp_path / "out").exists()


def test_dry_run_dt_is_the_runs_first_step(tmp_path):
    """A real run of one step takes the dt the dry run reported."""
    par, dx = lattice_case(tmp_path, tmax=0.01)
    dry = json.loads(mpirun(1, binary("sph2d"), par, "--dry-run", timeout=120).stdout)
    real = mpirun(1, binary("sph2d"), par, timeout=120)
    assert real.returncode == 0, real.stderr
    rows = np.loadtxt(tmp_path / "out" / "conservation.txt", comments="#", ndmin=2)
    assert rows[1, 1] - rows[0, 1] == pytest.approx(dry["dt"], rel=1e-9)


def test_dry_run_refuses_a_resume(tmp_path):
    """--dry-run of a resume is a usage error (exit 1), not a silent run."""
    par, _ = lattice_case(tmp_path)
    proc = mpirun(1, binary("sph2d"), par, "1", "--dry-run", timeout=120)
    assert proc.returncode == 1 and "usage" in proc.stderr
