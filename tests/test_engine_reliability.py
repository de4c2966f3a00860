"""Reliability (issue 17): no input or fault makes a run hang, crash, overwrite or resume the
wrong state. Every run here is bounded by a timeout; each case is one of a class:
time arithmetic that cannot advance, restart files that are damaged, foreign or inconsistent,
OutputDir hygiene (lock, earlier output, path length), sizes taken on trust, failure paths."""

import json
import os
import shutil
import socket
import struct
import subprocess
import time

import h5py
import numpy as np
import pytest

from tests.cbuild import mpirun
from tests.engine_run import binary, params_text, run_case, set_param
from tests.test_engine_neighbours import random_particles
from tests.test_engine_ranks import PHASES, disordered_flow
from ics.gizmo_hdf5 import write_ic

TIMEOUT = 120  # seconds: every run here ends well before, or the test fails instead of hanging


def small_run(tmp, **extra):
    """The 400-particle 2D SPH case of test_engine_errors, with a timeout."""
    pos, vel, mass, phase, H = random_particles(400, 2, seed=1)
    mass = mass * extra.pop("mass_scale", 1.0)
    extra.setdefault("tmax", 0.05)
    extra.setdefault("dt_snap", 0.01)
    return run_case(tmp, "sph2d", pos, vel, mass, phase, H, **extra)


# ---------------------------------------------------------------- 1. time arithmetic

@pytest.mark.parametrize("case", ["tiny masses", "huge reference density", "huge viscosity"])
def test_collapsed_step_fails_whatever_the_floor(tmp_path, case):
    """Finite but absurd inputs overflow a step limit to 0 (or a denormal): with MinSizeTimestep 0
    the run used to repeat t = 0 forever. It must stop with exit 3 naming step, time and dt."""
    extra = {"tiny masses": dict(mass_scale=1e-301),
             "huge reference density": dict(phases=[(1e301, 10.0, 1.0, 0.01)]),
             "huge viscosity": dict(phases=[(1.0, 10.0, 1.0, 1e299)])}[case]
    proc, out = small_run(tmp_path, MinSizeTimestep=0, **extra)
    assert proc.returncode == 3, proc.stdout[-2000:] + proc.stderr[-2000:]
    assert "step 0, t = 0" in proc.stderr and "dt = " in proc.stderr
    assert len(np.atleast_2d(np.loadtxt(out / "conservation.txt"))) == 1  # no endless rows


def test_step_below_double_spacing_fails(tmp_path):
    """At TimeBegin 1e12 a step of 1e-5 leaves t unchanged: exit 3, not an endless loop."""
    proc, _ = small_run(tmp_path, TimeBegin=1e12, tmax=1e12 + 10, dt_snap=1.0, phases=[(1.0, 1000.0, 1.0, 0.01)])
    assert proc.returncode == 3, proc.stderr[-2000:]
    assert "does not change the time" in proc.stderr and "step 0" in proc.stderr


def test_snapshot_interval_below_double_spacing_is_refused(tmp_path):
    proc, out = small_run(tmp_path, TimeBegin=1e17, tmax=1e17 + 1e5, dt_snap=1.0)
    assert proc.returncode == 1 and "TimeBetSnapshot" in proc.stderr and "spacing" in proc.stderr
    assert not (out / "snapshot_000.hdf5").exists()


def test_huge_snapshot_interval_runs_to_time_max(tmp_path):
    """A TimeBetSnapshot far beyond the span used to widen the end tolerance and end the run early."""
    proc, out = small_run(tmp_path, tmax=0.05, dt_snap=1e300)
    assert proc.returncode == 0, proc.stderr
    assert sorted(p.name for p in out.glob("snapshot_*.hdf5")) == ["snapshot_000.hdf5", "snapshot_001.hdf5"]
    with h5py.File(out / "snapshot_001.hdf5") as f:
        assert f["Header"].attrs["Time"] == 0.05
    assert np.loadtxt(out / "conservation.txt")[-1, 1] == 0.05


def test_absurd_snapshot_count_is_refused_with_the_number(tmp_path):
    proc, out = small_run(tmp_path, tmax=1.0, dt_snap=1e-6)
    assert proc.returncode == 1 and "1e+06 snapshots" in proc.stderr and "10000" in proc.stderr
    assert not (out / "snapshot_000.hdf5").exists()


