"""Snapshots state their units, and analysis.snapshot.load_yt opens them in those units.

A 2D SI snapshot (metres, kilograms: the IC header's UnitLength_In_CGS 100,
UnitMass_In_CGS 1000, UnitVelocity_In_CGS 100) and a 3D code-unit one, each written by a
one-step engine run on a uniform lattice: the snapshot states the units its IC states, and
what yt derives from the file (densities, positions, smoothing lengths, the box, and an SPH
slice through the particles) equals h5py's values in those units.
"""

import h5py
import numpy as np
import pytest

from analysis.snapshot import load_yt
from tests.cbuild import CONFIG_DIR, REPO, build_exec, mpirun
from ics.gizmo_hdf5 import SI_UNITS, write_ic
from tests.engine_run import params_text

yt = pytest.importorskip("yt")

N = {2: 16, 3: 8}
"""Lattice particles per side."""
BOX = {2: 4e-3, 3: 1.0}
"""Box side: 4 mm (the KH jet's) in the SI case, 1 in code units."""
RHO = 1000.0
"""Reference density (kg/m^3 in the SI case)."""


def snapshot(tmp_path, dims, units, edit_header=None):
    """Run the sph<dims>d test build for one step on a uniform lattice; return snapshot_000's path.
    edit_header: a function of the IC's h5py Header group, to change it before the run."""
    # a binary of this worktree's sources (the shared test build folder may hold another's)
    exe = build_exec(CONFIG_DIR / f"sph{dims}d.sh", REPO / "build" / "test_yt" / f"sph{dims}d" / "mfmsph")
    n, box = N[dims], BOX[dims]
    dx = box / n
    grid = (np.arange(n) + 0.5) * dx
    axes = np.meshgrid(*([grid] * dims), indexing="ij")
    pos = np.zeros((n**dims, 3))
    for k in range(dims):
        pos[:, k] = axes[k].ravel()
    H = np.full(len(pos), 2.171 * 1.5 * dx)  # Wendland C4 support at h/dx = 1.5
    tmp_path.mkdir(parents=True, exist_ok=True)
    ic = tmp_path / "ic.hdf5"
    write_ic(ic, pos, np.zeros_like(pos), np.full(len(pos), RHO * dx**dims), np.zeros(len(pos), int), H, box,
             units=units)
    if edit_header:
        with h5py.File(ic, "a") as f:
            edit_header(f["Header"])
    a = 10.0 * (box / 1e-3 if units else 1.0)
    tags = dict(BoxSize=box, MaxSizeTimestep=1e-12 * box)
    par = tmp_path / "params.txt"
    par.write_text(params_text(tmp_path / "out", ic, 1e-12 * box, 1e-12 * box, [(RHO, a, 1.0, 0.0)], **tags))
    proc = mpirun(1, exe, par, timeout=120)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    return tmp_path / "out" / "snapshot_000.hdf5"


def check_yt_against_h5py(path, length_m_per_unit, density_kg_m3_per_unit):
    """yt's densities, positions, smoothing lengths and box equal h5py's times the units."""
    with h5py.File(path, "r") as f:
        rho = f["PartType0/Density"][()]
        pos = f["PartType0/Coordinates"][()]
        H = f["PartType0/SmoothingLength"][()]
        box = float(f["Header"].attrs["BoxSize"])
    ds = load_yt(str(path))
    assert ds.kernel_name == "wendland4"  # the test builds' KERNEL_FUNCTION=7
    ad = ds.all_data()
    np.testing.assert_allclose(ad["gas", "density"].to("kg/m**3").value, rho * density_kg_m3_per_unit, rtol=1e-12)
    np.testing.assert_allclose(ad["gas", "particle_position"].to("m").value, pos * length_m_per_unit, rtol=1e-12,
                               atol=1e-300)
    np.testing.assert_allclose(ad["gas", "smoothing_length"].to("m").value, H * length_m_per_unit, rtol=1e-12)
    assert float(ds.domain_width[0].to("m")) == pytest.approx(box * length_m_per_unit, rel=1e-12)
    return ds, rho, box


