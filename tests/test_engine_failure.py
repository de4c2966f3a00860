"""The cause of a failure in run_summary.json (issue 18 item 4): "failure" is null for a run
that did not fail, else {kind, step, time, particle_id, quantity, value, message} with kind one
of nonfinite, timestep_floor, stopped, error; written on every failure path of the run, also
when the failing particle lives on another rank than the one that writes the summary."""

import json

import h5py
import numpy as np
import pytest

from tests.cbuild import mpirun
from tests.engine_run import binary, run_case
from tests.test_engine_neighbours import random_particles
from tests.test_engine_ranks import PHASES, disordered_flow

KEYS = {"kind", "step", "time", "particle_id", "quantity", "value", "message"}


def summary(out):
    return json.loads((out / "run_summary.json").read_text())


def error_line(stderr):
    """The first message the engine printed as 'error: ...'."""
    return next(line[len("error: "):] for line in stderr.splitlines() if line.startswith("error: "))


def test_clean_run_has_no_failure(tmp_path):
    pos, vel, mass, phase, H = random_particles(400, 2, seed=1)
    proc, out = run_case(tmp_path, "sph2d", pos, vel, mass, phase, H, tmax=0.01, dt_snap=0.01)
    assert proc.returncode == 0, proc.stderr
    s = summary(out)
    assert s["status"] == "ok" and s["failure"] is None


@pytest.mark.parametrize("nranks", [1, 2])
def test_nonfinite_names_the_particle_and_quantity(tmp_path, nranks):
    """One particle of 400, near (0.8, 0.8), has a Tait EOS that overflows (gamma 100 at 1e7
    times its reference density): its pressure is infinite, and its neighbours' accelerations
    NaN from it. The summary names that particle's ID and "pressure", the cause, not a
    neighbour's acceleration; on 2 ranks the particle lies in the upper half, away from rank 0,
    which writes the summary."""
    pos, vel, mass, phase, H = random_particles(400, 2, seed=1)
    bad = int(np.argmin(np.hypot(pos[:, 0] - 0.8, pos[:, 1] - 0.8)))
    phase[bad] = 1
    proc, out = run_case(tmp_path, "sph2d", pos, vel, mass, phase, H, nranks=nranks, tmax=0.1, dt_snap=0.01,
                         phases=[(1.0, 10.0, 1.0, 0.01), (1e-7, 10.0, 100.0, 0.01)])
    assert proc.returncode == 3, proc.stderr
    with h5py.File(tmp_path / "ic.hdf5") as f:
        bad_id = int(f["PartType0/ParticleIDs"][bad])
    s = summary(out)
    f = s["failure"]
    assert s["status"].startswith("failed") and set(f) == KEYS
    assert f["kind"] == "nonfinite" and f["step"] == 0 and f["time"] == 0.0
    assert f["particle_id"] == bad_id and f["quantity"] == "pressure" and f["value"] is None
    assert f["message"] == error_line(proc.stderr)
    assert f"particle ID {bad_id} has a non-finite pressure" in f["message"] and "phase 1" in f["message"]
    # the state at failure agrees: that particle's pressure is the one non-finite one, densities are finite
    with h5py.File(out / "snapshot_failed_step0.hdf5") as snap:
        ids, p, rho = (snap["PartType0/" + k][:] for k in ("ParticleIDs", "Pressure", "Density"))
    assert np.isfinite(rho).all() and list(ids[~np.isfinite(p)]) == [bad_id]


def test_timestep_floor_gives_the_step(tmp_path):
    """MinSizeTimestep 0.5 is above the first step: kind timestep_floor at step 0 with value the
    step the particles allow, which is the dry run's dt of the same input."""
    pos, vel, mass, phase, H = random_particles(400, 2, seed=1)
    proc, out = run_case(tmp_path, "sph2d", pos, vel, mass, phase, H, tmax=0.1, dt_snap=0.01, MinSizeTimestep=0.5)
    assert proc.returncode == 3
    f = summary(out)["failure"]
    assert set(f) == KEYS and f["kind"] == "timestep_floor" and f["step"] == 0 and f["time"] == 0.0
    assert f["particle_id"] is None and f["quantity"] is None
    assert 0.0 < f["value"] < 0.5 and f"{f['value']:.4g}" in f["message"] and "MinSizeTimestep" in f["message"]
    assert f["message"] == error_line(proc.stderr)
    dry = mpirun(1, binary("sph2d"), tmp_path / "params.txt", "--dry-run", timeout=120)
    assert dry.returncode == 0, dry.stderr
    assert f["value"] == json.loads(dry.stdout)["dt"]


def test_time_limit_stop_is_stopped(tmp_path):
    """TimeLimitCPU far below one step's wall time stops the run after its first step with a
    restart written: kind stopped, at step 1 and the time it reached."""
    pos, vel, mass, phase, H = disordered_flow(n_side=24)
    proc, out = run_case(tmp_path, "sph2d", pos, vel, mass, phase, H, nranks=2, tmax=0.02, dt_snap=0.01,
                         phases=PHASES, BackgroundPressure=10.0, TimeLimitCPU=1e-6)
    assert proc.returncode == 0, proc.stderr
    s = summary(out)
    f = s["failure"]
    assert s["status"] == "interrupted (restart written)" and set(f) == KEYS
    assert f["kind"] == "stopped" and f["step"] == 1 == s["steps"]
    t1 = np.loadtxt(out / "conservation.txt")[-1, 1]
    assert f["time"] == t1 > 0.0
    assert f["particle_id"] is None and f["quantity"] is None and f["value"] is None
    assert "TimeLimitCPU" in f["message"] and f["message"] in proc.stdout
