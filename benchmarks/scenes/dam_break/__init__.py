"""Dam break: a water column collapsing in air in a closed tank (2D, SI units; walls, gravity and
surface tension; docs/walls.md), against Martin & Moyce (1952).

Reference: J. C. Martin & W. J. Moyce 1952, "Part IV. An experimental study of the collapse of
liquid columns on a rigid horizontal plane", Phil. Trans. R. Soc. Lond. A 244, 312-324,
doi:10.1098/rsta.1952.0006; the case n^2 = 2 (a column of width a and height 2a) with
a = 2.25 in = 0.05715 m. The numbers below are the paper's Tables 2 and 6 as tabulated in the
validation scripts of the open-source Ocellaris CFD code; they agree within ~3 % with independent
digitisations of the paper's Fig. 3 (PySPH's example data for a = 2.25 in).
  surge front    Z = x_front / a        against T   = t sqrt(2 g / a)   (FRONT_T, FRONT_Z)
  column height  H = height / (2 a)     against tau = t sqrt(g / a)     (HEIGHT_TAU, HEIGHT_H)
The experiment's gate is withdrawn in a finite time, which delays the early front against an
instantaneous release; the comparison here uses the paper's times unshifted.

Set-up: the column (N particles across a, 2a high, hexagonal lattice) stands at the left wall of a
tank of length L = 6a - 2 wall layers and the same height (the engine's box is square), the rest
filled with air, walls all round (no-slip; the viscous wall term is negligible at these Reynolds
numbers). Water: rho0 = 1000 kg/m^3, mu = 1.0e-3 Pa s, Tait gamma 7, artificial sound speed
a_w = 20 m/s = 13 sqrt(2 g 2a) (Mach <= 0.1 at the Ritter front speed 2 sqrt(g 2a) = 2.1 m/s,
density changes <= 1 %). Air: rho0 = 1.2 kg/m^3 (density ratio 833), mu = 1.8e-5 Pa s, gamma 1.4,
artificial sound speed 60 m/s, which sets the time step (three times the water's steps; the real
340 m/s would cost 17 times). The air's stiffness B = rho_air a_air^2 / 1.4 = 3086 Pa is 2.75
times the column's head rho g 2a = 1121 Pa; with a_air = 20 m/s (B = 343 Pa, under the head) the
air at the column's foot is crushed and the run blows up within T = 0.2 (MFM, N = 10: the sum of
m|u| 30 times the physical one). The background pressure p0 = B_air makes the air's Tait EOS the
adiabatic p = p0 (rho / rho0)^1.4, positive for every density.
Both fluids start at rest in hydrostatic balance (the exact Tait column, as ics.hydrostatic),
the water's pressure at the column's top being the air's there; at t = 0 the gate is gone.
Surface tension: sigma = 0.0728 N/m (water-air); its Bond number rho g a^2 / sigma = 440, so it
hardly matters for the front, but the scene exercises walls, two phases and surface tension
together.

Metrics (analyse): per snapshot the front Z and the wall height H, measured two ways:
  * column presence (the metric): the water's area sum(m / rho) per column of width dx; the front
    is the right end of the run of columns from the left wall that hold at least half a particle's
    area each (one empty column inside the run is bridged), the height is the first column's
    water area over dx;
  * extremes (reported): the largest x of any water particle's centre, the largest y of the
    water's centres in the first column;
  * the second column's water area over dx (reported, height_error_second_column): a film one
    particle thick that stays on the wall (see docs/walls.md) fills the first column only.
  * the wall probe: the pressure on the wall behind the column PROBE_Y = a/4 above the floor,
    from a weighted linear least-squares fit to the fluid particles within 2 dx (exact for a linear
    field), as P = (p - p0) / (rho_w g 2a); at t = 0 against the IC's exact hydrostatic pressure
    there (probe_pressure_t0_error), and its scatter about a 5-snapshot running mean up to T = 3
    (probe_pressure_scatter; the experiment measured no pressure, so the two methods compare).
front_position_error = max |Z_sim(T) - Z_exp| / Z_exp over the points with T <= 3 (Z_sim linear
between snapshots), height_error likewise over the points with tau <= 3.1 (the 3.06 point
included); the RMS of each too; the largest air speed over the run (relative to 2 sqrt(g 2a)).
Command line: python -m analysis dam_break RUN_DIR [RUN_DIR2 ...] [--figure PNG]
"""