def test_snapshot_times_are_begin_plus_k_interval(tmp_path):
    """Snapshot k is at TimeBegin + k TimeBetSnapshot exactly (not a sum of k additions)."""
    proc, out = small_run(tmp_path, TimeBegin=0.1, tmax=0.1 + 0.07, dt_snap=0.01)
    assert proc.returncode == 0, proc.stderr
    snaps = sorted(out.glob("snapshot_*.hdf5"))
    times = [h5py.File(p)["Header"].attrs["Time"] for p in snaps]
    assert times[:-1] == [0.1 + k * 0.01 for k in range(len(times) - 1)]
    assert times[-1] == 0.1 + 0.07 and len(times) == 8


# ---------------------------------------------------------------- 2. restart files

def restart_case(tmp, **extra):
    """The two-phase disordered flow on 2 ranks with restart files every step."""
    pos, vel, mass, phase, H = disordered_flow(n_side=24)
    return run_case(tmp, "sph2d", pos, vel, mass, phase, H, nranks=2, tmax=0.02, dt_snap=0.01, phases=PHASES,
                    BackgroundPressure=10.0, CpuTimeBetRestartFile=1e-9, **extra)


@pytest.fixture(scope="module")
def restarted(tmp_path_factory):
    """A finished run whose restart files (of its last step but one) a resume would continue."""
    tmp = tmp_path_factory.mktemp("restart_src")
    proc, out = restart_case(tmp)
    assert proc.returncode == 0, proc.stderr
    assert (out / "restartfiles" / "restart.1").exists()
    return tmp


def copy_case(src, dst):
    shutil.copytree(src, dst)
    par = dst / "params.txt"
    par.write_text(par.read_text().replace(str(src), str(dst)))
    return dst


def resume(tmp, nranks=2):
    return mpirun(nranks, binary("sph2d"), tmp / "params.txt", 1, timeout=TIMEOUT)


def fnv1a(data):
    h = 1469598103934665603
    for b in data:
        h = ((h ^ b) * 1099511628211) & 0xFFFFFFFFFFFFFFFF
    return h


def layout(data):
    """Offsets in a format-5 restart file: (header size, node size, node count, record size,
    n_local); the particles' decomposition weights (n_local doubles) follow the records."""
    record, n_local = struct.unpack_from("<QQ", data, 24)
    nnodes = struct.unpack_from("<i", data, 40)[0]
    node = 80
    work_valid = struct.unpack_from("<i", data, WORK_VALID)[0]
    assert work_valid == 1  # two ranks: the weights are there (and WORK_VALID is the flag's offset)
    header = len(data) - 8 - n_local * (record + 8) - nnodes * node
    return header, node, nnodes, record, n_local


def edit(path, offset, fmt, value, fix_checksum=True):
    data = bytearray(path.read_bytes())
    struct.pack_into(fmt, data, offset, value)
    if fix_checksum:
        struct.pack_into("<Q", data, len(data) - 8, fnv1a(bytes(data[:-8])))
    path.write_bytes(bytes(data))


STATE = 1072  # the state's offset in the header (after magic, counts and the 1024-byte config)
WORK_VALID = STATE + 140  # the state's weights flag: after 7 scalars, 9 phase times, updates, bins_depth


def test_resume_of_intact_restart_works(restarted, tmp_path):
    tmp = copy_case(restarted, tmp_path / "c")
    proc = resume(tmp)
    assert proc.returncode == 0 and "resumed" in proc.stdout, proc.stderr


