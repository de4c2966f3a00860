"""Bad initial conditions: each kind is refused with exit status 1 and a message that
names the dataset and, where it applies, the first offending particle; no output is
written over."""

import h5py
import numpy as np
import pytest

from tests.cbuild import mpirun
from tests.engine_run import binary, params_text
from tests.test_engine_neighbours import random_particles
from ics.gizmo_hdf5 import write_ic


PHASE = [(1.0, 10.0, 1.0, 0.01)]
"""The one phase of the bad-IC runs: reference density, sound speed, gamma, viscosity."""


def good_ic(path):
    pos, vel, mass, phase, H = random_particles(200, 2, seed=11)
    write_ic(path, pos, vel, mass, phase, H, box_size=1.0)


def set_value(name, row, value):
    """row: one row, or a list of rows that all get value."""
    def change(f):
        data = f["PartType0"][name][:]
        data[row] = value
        del f["PartType0"][name]
        f["PartType0"][name] = data
    return change


def replace(name, data_fn):
    def change(f):
        data = data_fn(f["PartType0"][name][:])
        del f["PartType0"][name]
        f["PartType0"][name] = data
    return change


def drop(name):
    def change(f):
        del f["PartType0"][name]
    return change


CASES = {
    "missing dataset": (drop("Masses"), ["PartType0/Masses", "missing"]),
    "misshapen dataset": (replace("Coordinates", lambda d: d[:, :2]), ["PartType0/Coordinates", "shape"]),
    "short dataset": (replace("Velocities", lambda d: d[:-1]), ["PartType0/Velocities", "shape"]),
    "wrong type": (replace("ParticleIDs", lambda d: d.astype(np.float64)), ["PartType0/ParticleIDs", "integers"]),
    "NaN coordinate": (set_value("Coordinates", 7, [np.nan, 0.5, 0.0]), ["PartType0/Coordinates", "ParticleID 8"]),
    "Inf velocity": (set_value("Velocities", 9, [0.0, np.inf, 0.0]), ["PartType0/Velocities", "ParticleID 10"]),
    "outside the box": (set_value("Coordinates", 3, [1.2, 0.5, 0.0]), ["outside the periodic box", "ParticleID 4"]),
    "same position": (set_value("Coordinates", [4, 5], [0.25, 0.25, 0.0]), ["share the position"]),
    "zero mass": (set_value("Masses", 12, 0.0), ["PartType0/Masses", "ParticleID 13"]),
    "negative mass": (set_value("Masses", 2, -1.0), ["PartType0/Masses", "ParticleID 3"]),
    "undefined phase": (set_value("CompositionType", 0, 5), ["PartType0/CompositionType", "ParticleID 1"]),
    "negative smoothing length": (set_value("SmoothingLength", 1, -0.1), ["PartType0/SmoothingLength", "ParticleID 2"]),
    "no header": (lambda f: f.__delitem__("Header"), ["group Header is missing"]),
    "box size mismatch": (lambda f: f["Header"].attrs.__setitem__("BoxSize", 2.0), ["Header/BoxSize"]),
    # attributes with more values than the reader's buffers hold (a stack overflow before)
    "BoxSize of 4 values": (lambda f: f["Header"].attrs.__setitem__("BoxSize", np.ones(4)),
                            ["Header/BoxSize has 4 values", "it must have 1"]),
    "Time of 3 values": (lambda f: f["Header"].attrs.__setitem__("Time", np.zeros(3)), ["Header/Time has 3 values"]),
    "NumPart_Total of 9 values": (lambda f: f["Header"].attrs.__setitem__("NumPart_Total",
                                                                          np.array([200] + [0] * 8, np.uint32)),
                                  ["Header/NumPart_Total has 9 values", "1 to 6"]),
    "NumPart_Total_HighWord of 12 values": (lambda f: f["Header"].attrs.__setitem__(
        "NumPart_Total_HighWord", np.zeros(12, np.uint32)), ["Header/NumPart_Total_HighWord has 12 values"]),
    "BoxSize as text": (lambda f: f["Header"].attrs.__setitem__("BoxSize", "one"), ["Header/BoxSize must hold numbers"]),
    "duplicate ParticleIDs": (set_value("ParticleIDs", 150, 6), ["PartType0/ParticleIDs", "ID 6 twice", "rows 5 and 150"]),
}


def bad_ic(path, case):
    """Write the good IC to path and spoil it as CASES[case] says."""
    good_ic(path)
    with h5py.File(path, "r+") as f:
        CASES[case][0](f)


@pytest.mark.parametrize("case", sorted(CASES))
def test_bad_ic_is_refused(tmp_path, case):
    words = CASES[case][1]
    ic = tmp_path / "ic.hdf5"
    bad_ic(ic, case)
    out = tmp_path / "out"
    out.mkdir()
    (out / "snapshot_000.hdf5").write_text("an earlier run's output")
    par = tmp_path / "params.txt"
    par.write_text(params_text(out, ic, 0.01, 0.01, PHASE))
    proc = mpirun(2, binary("sph2d"), par, timeout=300)
    assert proc.returncode == 1, proc.stdout + proc.stderr
    for w in words:
        assert w in proc.stderr, f"{case}: {w!r} not in {proc.stderr!r}"
    assert (out / "snapshot_000.hdf5").read_text() == "an earlier run's output"


def test_truncated_ic_is_refused(tmp_path):
    ic = tmp_path / "ic.hdf5"
    good_ic(ic)
    data = ic.read_bytes()
    ic.write_bytes(data[: len(data) // 2])
    par = tmp_path / "params.txt"
    par.write_text(params_text(tmp_path / "out", ic, 0.01, 0.01, PHASE))
    proc = mpirun(1, binary("sph2d"), par, timeout=300)
    assert proc.returncode == 1
    assert str(ic) in proc.stderr and ("truncated" in proc.stderr or "not an HDF5" in proc.stderr)


def test_missing_parameter_file(tmp_path):
    proc = mpirun(1, binary("sph2d"), tmp_path / "nope.txt", timeout=60)
    assert proc.returncode == 1 and "nope.txt" in proc.stderr and "cannot open parameter file" in proc.stderr
