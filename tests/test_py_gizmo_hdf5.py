"""The IC writer: exact round trip through read_snapshot, header values, bad input."""

import numpy as np
import pytest

from analysis.snapshot import read_snapshot
from ics.gizmo_hdf5 import GIZMO_VERSION, write_ic


def random_particles(n=50, box=2.0, seed=1):
    """Return (pos, vel, mass, phase, H) arrays of `n` random particles in a box of side `box`."""
    rng = np.random.default_rng(seed)
    pos = rng.uniform(0.0, box, (n, 3))
    vel = rng.normal(size=(n, 3))
    mass = rng.uniform(0.5, 1.5, n)
    phase = rng.integers(0, 2, n).astype(np.int32)
    H = rng.uniform(0.1, 0.2, n)
    return pos, vel, mass, phase, H


def test_round_trip_arrays_exact(tmp_path):
    """Every array comes back bit for bit, in the order of the (shuffled) IDs."""
    pos, vel, mass, phase, H = random_particles()
    ids = np.random.default_rng(2).permutation(len(mass)) + 1
    path = tmp_path / "ic.hdf5"
    write_ic(path, pos, vel, mass, phase, H, 2.0, time=0.5, ids=ids)
    snap = read_snapshot(path)
    order = np.argsort(ids)
    assert np.array_equal(snap["ParticleIDs"], np.arange(1, 51, dtype=np.uint64))
    assert np.array_equal(snap["Coordinates"], pos[order])
    assert np.array_equal(snap["Velocities"], vel[order])
    assert np.array_equal(snap["Masses"], mass[order])
    assert np.array_equal(snap["CompositionType"], phase[order])
    assert np.array_equal(snap["SmoothingLength"], H[order])
    assert snap["time"] == 0.5 and snap["box_size"] == 2.0 and snap["compile_flags"] is None


def test_header_values_and_dtypes(tmp_path):
    """The header and dataset types are those of README.md."""
    path = tmp_path / "ic.hdf5"
    write_ic(path, *random_particles(n=7), 2.0)
    snap = read_snapshot(path)
    h = snap["header"]
    assert list(h["NumPart_ThisFile"]) == [7, 0, 0, 0, 0, 0]
    assert h["NumPart_ThisFile"].dtype == np.int32
    assert h["NumPart_Total"].dtype == np.uint32 and h["NumPart_Total"][0] == 7
    assert h["NumPart_Total_HighWord"].dtype == np.uint32 and not h["NumPart_Total_HighWord"].any()
    assert h["MassTable"].dtype == np.float64 and not h["MassTable"].any()
    assert (h["Time"], h["Redshift"], h["BoxSize"]) == (0.0, 0.0, 2.0)
    assert (h["NumFilesPerSnapshot"], h["Flag_DoublePrecision"]) == (1, 1)
    assert h["GIZMO_version"] == GIZMO_VERSION and isinstance(h["GIZMO_version"], int)
    assert (h["Omega0"], h["OmegaLambda"], h["HubbleParam"]) == (0.0, 0.0, 1.0)
    for flag in ("Flag_Sfr", "Flag_Cooling", "Flag_StellarAge", "Flag_Metals", "Flag_Feedback"):
        assert h[flag] == 0
    for unit in ("UnitLength_In_CGS", "UnitMass_In_CGS", "UnitVelocity_In_CGS"):
        assert h[unit] == 1.0
    assert snap["ParticleIDs"].dtype == np.uint64
    assert snap["CompositionType"].dtype == np.int32
    assert snap["Coordinates"].dtype == np.float64 and snap["Coordinates"].shape == (7, 3)


def with_bad(index, value):
    """Return the write_ic arguments with argument `index` replaced by `value`."""
    args = list(random_particles(n=5)) + [2.0]
    args[index] = value
    return args


@pytest.mark.parametrize("index, value, name", [
    (0, np.zeros((5, 2)), "pos"),
    (0, np.full((5, 3), 3.0), "pos"),
    (1, np.full((5, 3), np.nan), "vel"),
    (1, np.zeros((4, 3)), "vel"),
    (2, np.zeros(5), "mass"),
    (2, np.array([1.0, 1.0, np.inf, 1.0, 1.0]), "mass"),
    (3, np.zeros(5), "phase"),
    (3, -np.ones(5, dtype=int), "phase"),
    (4, np.ones((5, 1)), "H"),
    (4, -np.ones(5), "H"),
    (5, 0.0, "box_size"),
])
def test_bad_input_names_the_array(tmp_path, index, value, name):
    """A wrong shape, non-finite or out-of-range value raises ValueError naming the array."""
    with pytest.raises(ValueError, match=rf"^{name} \("):
        write_ic(tmp_path / "ic.hdf5", *with_bad(index, value))


def test_duplicate_ids_rejected(tmp_path):
    """Repeated ParticleIDs are an error naming ids."""
    with pytest.raises(ValueError, match=r"^ids \("):
        write_ic(tmp_path / "ic.hdf5", *random_particles(n=5), 2.0, ids=[1, 2, 2, 3, 4])


def test_rewriting_an_ic_never_shows_a_half_written_file(tmp_path):
    """An IC rewritten while a reader has the old one open (another command's run starting): the reader
    reads the old file whole, the path then holds the new one, and no temporary file is left."""
    import h5py

    path = tmp_path / "ic.hdf5"
    pos, vel, mass, phase, H = random_particles()
    write_ic(path, pos, vel, mass, phase, H, 2.0)
    with h5py.File(path, "r") as reader:
        write_ic(path, pos, vel, 2.0 * mass, phase, H, 2.0)
        assert np.array_equal(np.sort(reader["PartType0/Masses"][:]), np.sort(mass))
    assert np.array_equal(np.sort(read_snapshot(path)["Masses"]), np.sort(2.0 * mass))
    assert sorted(p.name for p in tmp_path.iterdir()) == ["ic.hdf5"]
    with pytest.raises(ValueError):  # bad input: nothing written, nothing left
        write_ic(path, pos, vel, -mass, phase, H, 2.0)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["ic.hdf5"]