import argparse
import json
import os
import sys

from benchmarks import timestep
from benchmarks.scenes import capillary

from .ic import (AIR, BOX_OVER_A, COURANT, DEFAULT_N, DEFAULT_TMAX, FRONT_T, FRONT_T_MAX,  # noqa: F401 - the
                 FRONT_Z, GAMMA, GRAVITY, HEIGHT_H, HEIGHT_TAU, HEIGHT_TAU_MAX,  # scene's constants and IC
                 MIN_STEP_FRACTION, MU, P0, PROBE_RADIUS, PROBE_Y, RHO, SIGMA, SNAPSHOT_DT, SOUND_SPEED, T_END,
                 UNITS, WATER, A,
                 geometry, make, tait_column, tait_density, time_scale, water_rows)
from .metrics import (analyse, errors, front_and_height, probe_pressure, probe_reference, probe_scatter,  # noqa: F401
                      series, tank_top, tank_walls)  # the measures
from .figures import compare_figures, figure, figure_particles  # noqa: F401 - compare_figures: the scene interface


def flags(setup):
    """Config.sh flags: viscosity, surface tension (unless switched off), gravity, walls. SPH keeps the
    paper's pressure force (16): with SPH_DENSITY_WEIGHTED_PRESSURE the run blows up by T = 0.3
    (N = 10, without surface tension too; air at 120 m/s). Option free_slip (--set free_slip=true):
    free-slip walls."""
    slip = ["BOX_BND_FREE_SLIP"] if getattr(setup, "free_slip", False) else []
    return capillary.flags(setup) + ["GRAVITY_UNIFORM", "BOX_BND_PARTICLES"] + slip


def acoustic_step(N):
    """Return the engine's acoustic limit on the IC lattice at rest (s): the air's sound speed."""
    return timestep.acoustic(COURANT, A / N, max(SOUND_SPEED))


def params(setup):
    """Parameter-file tags of the tank."""
    geom = geometry(setup.N, setup.hdx, setup.kernel)[2]
    tags = {
        "TimeBegin": 0.0,
        "TimeMax": setup.tmax,
        "TimeBetSnapshot": SNAPSHOT_DT * time_scale(),
        "CourantFac": COURANT,
        "MaxSizeTimestep": 1e-3,
        "MinSizeTimestep": MIN_STEP_FRACTION * acoustic_step(setup.N),
        "BoxSize": geom["box_size"],
        "DesNumNgb": 0,
        "BackgroundPressure": P0,
        "PhaseReferenceDensity": list(RHO),
        "PhaseSoundSpeed": list(SOUND_SPEED),
        "PhasePolytropicIndex": list(GAMMA),
        "PhaseDynamicViscosity": list(MU),
        "GravityAcceleration_X": 0.0,
        "GravityAcceleration_Y": -GRAVITY,
        "GravityAcceleration_Z": 0.0,
    }
    if capillary.surface_tension_on(setup):
        tags["SurfaceTensionCoeff"] = SIGMA
    return tags


def make_ic(setup):
    """The tank of make()."""
    return make(setup.N, setup.dims, setup.hdx, setup.kernel)


def main(argv=None):
    """Print the metrics of each OUTDIR as JSON (the series left out); --figure draws them all."""
    parser = argparse.ArgumentParser(prog="python -m analysis dam_break")
    parser.add_argument("outdirs", nargs="+", help="run OutputDirs holding snapshot_NNN.hdf5 (two: both methods)")
    parser.add_argument("--figure", help="PNG of the front and height of every run against the experiment")
    parser.add_argument("--labels", help="comma-separated labels of the runs in the figure")
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    args.outdirs = [os.path.join(d, "output") if os.path.isdir(os.path.join(d, "output")) else d for d in args.outdirs]
    labels = args.labels.split(",") if args.labels else args.outdirs
    results = []
    for outdir in args.outdirs:
        m = analyse(outdir)
        results.append(m)
        print(json.dumps({outdir: {k: v for k, v in m.items() if k != "series"}}, indent=2))
    if args.figure:
        figure(list(zip(labels, results)), args.figure)
    return 0


if __name__ == "__main__":
    sys.exit(main())
