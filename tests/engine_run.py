"""Run the binary of a test configuration on arrays written as an IC (for engine tests)."""

import hashlib
import pathlib
import re

import h5py
import numpy as np

from ics.gizmo_hdf5 import write_ic
from tests.cbuild import CONFIG_DIR, REPO, build_exec, mpirun

# One folder per checkout: two checkouts testing at once must not link over each other's binaries.
BUILD_ROOT = pathlib.Path("/tmp/mfmsph-tests") / hashlib.md5(str(REPO).encode()).hexdigest()[:8]


def binary(config_name):
    """Build (once) and return the binary of tests/configs/<config_name>.sh."""
    exe = BUILD_ROOT / config_name / "mfmsph"
    return build_exec(CONFIG_DIR / f"{config_name}.sh", exe)


def params_text(outdir, ic, tmax, dt_snap, phases, **extra):
    """A parameter file; phases is a list of (rho0, a, gamma, mu) tuples."""
    tags = {
        "InitCondFile": ic, "OutputDir": outdir, "TimeBegin": 0.0, "TimeMax": tmax,
        "TimeBetSnapshot": dt_snap, "CourantFac": 0.25, "MaxSizeTimestep": 1.0,
        "MinSizeTimestep": 0.0, "BoxSize": 1.0, "DesNumNgb": 0, "BackgroundPressure": 0.0,
        "TimeLimitCPU": 0, "CpuTimeBetRestartFile": 0,
        "PhaseReferenceDensity": ",".join(str(p[0]) for p in phases),
        "PhaseSoundSpeed": ",".join(str(p[1]) for p in phases),
        "PhasePolytropicIndex": ",".join(str(p[2]) for p in phases),
    }
    if phases[0][3] is not None:
        tags["PhaseDynamicViscosity"] = ",".join(str(p[3]) for p in phases)
    tags.update(extra)
    return "".join(f"{k} {v}\n" for k, v in tags.items())


def set_param(par, tag, value):
    """Give tag the value `value` in parameter file par, whose line `tag ...` must be there once
    (a resumed run may change TimeMax, TimeLimitCPU and a few others)."""
    text, n = re.subn(rf"(?m)^{tag}[ \t].*$", f"{tag} {value}", par.read_text())
    assert n == 1, f"{par}: {n} lines of {tag}"
    par.write_text(text)


def run_case(tmp, config_name, pos, vel, mass, phase, H, nranks=1, tmax=1e-9, dt_snap=None, phases=None,
             **extra):
    """Write the IC and parameters under tmp, run, and return (process, outdir)."""
    tmp = pathlib.Path(tmp)
    tmp.mkdir(parents=True, exist_ok=True)
    ic = tmp / "ic.hdf5"
    write_ic(ic, pos, vel, mass, phase, H, box_size=1.0)
    out = tmp / "out"
    phases = phases or [(1.0, 10.0, 1.0, 0.01 if "visc" in config_name or config_name.startswith("sph") else None)]
    par = tmp / "params.txt"
    par.write_text(params_text(out, ic, tmax, dt_snap or tmax, phases, **extra))
    proc = mpirun(nranks, binary(config_name), par, timeout=600)
    return proc, out


def read_sorted(path):
    """All PartType0 datasets of a snapshot, sorted by ParticleIDs."""
    with h5py.File(path, "r") as f:
        g = f["PartType0"]
        order = np.argsort(g["ParticleIDs"][:])
        return {k: g[k][:][order] for k in g.keys()}


def wall_momentum_error(cons, g):
    """The fluid's momentum against the body force and the force on the walls, step by step
    (leapfrog: the mean of the wall force at a step's two ends), from a BOX_BND_PARTICLES run's
    conservation.txt rows `cons` and the body force g (one entry per dimension). Returns (steps,
    the largest deviation relative to the run's largest sum m|u|)."""
    d = len(g)
    dt, mass, mom, force = cons[1:, 2], cons[0, 3], cons[:, 4:4 + d], cons[:, 9:9 + d]
    predicted = mom[0] + np.cumsum(dt[:, None] * (mass * np.asarray(g, float) - 0.5 * (force[1:] + force[:-1])), axis=0)
    return len(dt), float(np.abs(predicted - mom[1:]).max() / cons[:, 8].max())


def tank_wall_surfaces(geom):
    """(x_lo, x_hi, y_lo, y_hi): the wall surfaces of a closed tank of ics.walls.walled_hex_box
    (wall_x=True). In y, half a row spacing beyond the outer fluid rows; in x, whose outer sites
    alternate by half a spacing from row to row, a quarter spacing beyond the mean outer column."""
    q = 0.25 * geom["dx"]
    return geom["x_lo"] - q, geom["x_hi"] - q, geom["y_lo"], geom["y_hi"]