@pytest.mark.parametrize("case,words", [
    ("flipped byte", ["damaged", "checksum"]),
    ("truncated", ["damaged or truncated"]),
    ("NaN time", ["the time is not finite"]),
    ("negative snapshot number", ["snapshot number is out of range"]),
    ("snapshot number against time", ["does not match the time"]),
    ("bad domain child", ["bad child index"]),
    ("undefined phase", ["phase is not one of"]),
    ("wrong local count", ["damaged or truncated"]),
    ("negative decomposition weight", ["decomposition weight of particle 2"]),
    ("weights flag off", ["damaged or truncated"]),
    ("random bytes", ["not an mfmsph restart file"]),
])
def test_damaged_restart_is_refused(restarted, tmp_path, case, words):
    tmp = copy_case(restarted, tmp_path / "c")
    path = tmp / "out" / "restartfiles" / "restart.1"
    data = path.read_bytes()
    header, node, nnodes, record, n_local = layout(data)
    if case == "flipped byte":
        edit(path, header + nnodes * node + record * (n_local // 2) + 3, "<B", data[header + 3] ^ 0x40 & 0xFF,
             fix_checksum=False)
    elif case == "truncated":
        path.write_bytes(data[: len(data) // 2])
    elif case == "NaN time":
        edit(path, STATE + 8, "<d", float("nan"))
    elif case == "negative snapshot number":
        edit(path, STATE + 24, "<i", -4)
    elif case == "snapshot number against time":
        edit(path, STATE + 24, "<i", 1)
    elif case == "bad domain child":
        edit(path, header + 72, "<i", 99)  # node 0's left child
    elif case == "undefined phase":
        edit(path, header + nnodes * node + 160, "<i", 6)  # first particle's phase
    elif case == "wrong local count":
        edit(path, 32, "<Q", n_local - 1)
    elif case == "negative decomposition weight":
        edit(path, header + nnodes * node + record * n_local + 2 * 8, "<d", -1.0)
    elif case == "weights flag off":  # the weights would be read as particles
        edit(path, WORK_VALID, "<i", 0)
    elif case == "random bytes":
        path.write_bytes(np.random.default_rng(3).integers(0, 256, len(data), dtype=np.uint8).tobytes())
    proc = resume(tmp)
    assert proc.returncode == 1, proc.stdout[-2000:] + proc.stderr[-2000:]
    for w in words:
        assert w in proc.stderr, (w, proc.stderr[-2000:])
    assert "restart.1" in proc.stderr or "restartfiles" in proc.stderr


def test_restart_files_of_different_steps_are_refused(restarted, tmp_path):
    """What a crash between the ranks' renames leaves: a message, not MPI_ERR_TRUNCATE."""
    tmp = copy_case(restarted, tmp_path / "c")
    earlier = tmp_path / "earlier"
    shutil.copytree(tmp / "out" / "restartfiles", earlier)
    par = tmp / "params.txt"
    set_param(par, "TimeMax", 0.03)
    proc = resume(tmp)  # a longer run writes later restart files
    assert proc.returncode == 0, proc.stderr
    shutil.copy(earlier / "restart.0", tmp / "out" / "restartfiles" / "restart.0")
    proc = resume(tmp)
    assert proc.returncode == 1
    assert "different steps" in proc.stderr and "MPI_ERR" not in proc.stderr, proc.stderr[-2000:]


def test_restart_of_another_run_is_refused(restarted, tmp_path):
    """Restart files left by (or copied from) another run in this OutputDir are not resumed."""
    a = copy_case(restarted, tmp_path / "a")
    b = tmp_path / "b"
    proc, _ = restart_case(b)
    assert proc.returncode == 0
    shutil.rmtree(b / "out" / "restartfiles")
    shutil.copytree(a / "out" / "restartfiles", b / "out" / "restartfiles")
    proc = resume(b)
    assert proc.returncode == 1 and "belongs to another run" in proc.stderr, proc.stderr[-2000:]


@pytest.mark.parametrize("change,words", [
    (("BoxSize 1.0", "BoxSize 2.0"), ["'BoxSize'", "must keep it"]),
    (("PhaseReferenceDensity 1.0,0.5", "PhaseReferenceDensity 1.0"), ["'PhaseReferenceDensity'"]),
    (("TimeMax 0.02", "TimeMax 0.001"), ["TimeMax 0.001", "not beyond the restart time"]),
    (("TimeBetSnapshot 0.01", "TimeBetSnapshot 0.005"), ["'TimeBetSnapshot'"]),
])
def test_resume_with_changed_parameters_is_refused(restarted, tmp_path, change, words):
    tmp = copy_case(restarted, tmp_path / "c")
    par = tmp / "params.txt"
    text = par.read_text()
    assert change[0] in text
    text = text.replace(change[0], change[1])
    if "PhaseReferenceDensity 1.0\n" in text:  # one phase: every per-phase list shrinks alike
        for tag in ("PhaseSoundSpeed", "PhasePolytropicIndex", "PhaseDynamicViscosity"):
            line = next(ln for ln in text.splitlines() if ln.startswith(tag))
            text = text.replace(line, line.split(",")[0])
    par.write_text(text)
    proc = resume(tmp)
    assert proc.returncode == 1, proc.stdout[-1000:] + proc.stderr[-2000:]
    for w in words:
        assert w in proc.stderr, (w, proc.stderr[-2000:])


def test_resume_without_run_id_is_refused(restarted, tmp_path):
    tmp = copy_case(restarted, tmp_path / "c")
    (tmp / "out" / "run_id").unlink()
    proc = resume(tmp)
    assert proc.returncode == 1 and "run id" in proc.stderr


# ---------------------------------------------------------------- 3. OutputDir hygiene

def test_fresh_run_refuses_earlier_output_and_sets_it_aside_when_told(tmp_path):
    proc, out = small_run(tmp_path, tmax=0.02, dt_snap=0.005, CpuTimeBetRestartFile=1e-9)
    assert proc.returncode == 0
    before = {p.name: p.read_bytes() for p in out.glob("snapshot_*.hdf5")}
    assert len(before) == 5 and (out / "restartfiles").is_dir()
    # a shorter run into the same folder: refused, and the earlier snapshots are untouched
    par = tmp_path / "params.txt"
    set_param(par, "TimeMax", 0.01)
    proc = mpirun(1, binary("sph2d"), par, timeout=TIMEOUT)
    assert proc.returncode == 1
    assert "holds the output of an earlier run" in proc.stderr and "--set-aside" in proc.stderr
    assert {p.name: p.read_bytes() for p in out.glob("snapshot_*.hdf5")} == before
    # told to, it moves the earlier run's files aside and writes only its own
    proc = mpirun(1, binary("sph2d"), par, 0, "--set-aside", timeout=TIMEOUT)
    assert proc.returncode == 0, proc.stderr
    assert sorted(p.name for p in out.glob("snapshot_*.hdf5")) == [f"snapshot_00{k}.hdf5" for k in range(3)]
    aside = out / "earlier_run_1"
    assert {p.name: p.read_bytes() for p in aside.glob("snapshot_*.hdf5")} == before
    assert (aside / "restartfiles").is_dir() and (aside / "run_id").read_text() != (out / "run_id").read_text()
    assert not (out / "mfmsph.lock").exists()


def test_second_run_in_one_output_dir_is_refused(tmp_path):
    """Two runs in one OutputDir at once: the second is refused naming the first's PID and host."""
    proc, out = small_run(tmp_path / "first", tmax=1e-9)
    par = tmp_path / "first" / "params.txt"
    set_param(par, "TimeMax", 100.0)
    set_param(par, "TimeBetSnapshot", 10.0)
    shutil.rmtree(out)
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    first = subprocess.Popen(["mpirun", "--oversubscribe", "--bind-to", "none", "-np", "1", str(binary("sph2d")),
                              str(par)], env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.time() + 60
        while time.time() < deadline and not (out / "conservation.txt").exists():
            time.sleep(0.05)
        holder = (out / "mfmsph.lock").read_text().split()
        proc = mpirun(1, binary("sph2d"), par, timeout=TIMEOUT)
        assert proc.returncode == 1
        assert f"PID {holder[1]} on host {socket.gethostname()}" in proc.stderr, proc.stderr
    finally:
        first.terminate()
        first.communicate(timeout=TIMEOUT)
    assert not (out / "mfmsph.lock").exists()  # the first run released its lock when it stopped


def test_stale_lock_of_a_dead_process_is_taken_over(tmp_path):
    dead = subprocess.Popen(["true"])
    dead.wait()
    out = tmp_path / "out"
    out.mkdir(parents=True)
    (out / "mfmsph.lock").write_text(f"pid {dead.pid} host {socket.gethostname()}\n")
    proc, _ = small_run(tmp_path, tmax=1e-9)
    assert proc.returncode == 0, proc.stderr
    assert "taking over the stale lock" in proc.stdout and str(dead.pid) in proc.stdout
    assert not (out / "mfmsph.lock").exists()


def test_lock_of_another_host_is_respected(tmp_path):
    out = tmp_path / "out"
    out.mkdir(parents=True)
    (out / "mfmsph.lock").write_text("pid 1 host some-other-node\n")
    proc, _ = small_run(tmp_path, tmax=1e-9)
    assert proc.returncode == 1 and "PID 1 on host some-other-node" in proc.stderr


def test_too_long_output_dir_is_refused_at_start(tmp_path):
    deep = tmp_path
    while len(str(deep)) < 200:
        deep = deep / ("d" * 40)
    pos, vel, mass, phase, H = random_particles(400, 2, seed=1)
    write_ic(tmp_path / "ic.hdf5", pos, vel, mass, phase, H, box_size=1.0)
    (tmp_path / "params.txt").write_text(params_text(deep, tmp_path / "ic.hdf5", 1e-9, 1e-9,
                                                     [(1.0, 10.0, 1.0, 0.01)]))
    proc = mpirun(2, binary("sph2d"), tmp_path / "params.txt", timeout=TIMEOUT)
    assert proc.returncode == 1 and "at most 160" in proc.stderr, proc.stderr[-2000:]


def test_too_long_ic_path_is_refused(tmp_path):
    """Open MPI's MPI-IO layer aborts (buffer overflow) reading a file path beyond 244 characters."""
    deep = tmp_path
    while len(str(deep)) < 240:
        deep = deep / ("i" * 40)
    deep.mkdir(parents=True)
    pos, vel, mass, phase, H = random_particles(400, 2, seed=1)
    write_ic(deep / "ic.hdf5", pos, vel, mass, phase, H, box_size=1.0)
    (tmp_path / "params.txt").write_text(params_text(tmp_path / "out", deep / "ic.hdf5", 1e-9, 1e-9,
                                                     [(1.0, 10.0, 1.0, 0.01)]))
    proc = mpirun(2, binary("sph2d"), tmp_path / "params.txt", timeout=TIMEOUT)
    assert proc.returncode == 1 and "at most 220" in proc.stderr and "IC file path" in proc.stderr, proc.stderr[-2000:]


# ---------------------------------------------------------------- 4./5. sizes and failure paths

def test_tiny_smoothing_lengths_in_3d_do_not_exhaust_memory(tmp_path):
    """A few hundred particles with tiny supports asked for a cell grid of box / H cells (16 GB);
    the grid is bounded by the particle count and the run goes on."""
    pos, vel, mass, phase, H = random_particles(300, 3, seed=4)
    H[:] = 1e-6
    proc, _ = run_case(tmp_path, "sph3d", pos, vel, mass, phase, H, tmax=1e-9)
    assert proc.returncode == 0, proc.stderr[-2000:]


def test_file_size_limit_is_a_clean_io_failure(tmp_path):
    """A snapshot that cannot fit (here a file-size limit; a full disk alike) is exit 1 with a
    message, no .tmp left behind and a run_summary.json that says failed."""
    pos, vel, mass, phase, H = random_particles(400, 2, seed=1)
    proc, out = run_case(tmp_path, "sph2d", pos, vel, mass, phase, H, tmax=1e-9)  # writes ic and params
    shutil.rmtree(out)
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    cmd = ["mpirun", "--oversubscribe", "--bind-to", "none", "--mca", "btl", "self,tcp", "-np", "2", "bash", "-c",
           f"ulimit -f 100; exec {binary('sph2d')} {tmp_path / 'params.txt'}"]
    proc = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=TIMEOUT)
    assert proc.returncode == 1, proc.stdout[-2000:] + proc.stderr[-2000:]
    assert "file-size limit" in proc.stderr
    assert not list(out.glob("*.tmp")) and not list(out.glob("snapshot_*"))
    summary = json.loads((out / "run_summary.json").read_text())
    assert summary["status"].startswith("failed")
    failure = summary["failure"]  # the cause: an I/O error at step 0, its message as printed
    assert failure["kind"] == "error" and failure["step"] == 0 and failure["particle_id"] is None
    assert "file-size limit" in failure["message"] and "error: " + failure["message"] in proc.stderr


def test_full_disk_is_a_clean_io_failure(tmp_path):
    """A real full disk (a small tmpfs; skipped where mounting is not allowed): exit 1 naming the
    disk, no .tmp left, the logs and a failed run_summary.json written, the lock released."""
    disk = tmp_path / "disk"
    disk.mkdir()
    if subprocess.run(["mount", "-t", "tmpfs", "-o", "size=320k", "tmpfs", str(disk)], capture_output=True).returncode:
        pytest.skip("cannot mount a tmpfs here")
    try:
        (disk / "filler").write_bytes(b"\0" * 200 * 1024)
        pos, vel, mass, phase, H = random_particles(400, 2, seed=1)
        write_ic(tmp_path / "ic.hdf5", pos, vel, mass, phase, H, box_size=1.0)
        (tmp_path / "params.txt").write_text(params_text(disk / "out", tmp_path / "ic.hdf5", 0.01, 0.01,
                                                         [(1.0, 10.0, 1.0, 0.01)]))
        proc = mpirun(2, binary("sph2d"), tmp_path / "params.txt", timeout=TIMEOUT)
        assert proc.returncode == 1, proc.stdout[-2000:] + proc.stderr[-2000:]
        assert "disk full" in proc.stderr
        out = disk / "out"
        assert not list(out.glob("*.tmp")) and not list(out.glob("snapshot_*")) and not (out / "mfmsph.lock").exists()
        assert '"status": "failed' in (out / "run_summary.json").read_text()
    finally:
        subprocess.run(["umount", str(disk)], capture_output=True)
