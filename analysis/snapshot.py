"""Read what an mfmsph run writes: snapshots, conservation.txt, run_summary.json.

Layouts are those of README.md; the readers return values in the file's units (the header's
UnitX_In_CGS and Unit_System say which); load_yt opens a snapshot with yt in those units.
"""

import json
import os
import re

import h5py
import numpy as np

SNAPSHOT_PATTERN = re.compile(r"^snapshot_(\d+)\.hdf5$")
"""File name of a snapshot in OutputDir; the group is its number."""


def _attr_value(value):
    """Return an HDF5 attribute as a plain Python/numpy value (bytes decoded)."""
    if isinstance(value, bytes):
        return value.decode()
    if isinstance(value, np.ndarray) and value.dtype.kind in "SO":
        return [v.decode() if isinstance(v, bytes) else str(v) for v in value.ravel()]
    if isinstance(value, np.generic):
        return value.item()
    return value


def _compile_flags(value):
    """Return Compile_Flags (one string or a list of strings) as a list of non-empty lines."""
    if value is None:
        return None
    lines = value if isinstance(value, list) else str(value).splitlines()
    return [line.strip() for line in lines if line.strip()]


def read_snapshot(path):
    """Read a GIZMO HDF5 snapshot or IC file into a dict.

    Every PartType0 dataset (e.g. "Coordinates", "Velocities", "Masses",
    "Density") comes back as a numpy array sorted by ParticleIDs, plus
    "time" (Header Time), "box_size" (Header BoxSize), "compile_flags"
    (list of Config.sh lines, None if absent) and "header" (all attributes).
    """
    with h5py.File(path, "r") as f:
        header = {k: _attr_value(v) for k, v in f["Header"].attrs.items()}
        part = f["PartType0"]
        data = {name: part[name][()] for name in part}
    order = np.argsort(data["ParticleIDs"], kind="stable")
    snap = {name: arr[order] for name, arr in data.items()}
    snap["time"] = float(header["Time"])
    snap["box_size"] = float(header["BoxSize"])
    snap["compile_flags"] = _compile_flags(header.get("Compile_Flags"))
    snap["header"] = header
    return snap


def list_snapshots(outdir):
    """Return the paths of OutputDir's snapshot_NNN.hdf5 files in order of NNN."""
    found = []
    for name in os.listdir(outdir):
        match = SNAPSHOT_PATTERN.match(name)
        if match:
            found.append((int(match.group(1)), os.path.join(outdir, name)))
    return [path for _, path in sorted(found)]


def _column_names(path):
    """Return the column names of the last '#' line of a whitespace table."""
    names = None
    with open(path) as f:
        for line in f:
            if line.startswith("#"):
                tokens = line.lstrip("#").split()
                names = tokens or names
    if not names:
        raise ValueError(f"{path}: no '#' header line naming the columns")
    return names


def read_conservation(outdir):
    """Read OutputDir/conservation.txt into a dict column name -> 1D array (one per step)."""
    path = os.path.join(outdir, "conservation.txt")
    names = _column_names(path)
    table = np.loadtxt(path, comments="#", ndmin=2)
    if table.size == 0:
        table = np.zeros((0, len(names)))
    if table.shape[1] != len(names):
        raise ValueError(f"{path}: {table.shape[1]} columns but header names {len(names)}")
    return {name: table[:, i] for i, name in enumerate(names)}


def read_summary(outdir):
    """Read OutputDir/run_summary.json (status, steps, particle_updates, timings...)."""
    with open(os.path.join(outdir, "run_summary.json")) as f:
        return json.load(f)


YT_KERNELS = {3: "cubic", 6: "wendland2", 7: "wendland4", 9: "wendland6"}
"""yt's kernel_name for each KERNEL_FUNCTION of Config.sh (yt's smoothing length is the
support radius, as the code's SmoothingLength)."""


def header_units(header):
    """Return yt's unit_base {"length": (L, "cm"), "mass": (M, "g"), "velocity": (V, "cm/s")}
    from a snapshot header's UnitLength/Mass/Velocity_In_CGS (1 where absent: older files)."""
    length = float(header.get("UnitLength_In_CGS", 1.0))
    mass = float(header.get("UnitMass_In_CGS", 1.0))
    velocity = float(header.get("UnitVelocity_In_CGS", 1.0))
    return {"length": (length, "cm"), "mass": (mass, "g"), "velocity": (velocity, "cm/s")}


def compile_flag_value(flags, name, default=None):
    """Return the value of `NAME=value` among Config.sh lines (`default` if absent)."""
    for line in flags or ():
        key, _, value = line.partition("=")
        if key.strip() == name:
            return value.strip()
    return default


def load_yt(path):
    """Open an mfmsph snapshot with yt, in the snapshot's own units and kernel.

    Returns a yt GIZMO dataset with unit_base from the header (SI scenes: m, kg, m/s, so
    ds.length_unit is 1 m; code-unit scenes: the placeholders of 1, read as cm, g, cm/s), the
    code's kernel (KERNEL_FUNCTION of Header/Compile_Flags: 7 -> 'wendland4', ...), and a
    periodic bounding box of the code's box. In 2D (Header/Spatial_Dimension 2) every
    particle lies at z = 0: the box is [0, L]^2 in x, y and one largest SmoothingLength
    either side of 0 in z, and ds.slice_z0 is a ready slice at z = 0 (yt's SPH slices
    normalise by the kernel sum, so the 3D kernel gives 2D values there); use it, e.g.
    yt.SlicePlot(ds, "z", ("gas", "density"), center=[L/2, L/2, 0]) or
    ds.slice_z0.to_frb(...), not the default slice at z = BoxSize/2 or a projection (a
    projection through the slab is not a 2D quantity). In 2D the masses are per unit depth
    (kg/m in SI) while yt labels them kg; densities (mass/length^3) are right as labelled.
    """
    import yt  # imported here: yt is slow to import and only this reader needs it

    with h5py.File(path, "r") as f:
        header = {k: _attr_value(v) for k, v in f["Header"].attrs.items()}
        h_max = float(np.max(f["PartType0/SmoothingLength"][()]))
    flags = _compile_flags(header.get("Compile_Flags"))
    kernel = int(compile_flag_value(flags, "KERNEL_FUNCTION", 7))
    if kernel not in YT_KERNELS:
        raise ValueError(f"{path}: KERNEL_FUNCTION={kernel} has no yt kernel; known: {sorted(YT_KERNELS)}")
    dims = int(header.get("Spatial_Dimension", 3))
    box = float(header["BoxSize"])
    z_range = [-h_max, h_max] if dims == 2 else [0.0, box]
    bbox = [[0.0, box], [0.0, box], z_range]
    si = header_units(header)["length"][0] == 100.0
    quiet = yt.funcs.mylog.level
    yt.funcs.mylog.setLevel(40)  # yt warns that a bounding box turns periodicity off: turned on below
    try:
        ds = yt.load(path, unit_base=header_units(header), kernel_name=YT_KERNELS[kernel], bounding_box=bbox,
                     unit_system="mks" if si else "cgs")
    finally:
        yt.funcs.mylog.setLevel(quiet)
    ds.force_periodicity()  # the code's box is periodic
    if si:  # show SI quantities in SI, not yt's kpc and Msun
        ds.length_unit.convert_to_units("m")
        ds.mass_unit.convert_to_units("kg")
    ds.mfmsph_dims = dims
    if dims == 2:
        ds.slice_z0 = ds.slice("z", 0.0)
    return ds
