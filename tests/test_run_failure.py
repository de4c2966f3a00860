"""The failure cause of a run, read from run_summary.json's "failure" record (benchmarks.failure),
on hand-written summaries: the engine's record is taken as written, a run that did not fail has
none, and run folders from before the engine wrote the record fall back to kind "error" (or
"stopped" where the summary says a restart was written) without reading the log for a cause."""

import json

import pytest

from benchmarks.failure import FIELDS, describe, read_failure
from benchmarks.stability_checks import classify

BASE = {"status": "ok", "steps": 12, "n_particles": 256, "nranks": 1}


def write_summary(tmp_path, **keys):
    """Write tmp_path/run_summary.json with BASE's keys and `keys`; return the folder."""
    (tmp_path / "run_summary.json").write_text(json.dumps(dict(BASE, **keys)))
    return str(tmp_path)


def test_a_run_that_did_not_fail_has_no_failure(tmp_path):
    """"failure": null on a run that finished: no record."""
    assert read_failure(write_summary(tmp_path, failure=None), failed=False) is None


def test_nonfinite_record_is_read_as_the_engine_wrote_it(tmp_path):
    """Every field of a non-finite failure comes through, and its description names them."""
    stated = {"kind": "nonfinite", "step": 7, "time": 3.5e-4, "particle_id": 1234, "quantity": "density",
              "value": float("inf"), "message": "step 7, t = 3.5e-4: particle ID 1234 has a non-finite density"}
    outdir = write_summary(tmp_path, status="failed", failure=stated)
    record = read_failure(outdir, failed=True, log_tail="some unrelated text")
    assert set(record) == set(FIELDS)
    assert {k: record[k] for k in stated if k != "value"} == {k: v for k, v in stated.items() if k != "value"}
    assert record["value"] == float("inf")
    assert describe(record) == "step 7, t = 0.00035: particle ID 1234 non-finite density"
    assert classify({"status": "failed", "failure": record}, None, None) == ["non-finite"]


def test_timestep_floor_and_stopped_records(tmp_path):
    """A step below the floor names its dt; a stop with a restart written is kind stopped."""
    floor = {"kind": "timestep_floor", "step": 40, "time": 0.25, "particle_id": None, "quantity": None,
             "value": 1.25e-5, "message": "step 40, t = 0.25: the time step 1.25e-05 fell below MinSizeTimestep"}
    record = read_failure(write_summary(tmp_path, status="failed", failure=floor), failed=True)
    assert record["kind"] == "timestep_floor" and record["particle_id"] is None
    assert describe(record) == "step 40, t = 0.25: dt = 1.25e-05 below the floor"
    assert classify({"status": "failed", "failure": record}, None, None) == ["time-step collapse"]
    stopped = dict(floor, kind="stopped", value=None, message="stopped at step 40 (TimeLimitCPU)")
    record = read_failure(write_summary(tmp_path, status="interrupted (restart written)", failure=stopped),
                          failed=True)
    assert record["kind"] == "stopped" and record["step"] == 40


def test_an_unknown_kind_is_refused(tmp_path):
    """A record outside the schema is an error of the engine or the file, not a silent 'error'."""
    with pytest.raises(ValueError, match="not one of the kinds"):
        read_failure(write_summary(tmp_path, status="failed", failure={"kind": "explosion"}), failed=True)


def test_old_run_folders_fall_back_to_the_log_tail(tmp_path):
    """No "failure" key (an engine before the record): a failed run is kind "error" with the log's
    tail as message, even where the log names a particle (no cause is parsed out of it); a summary
    saying a restart was written is kind "stopped"; a run with no summary at all is kind "error"."""
    tail = "error: step 3, t = 1e-3: particle ID 9 has a non-finite pressure (p = nan)\n"
    record = read_failure(write_summary(tmp_path, status="failed"), failed=True, log_tail=tail)
    assert record["kind"] == "error" and record["message"] == tail.strip()
    assert record["particle_id"] is None and record["quantity"] is None and record["step"] is None
    assert read_failure(write_summary(tmp_path), failed=False) is None
    record = read_failure(write_summary(tmp_path, status="interrupted (restart written)"), failed=True)
    assert record["kind"] == "stopped" and record["step"] == 12
    empty = tmp_path / "none"
    empty.mkdir()
    record = read_failure(str(empty), failed=True, log_tail="killed")
    assert record["kind"] == "error" and record["message"] == "killed"
    assert read_failure(str(empty), failed=False) is None
