"""Write initial conditions in the GIZMO HDF5 layout that mfmsph reads (README.md).

The header declares the scene's units as GIZMO does (UnitLength_In_CGS,
UnitMass_In_CGS, UnitVelocity_In_CGS, and UnitTime_In_CGS = length/velocity) plus
Unit_System in words: SI scenes (the KH jet) 100, 1000, 100; dimensionless scenes
write 1 as a placeholder and say "code units". The engine is unit-agnostic: it reads
these attributes from the IC and states the same units in every snapshot.
"""

import os

import h5py
import numpy as np

GIZMO_VERSION = 2022
"""Value of the Header attribute GIZMO_version (an int, as GIZMO writes it)."""
SI_UNITS = (100.0, 1000.0, 100.0)
"""(length in cm, mass in g, velocity in cm/s) of metres, kilograms and m/s."""
CODE_UNITS = None
"""Dimensionless code units: no physical scale (the header carries placeholders of 1)."""
def _checked_units(units):
    """Return units as three positive finite numbers, or raise ValueError."""
    values = np.asarray(units, dtype=float)
    if values.shape != (3,) or not np.all(np.isfinite(values)) or np.any(values <= 0):
        raise ValueError(f"units: expected (length in cm, mass in g, velocity in cm/s), three positive "
                         f"numbers, or None for code units; got {units!r}")
    return values


def unit_system_text(units):
    """Return Header/Unit_System in words, as the engine writes it (src/io.c units_text)."""
    if units is None:
        return "code units (dimensionless); the UnitX_In_CGS values of 1 are placeholders"
    length, mass, velocity = (float(u) for u in units)
    if (length, mass, velocity) == SI_UNITS:
        return "SI: length m, mass kg, velocity m/s, time s"
    if (length, mass, velocity) == (1.0, 1.0, 1.0):
        return "CGS: length cm, mass g, velocity cm/s, time s"
    return "length, mass and velocity units as in UnitLength/Mass/Velocity_In_CGS (cm, g, cm/s)"


def _as_array(name, value, shape, dtype):
    """Return `value` as a finite array of `dtype` and `shape` (-1: any length), or raise."""
    arr = np.asarray(value)
    if arr.ndim != len(shape) or any(s != -1 and s != a for s, a in zip(shape, arr.shape)):
        want = "x".join("N" if s == -1 else str(s) for s in shape)
        raise ValueError(f"{name}: expected shape {want}, got {arr.shape}")
    if np.issubdtype(dtype, np.integer):
        if not (np.issubdtype(arr.dtype, np.integer) or arr.size == 0):
            raise ValueError(f"{name}: expected integers, got dtype {arr.dtype}")
    elif not np.issubdtype(arr.dtype, np.number) or np.iscomplexobj(arr):
        raise ValueError(f"{name}: expected real numbers, got dtype {arr.dtype}")
    if not np.all(np.isfinite(arr)):
        bad = int(np.count_nonzero(~np.isfinite(arr)))
        raise ValueError(f"{name}: {bad} non-finite value(s)")
    return arr.astype(dtype)


def _check_positive(name, arr):
    """Raise unless every element of `arr` is > 0."""
    if np.any(arr <= 0):
        raise ValueError(f"{name}: {int(np.count_nonzero(arr <= 0))} value(s) <= 0")


def _validated(pos, vel, mass, phase, H, box_size, time, ids):
    """Return the checked, converted arrays as a dict of PartType0 dataset name -> array."""
    pos = _as_array("pos (Coordinates)", pos, (-1, 3), np.float64)
    n = len(pos)
    if n == 0:
        raise ValueError("pos (Coordinates): no particles")
    box = _as_array("box_size (BoxSize)", box_size, (), np.float64)
    _check_positive("box_size (BoxSize)", box)
    _as_array("time (Time)", time, (), np.float64)
    if np.any(pos < 0) or np.any(pos >= box):
        raise ValueError(f"pos (Coordinates): positions outside the box [0, {float(box)})")
    data = {
        "Coordinates": pos,
        "Velocities": _as_array("vel (Velocities)", vel, (n, 3), np.float64),
        "Masses": _as_array("mass (Masses)", mass, (n,), np.float64),
        "CompositionType": _as_array("phase (CompositionType)", phase, (n,), np.int32),
        "SmoothingLength": _as_array("H (SmoothingLength)", H, (n,), np.float64),
    }
    _check_positive("mass (Masses)", data["Masses"])
    _check_positive("H (SmoothingLength)", data["SmoothingLength"])
    if np.any(data["CompositionType"] < 0):
        raise ValueError("phase (CompositionType): negative phase index")
    ids = np.arange(1, n + 1) if ids is None else ids
    data["ParticleIDs"] = _as_array("ids (ParticleIDs)", ids, (n,), np.int64)
    if np.any(data["ParticleIDs"] < 1) or len(np.unique(data["ParticleIDs"])) != n:
        raise ValueError("ids (ParticleIDs): IDs must be unique and >= 1")
    data["ParticleIDs"] = data["ParticleIDs"].astype(np.uint64)
    return data


