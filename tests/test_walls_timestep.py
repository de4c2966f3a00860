"""The viscous step limit next to walls (src/timestep.h, docs/walls.md "Time step"): MFM's wall faces
take the no-slip slope to the wall's velocity at the face, delta = s r from the fluid particle (half the
pair's distance), where the fluid's own faces difference over a spacing; in a column of rows that raises
the largest viscous rate from nu/dx^2 to nu/(dx delta), so the engine takes the limit 0.125 h^2/nu times
min(1, delta/dx). SPH's wall term has the bulk's largest rate and free-slip walls take no shear: both keep
the bulk limit. That the shortened limit keeps a channel stable is the walls benchmark's evidence
(poiseuille MFM N = 64, benchmarks/results/walls_2d/README.md): the bulk limit's instability there
took thousands of steps on a lattice sheared by many spacings, and a small channel at the bulk limit
(N = 16, nu raised to 0.8) stayed stable to steady state, so no test here cheap enough shows it."""

import json

import numpy as np
import pytest

from benchmarks.scenes import poiseuille
from ics.gizmo_hdf5 import write_particles
from tests.cbuild import mpirun
from tests.engine_run import binary, params_text, read_sorted

SOUND_SPEED = 10.0
"""The channel's sound speed (tests/test_walls.py's)."""
N = 16
"""Fluid rows across the channel."""


def channel_params(run, p, tmax, nu, **extra):
    """Write the channel IC p and its parameter file under run (viscosity nu, no body force unless
    given); return the parameter file."""
    run.mkdir(parents=True, exist_ok=True)
    write_particles(run / "ic.hdf5", p)
    tags = dict(BoxSize=p.box_size, GravityAcceleration_X=0.0, GravityAcceleration_Y=0.0, GravityAcceleration_Z=0.0,
                MaxSizeTimestep=0.1)
    tags.update(extra)
    text = params_text(run / "out", run / "ic.hdf5", tmax, tmax, [(poiseuille.RHO0, SOUND_SPEED, 1.0,
                                                                   nu * poiseuille.RHO0)], **tags)
    (run / "params.txt").write_text(text)
    return run / "params.txt"


def expected_viscous_limits(snap, box, nu, fraction):
    """Per fluid particle of the snapshot: the bulk limit 0.125 (1.5 dx)^2 / nu and the wall-shortened one,
    times min(1, delta/dx) with delta the smallest fraction * r over the wall particles within
    max(H_f, H_w) (periodic box); fraction(H_f, H_w) is the method's no-slip fraction (None: none)."""
    fluid, wall = snap["WallFlag"] == 0, snap["WallFlag"] == 1
    xf, xw = snap["Coordinates"][fluid, :2], snap["Coordinates"][wall, :2]
    Hf, Hw = snap["SmoothingLength"][fluid], snap["SmoothingLength"][wall]
    dx = np.sqrt(snap["Masses"][fluid] / snap["Density"][fluid])
    bulk = 0.125 * (1.5 * dx) ** 2 / nu
    if fraction is None:
        return bulk, bulk
    d = xf[:, None, :] - xw[None, :, :]
    d -= box * np.round(d / box)
    r = np.sqrt((d**2).sum(axis=2))
    near = r < np.maximum(Hf[:, None], Hw[None, :])
    gap = np.where(near, fraction(Hf[:, None], Hw[None, :]) * r, np.inf).min(axis=1)
    return bulk, bulk * np.minimum(1.0, gap / dx)


@pytest.mark.parametrize("config,fraction", [("mfm2d_walls", lambda hf, hw: hf / (hf + hw)),
                                             ("mfm2d_walls_slip", None), ("sph2d_walls", None)])
def test_viscous_limit_next_to_walls_is_the_gap_fraction_of_the_bulk(tmp_path, config, fraction):
    """--dry-run on the resting channel (N = 16, hexagonal lattice): the viscous limit is the smallest
    over the fluid of 0.125 h^2/nu min(1, delta/dx), recomputed here from snapshot_000's particles, and
    for MFM with no-slip it is 0.539 of the bulk's (delta = r/2 with the nearest wall particles about one
    lattice spacing away, dx = sqrt(dx_col dy) = 0.928 of it; 0.5 / 0.931 = 0.537 on an equilateral
    lattice); free-slip MFM and SPH keep the bulk limit."""
    nu = poiseuille.NU
    p = poiseuille.make(N, 2, 1.5, 7)
    par = channel_params(tmp_path, p, 1e-6, nu)
    proc = mpirun(1, binary(config), par, "--dry-run", timeout=120)
    assert proc.returncode == 0, proc.stderr
    dry = json.loads(proc.stdout)
    proc = mpirun(1, binary(config), par, timeout=120)  # snapshot_000: the state the dry run's limits are of
    assert proc.returncode == 0, proc.stderr
    snap = read_sorted(tmp_path / "out" / "snapshot_000.hdf5")
    bulk, limit = expected_viscous_limits(snap, p.box_size, nu, fraction)
    ratio = dry["dt_limits"]["viscous"] / bulk.min()
    print(f"{config}: viscous limit {dry['dt_limits']['viscous']:.6e}, bulk {bulk.min():.6e}, ratio {ratio:.4f}")
    assert dry["dt_limits"]["viscous"] == pytest.approx(limit.min(), rel=1e-12)
    if fraction is None:
        assert ratio == pytest.approx(1.0, rel=1e-12)
    else:
        # delta = half the distance to the nearest wall particles, in the first wall row half a column
        # across (the whole-column lattice's cells are not quite equilateral), against dx = sqrt(dx_col dy);
        # the tolerance allows the density's 0.1 % departure from the reference at rest
        geom = poiseuille.channel_geometry(N, 1.5, 7)
        nearest = np.hypot(geom["dx"] / 2.0, geom["dy"])
        assert ratio == pytest.approx(0.5 * nearest / np.sqrt(geom["dx"] * geom["dy"]), rel=2e-3)
