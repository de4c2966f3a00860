"""Bad input stops the binary with a clear message and a non-zero exit; a run that
fails (time step below the floor) stops cleanly and keeps what it wrote."""

import numpy as np

from tests.engine_run import run_case
from tests.test_engine_neighbours import random_particles


def test_bad_parameter_names_file_line_and_tag(tmp_path):
    pos, vel, mass, phase, H = random_particles(400, 2, seed=1)
    proc, _ = run_case(tmp_path, "sph2d", pos, vel, mass, phase, H, CourantFac="fast")
    assert proc.returncode == 1
    assert "params.txt:6:" in proc.stderr and "'CourantFac'" in proc.stderr and "'fast'" in proc.stderr


def test_unknown_and_foreign_tags(tmp_path):
    pos, vel, mass, phase, H = random_particles(400, 2, seed=1)
    proc, _ = run_case(tmp_path / "a", "sph2d", pos, vel, mass, phase, H, TimeLimitCPUU=1)
    assert proc.returncode == 1 and "unknown tag 'TimeLimitCPUU'" in proc.stderr
    proc, _ = run_case(tmp_path / "b", "sph2d", pos, vel, mass, phase, H, SurfaceTensionCoeff=1)
    assert proc.returncode == 1 and "SURFACE_TENSION" in proc.stderr


def test_ic_phase_without_definition(tmp_path):
    pos, vel, mass, phase, H = random_particles(400, 2, seed=1)
    phase[17] = 3
    proc, _ = run_case(tmp_path, "sph2d", pos, vel, mass, phase, H)
    assert proc.returncode == 1
    assert "PartType0/CompositionType" in proc.stderr and "ParticleID 18" in proc.stderr


def test_3d_ic_in_2d_build_names_the_flag(tmp_path):
    pos, vel, mass, phase, H = random_particles(400, 2, seed=1)
    pos[:, 2] = 0.5
    proc, _ = run_case(tmp_path, "sph2d", pos, vel, mass, phase, H)
    assert proc.returncode == 1 and "BOX_SPATIAL_DIMENSION" in proc.stderr


def test_timestep_floor_stops_cleanly(tmp_path):
    pos, vel, mass, phase, H = random_particles(400, 2, seed=1)
    proc, out = run_case(tmp_path, "sph2d", pos, vel, mass, phase, H, tmax=0.1, dt_snap=0.01,
                         MinSizeTimestep=0.5)
    assert proc.returncode == 3
    assert "step 0" in proc.stderr and "MinSizeTimestep" in proc.stderr
    assert (out / "snapshot_000.hdf5").exists()           # what was written before is kept
    assert (out / "snapshot_failed_step0.hdf5").exists()  # and the state at failure is saved apart
    assert not list(out.glob("*.tmp"))
    assert np.loadtxt(out / "conservation.txt").ndim == 1  # the step-0 row is there


def test_nonfinite_pressure_stops_with_step_particle_and_quantity(tmp_path):
    """A Tait EOS pushed past overflow (gamma 100 at 1e4 times the reference density)
    gives an infinite pressure: the run stops naming the step, the particle ID and the
    quantity, with a summary of its neighbours, and saves the state under its own name."""
    pos, vel, mass, phase, H = random_particles(400, 2, seed=1)
    proc, out = run_case(tmp_path, "sph2d", pos, vel, mass, phase, H, tmax=0.1, dt_snap=0.01,
                         phases=[(1e-7, 10.0, 100.0, 0.01)])
    assert proc.returncode == 3, proc.stderr
    assert "step 0" in proc.stderr and "particle ID" in proc.stderr
    assert "non-finite pressure" in proc.stderr  # the cause, not the NaN acceleration it gives
    assert "neighbours" in proc.stderr
    assert (out / "snapshot_failed_step0.hdf5").exists()
    assert '"status": "failed' in (out / "run_summary.json").read_text()


def test_2d_ic_in_3d_build_names_the_flag(tmp_path):
    pos, vel, mass, phase, H = random_particles(400, 2, seed=1)  # all z = 0
    proc, _ = run_case(tmp_path, "sph3d", pos, vel, mass, phase, H)
    assert proc.returncode == 1 and "BOX_SPATIAL_DIMENSION=2" in proc.stderr and "2D IC" in proc.stderr
