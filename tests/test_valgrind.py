"""valgrind memcheck on a short two-rank run: no invalid accesses, no use of
uninitialised values and no leaks whose allocation or fault lies in mfmsph's own
code. Open MPI and PMIx report their own leaks and uninitialised sends; records
whose first non-allocator frame is outside our sources are theirs, not ours."""

import os
import re
import shutil
import subprocess

import pytest

from ics.gizmo_hdf5 import write_ic
from tests.engine_run import binary, params_text
from tests.test_engine_ranks import PHASES, disordered_flow

OUR_SOURCES = re.compile(r"\((?:[\w./-]*/)?(?:driver|domain|cells|io|params|runparams|particles|restart|log|main)\.c:"
                         r"|\((?:hydro|surface_tension)/|\(\w+\.h:")
ALLOCATORS = ("malloc", "calloc", "realloc", "strdup", "memalign", "posix_memalign")


def our_records(log_text):
    """Valgrind error records (invalid access, uninitialised use, definite leak) that are ours."""
    records, current = [], []
    for line in log_text.splitlines():
        body = re.sub(r"^==\d+== ?", "", line)
        if not body.strip():
            if current:
                records.append(current)
            current = []
        else:
            current.append(body)
    if current:
        records.append(current)
    ours = []
    for rec in records:
        head = rec[0]
        if not re.search(r"definitely lost|Invalid (read|write|free)|uninitialised|Mismatched", head):
            continue
        frames = [f for f in rec[1:] if f.strip().startswith(("at ", "by "))]
        frames = [f for f in frames if not any(f" {a} " in f or f"{a} (" in f for a in ALLOCATORS)]
        if frames and OUR_SOURCES.search(frames[0]):
            ours.append("\n".join(rec))
    return ours


@pytest.mark.skipif(shutil.which("valgrind") is None, reason="valgrind is not installed")
def test_valgrind_two_ranks_clean(tmp_path):
    pos, vel, mass, phase, H = disordered_flow(n_side=16)
    write_ic(tmp_path / "ic.hdf5", pos, vel, mass, phase, H, box_size=1.0)
    par = tmp_path / "params.txt"
    par.write_text(params_text(tmp_path / "out", tmp_path / "ic.hdf5", 0.003, 0.0015, PHASES, BackgroundPressure=10.0,
                               CpuTimeBetRestartFile=1e-9))  # restart files on every step: their code runs too
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    cmd = ["mpirun", "--oversubscribe", "-np", "2", "valgrind", "-q", "--leak-check=full",
           "--show-leak-kinds=definite", f"--log-file={tmp_path}/vg.%p.log", str(binary("sph2d")), str(par)]
    proc = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr[-2000:]
    logs = list(tmp_path.glob("vg.*.log"))
    assert len(logs) == 2
    ours = [r for log in logs for r in our_records(log.read_text())]
    assert not ours, "\n\n".join(ours[:5])


def test_attribution_finds_our_frames():
    """The filter keeps a leak allocated in driver.c and drops one allocated in PMIx."""
    log = ("==1== 8 bytes in 1 blocks are definitely lost in loss record 1 of 2\n"
           "==1==    at 0x1: malloc (vg_replace_malloc.c:381)\n==1==    by 0x2: setup (driver.c:512)\n==1== \n"
           "==1== 8 bytes in 1 blocks are definitely lost in loss record 2 of 2\n"
           "==1==    at 0x1: malloc (vg_replace_malloc.c:381)\n==1==    by 0x3: ??? (in /usr/lib/libpmix.so)\n"
           "==1==    by 0x2: main (main.c:12)\n==1== \n")
    ours = our_records(log)
    assert len(ours) == 1 and "driver.c:512" in ours[0]