def test_2d_si_snapshot_reads_in_si_with_a_slice_at_z0(tmp_path):
    """2D SI: the IC's 100/1000/100 and 'SI' in the snapshot; yt in m and kg; the slice at z = 0 gives
    the particles' density (yt's default slice at z = BoxSize/2 would be empty)."""
    path = snapshot(tmp_path, 2, SI_UNITS)
    with h5py.File(path, "r") as f:
        attrs = dict(f["Header"].attrs)
    assert (attrs["UnitLength_In_CGS"], attrs["UnitMass_In_CGS"], attrs["UnitVelocity_In_CGS"]) == SI_UNITS
    assert attrs["UnitTime_In_CGS"] == 1.0 and attrs["Spatial_Dimension"] == 2
    assert attrs["Unit_System"].decode().startswith("SI")
    assert "per unit depth" in attrs["Units_2D"].decode()
    # SI: 1 code length = 1 m, 1 code density = 1 kg/m^3
    ds, rho, box = check_yt_against_h5py(path, 1.0, 1.0)
    assert float(ds.length_unit.to("m")) == pytest.approx(1.0) and float(ds.mass_unit.to("kg")) == pytest.approx(1.0)
    frb = ds.slice_z0.to_frb(width=(box, "m"), resolution=24, center=[box / 2, box / 2, 0.0])
    sliced = frb["gas", "density"].to("kg/m**3").value
    # the lattice is uniform: every pixel of the normalised SPH slice has the particles' density
    np.testing.assert_allclose(sliced, np.mean(rho), rtol=1e-6)
    assert abs(np.mean(rho) / RHO - 1.0) < 0.05  # and that is the engine's 2D density of the lattice


def test_3d_code_unit_snapshot_says_so_and_reads_as_code_values(tmp_path):
    """3D code units: the header says 'code units' (placeholders of 1); yt's values are the file's."""
    path = snapshot(tmp_path, 3, None)
    with h5py.File(path, "r") as f:
        attrs = dict(f["Header"].attrs)
    assert attrs["UnitLength_In_CGS"] == 1.0 and attrs["UnitMass_In_CGS"] == 1.0
    assert attrs["Unit_System"].decode().startswith("code units") and "Units_2D" not in attrs  # as the IC says
    # placeholders of 1 are read as cm and g: 1 code length = 0.01 m, 1 code density = 1 g/cm^3 = 1000 kg/m^3
    ds, rho, box = check_yt_against_h5py(path, 0.01, 1000.0)
    frb = ds.slice("z", box / 2).to_frb(width=(box, "cm"), resolution=16, center=[box / 2] * 3)
    np.testing.assert_allclose(frb["gas", "density"].to("g/cm**3").value, np.mean(rho), rtol=1e-6)


def test_snapshot_states_what_the_ic_states(tmp_path):
    """Any unit system the IC states, with its words (h5py's variable-length string too), reaches
    the snapshot; an IC without unit attributes gives "not stated" with placeholders of 1."""
    def custom(header):
        header.attrs["UnitLength_In_CGS"], header.attrs["UnitMass_In_CGS"] = 0.1, 1e-3
        header.attrs["UnitVelocity_In_CGS"] = 0.1
        header.attrs["Unit_System"] = "mm, mg, mm/s"  # h5py: a variable-length UTF-8 string

    with h5py.File(snapshot(tmp_path / "custom", 2, SI_UNITS, custom), "r") as f:
        attrs = dict(f["Header"].attrs)
    assert (attrs["UnitLength_In_CGS"], attrs["UnitMass_In_CGS"], attrs["UnitVelocity_In_CGS"]) == (0.1, 1e-3, 0.1)
    assert attrs["UnitTime_In_CGS"] == pytest.approx(1.0) and attrs["Unit_System"].decode() == "mm, mg, mm/s"

    def bare(header):
        for name in ("UnitLength_In_CGS", "UnitMass_In_CGS", "UnitVelocity_In_CGS", "UnitTime_In_CGS", "Unit_System"):
            del header.attrs[name]

    with h5py.File(snapshot(tmp_path / "bare", 2, SI_UNITS, bare), "r") as f:
        attrs = dict(f["Header"].attrs)
    assert attrs["UnitLength_In_CGS"] == 1.0 and attrs["Unit_System"].decode().startswith("not stated")