def _write_header(group, n, box_size, time, units=CODE_UNITS):
    """Write the README's Header attributes for `n` type-0 particles in `units`."""
    counts = np.array([n, 0, 0, 0, 0, 0])
    group.attrs["NumPart_ThisFile"] = counts.astype(np.int32)
    group.attrs["NumPart_Total"] = (counts & 0xFFFFFFFF).astype(np.uint32)
    group.attrs["NumPart_Total_HighWord"] = (counts >> 32).astype(np.uint32)
    group.attrs["MassTable"] = np.zeros(6, dtype=np.float64)
    group.attrs["Time"] = np.float64(time)
    group.attrs["Redshift"] = np.float64(0.0)
    group.attrs["BoxSize"] = np.float64(box_size)
    group.attrs["NumFilesPerSnapshot"] = np.int32(1)
    group.attrs["Flag_DoublePrecision"] = np.int32(1)
    group.attrs["GIZMO_version"] = np.int32(GIZMO_VERSION)
    group.attrs["Omega0"] = np.float64(0.0)
    group.attrs["OmegaLambda"] = np.float64(0.0)
    group.attrs["HubbleParam"] = np.float64(1.0)
    for flag in ("Flag_Sfr", "Flag_Cooling", "Flag_StellarAge", "Flag_Metals", "Flag_Feedback"):
        group.attrs[flag] = np.int32(0)
    length, mass, velocity = (1.0, 1.0, 1.0) if units is None else _checked_units(units)
    group.attrs["UnitLength_In_CGS"] = np.float64(length)
    group.attrs["UnitMass_In_CGS"] = np.float64(mass)
    group.attrs["UnitVelocity_In_CGS"] = np.float64(velocity)
    group.attrs["UnitTime_In_CGS"] = np.float64(length / velocity)
    group.attrs["Unit_System"] = np.bytes_(unit_system_text(units))  # fixed-length ASCII, as the engine writes


def write_ic(path, pos, vel, mass, phase, H, box_size, time=0.0, ids=None, units=CODE_UNITS, wall=None):
    """Write a GIZMO-format HDF5 IC file with one particle type (PartType0).

    pos, vel: (N, 3) positions (length, inside [0, box_size), z = 0 in 2D) and
    velocities (length/time); mass: (N,) masses; phase: (N,) phase index >= 0;
    H: (N,) kernel support radius (length), stored as SmoothingLength;
    box_size: periodic box side (length); time: Header Time; ids: (N,) unique
    IDs >= 1 (default 1..N); units: (cm, g, cm/s) of the code's length, mass and
    velocity (SI_UNITS for metres and kilograms) or CODE_UNITS; wall: (N,) 0 (fluid) or 1
    (wall particle), written as PartType0/WallFlag (only a BOX_BND_PARTICLES build reads it),
    or None to write no such dataset. Raises ValueError naming the offending array. The file is
    written beside `path` and moved onto it when complete: an engine reading the old file (another
    command's run starting) never sees a half-written one.
    """
    data = _validated(pos, vel, mass, phase, H, box_size, time, ids)
    if wall is not None:
        flags = _as_array("wall (WallFlag)", wall, (len(data["Masses"]),), np.int32)
        if np.any((flags != 0) & (flags != 1)):
            raise ValueError("wall (WallFlag): values must be 0 (fluid) or 1 (wall)")
        data["WallFlag"] = flags
    if units is not None:
        _checked_units(units)
    tmp = f"{path}.tmp{os.getpid()}"
    try:
        with h5py.File(tmp, "w") as f:
            _write_header(f.create_group("Header"), len(data["Masses"]), box_size, time, units)
            part = f.create_group("PartType0")
            for name, arr in data.items():
                part.create_dataset(name, data=arr)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def write_particles(path, particles, time=0.0):
    """Write an `ics.particles.Particles` set with `write_ic`."""
    p = particles
    write_ic(path, p.pos, p.vel, p.mass, p.phase, p.H, p.box_size, time=time, units=p.units,
             wall=getattr(p, "wall", None))
