"""Read what an mfmsph run writes: snapshots, conservation.txt, run_summary.json.

Layouts are those of README.md; all values are in code units.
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
