"""Hydrostatic tank: liquid under gas at rest in a closed tank with gravity (2D, code units;
BOX_BND_PARTICLES, GRAVITY_UNIFORM): the pressure profile against the exact one of the Tait EOS,
and the spurious speeds (docs/walls.md).

The tank is FLUID_HEIGHT high inside its walls, the liquid LIQUID_DEPTH deep. Each phase follows
its Tait EOS p = p0 + B [(rho/rho0)^gamma - 1] (src/eos.h) and the exact hydrostatic balance
dp/dy = -rho(p) g, integrated from p = p0 at the top of the gas and continuous across the liquid
surface (`pressure`); the particles start in that state (masses m = rho(y) / omega). N is the
number of particle rows between the bottom and the top wall. The option density_ratio (default
RHO[0] / RHO[1] = 10) sets the gas's rho0 = RHO[0] / density_ratio, its viscosity keeping the
liquid's kinematic viscosity and its sound speed the scene's (the stability sweep's tank axes).

Analysis: python -m analysis hydrostatic RUN_DIR  (prints JSON). pressure_profile_error is the RMS
of p - p_exact(y) over the fluid particles of the last snapshot, relative to the hydrostatic
pressure difference p_exact(bottom) - p_exact(top), y from the bottom wall surface found in the
first snapshot. The spurious speeds are the largest |u| of each phase in the last snapshot, also
relative to sqrt(g depth).
"""

import argparse
import json
import sys

import numpy as np

from analysis.snapshot import list_snapshots, read_snapshot
from analysis.walls import wall_surfaces
from ics.walls import lattice_particles, walled_hex_box

from .. import timestep

FLUID_HEIGHT = 1.0
"""Height of the fluid column, bottom wall surface to top wall surface (length)."""
LIQUID_DEPTH = 0.5
"""Depth of the liquid (length)."""
GRAVITY = 1.0
"""g, pointing down (-y) (length / time**2)."""
RHO = (1.0, 0.1)
"""Reference densities rho0 of liquid (phase 0) and gas (phase 1) (mass / length**2)."""
SOUND_SPEED = (10.0, 10.0)
"""Artificial sound speeds a of liquid and gas (length / time): 10 sqrt(g H)."""
GAMMA = (7.0, 1.0)
"""Polytropic exponents of liquid and gas."""
P0 = 1.0
"""Background pressure p0: the pressure at the top of the gas (pressure)."""
DYNAMIC_VISCOSITY = (0.01, 0.001)
"""mu of liquid and gas: the same kinematic viscosity 0.01 in both."""
DENSITY_RATIO = RHO[0] / RHO[1]
"""The default liquid-to-gas density ratio (the option density_ratio)."""
MAX_STEP = 0.01
"""MaxSizeTimestep of the tank (time)."""
DEFAULT_N = 32
"""Default particle rows from the bottom to the top wall."""
DEFAULT_TMAX = 5.0
"""Default end time: 50 sound crossings of the tank, 7 free-fall times sqrt(depth / g)."""


# ---------------------------------------------------------------- the exact state and the IC

def setup_density_ratio(setup):
    """The run's density_ratio option (DENSITY_RATIO where the setup does not set it)."""
    return getattr(setup, "density_ratio", DENSITY_RATIO)


def phase_constants(density_ratio=DENSITY_RATIO):
    """Return (rho0, mu) of liquid and gas at the liquid-to-gas density ratio."""
    rho = (RHO[0], RHO[0] / density_ratio)
    return rho, (DYNAMIC_VISCOSITY[0], DYNAMIC_VISCOSITY[1] * (rho[1] / RHO[1]))  # the same nu


def density(phase, p, density_ratio=DENSITY_RATIO):
    """Return rho(p) of the Tait EOS of `phase`."""
    rho0 = phase_constants(density_ratio)[0][phase]
    return timestep.tait_density(p, rho0, SOUND_SPEED[phase], GAMMA[phase], P0)


def _column(phase, p_top, depth, density_ratio=DENSITY_RATIO):
    """Pressure at `depth` below a point of pressure p_top in one phase (benchmarks.timestep.tait_column)."""
    rho0 = phase_constants(density_ratio)[0][phase]
    return timestep.tait_column(p_top, depth, rho0, SOUND_SPEED[phase], GAMMA[phase], P0, GRAVITY)


def pressure(h, density_ratio=DENSITY_RATIO):
    """Return the exact hydrostatic pressure at height h above the bottom wall surface (array)."""
    h = np.asarray(h, dtype=float)
    p_surface = _column(1, P0, FLUID_HEIGHT - LIQUID_DEPTH, density_ratio)
    gas = _column(1, P0, np.clip(FLUID_HEIGHT - h, 0.0, None), density_ratio)
    liquid = _column(0, p_surface, np.clip(LIQUID_DEPTH - h, 0.0, None), density_ratio)
    return np.where(h >= LIQUID_DEPTH, gas, liquid)


def tank_geometry(N, hdx, kernel):
    """Return (pos, wall, geometry) of the tank's lattice."""
    return walled_hex_box(N, None, FLUID_HEIGHT, hdx, kernel, wall_x=True)


def make(N, dims, hdx, kernel, density_ratio=DENSITY_RATIO):
    """Return the tank `Particles`: liquid rows under gas rows, in hydrostatic balance, at rest."""
    if dims != 2:
        raise ValueError("hydrostatic: the tank is 2D (dims = 2)")
    if int(round(N * LIQUID_DEPTH / FLUID_HEIGHT)) != N * LIQUID_DEPTH / FLUID_HEIGHT:
        raise ValueError(f"hydrostatic: N = {N} rows do not put the liquid surface between two rows; use an even N")
    pos, wall, geom = tank_geometry(N, hdx, kernel)
    p = lattice_particles(pos, wall, geom, 1.0, kernel)  # masses 1 / omega: then times rho(y)
    fluid = wall == 0
    h = pos[:, 1] - geom["y_lo"]
    p.phase[fluid & (h > LIQUID_DEPTH)] = 1
    p_exact = pressure(h, density_ratio)
    rho = np.where(p.phase == 0, density(0, p_exact, density_ratio), density(1, p_exact, density_ratio))
    p.mass[fluid] *= rho[fluid]
    p.mass[~fluid] *= RHO[0]
    p.geometry = geom
    return p


# ---------------------------------------------------------------- the run

def flags(setup):
    """Config.sh flags: viscosity, the body force and wall particles."""
    return ["VISCOSITY", "GRAVITY_UNIFORM", "BOX_BND_PARTICLES"]


def params(setup):
    """Parameter-file tags of the tank."""
    geom = tank_geometry(setup.N, setup.hdx, setup.kernel)[2]
    rho, mu = phase_constants(setup_density_ratio(setup))
    return {
        "TimeBegin": 0.0,
        "TimeMax": setup.tmax,
        "TimeBetSnapshot": setup.tmax / 10.0,
        "CourantFac": 0.25,
        "MaxSizeTimestep": MAX_STEP,
        "MinSizeTimestep": 0.0,
        "BoxSize": geom["box_size"],
        "DesNumNgb": 0,
        "BackgroundPressure": P0,
        "PhaseReferenceDensity": list(rho),
        "PhaseSoundSpeed": list(SOUND_SPEED),
        "PhasePolytropicIndex": list(GAMMA),
        "PhaseDynamicViscosity": list(mu),
        "GravityAcceleration_X": 0.0,
        "GravityAcceleration_Y": -GRAVITY,
        "GravityAcceleration_Z": 0.0,
    }


def make_ic(setup):
    """The tank of make()."""
    return make(setup.N, setup.dims, setup.hdx, setup.kernel, setup_density_ratio(setup))


def analyse(outdir, setup):
    """pressure_profile_error (all, liquid, gas) and the largest speed of each phase."""
    return measure(outdir, setup_density_ratio(setup))


# ---------------------------------------------------------------- analysis

def measure(outdir, density_ratio=DENSITY_RATIO):
    """Return pressure_profile_error (per phase too) and the largest speeds of liquid and gas."""
    paths = list_snapshots(outdir)
    if len(paths) < 2:
        raise ValueError(f"{outdir}: need at least 2 snapshots, found {len(paths)}")
    y0 = wall_surfaces(read_snapshot(paths[0]), "hydrostatic")[0]
    last = read_snapshot(paths[-1])
    fluid = last["WallFlag"] == 0
    h = last["Coordinates"][:, 1] - y0
    exact = pressure(h, density_ratio)
    scale = float(pressure(0.0, density_ratio) - pressure(FLUID_HEIGHT, density_ratio))
    err = last["Pressure"] - exact
    speed = np.sqrt((last["Velocities"] ** 2).sum(axis=1))
    free = np.sqrt(GRAVITY * LIQUID_DEPTH)
    out = {"pressure_profile_error": float(np.sqrt((err[fluid] ** 2).mean()) / scale), "time": last["time"],
           "pressure_difference": scale}
    for phase, name in ((0, "liquid"), (1, "gas")):
        sel = fluid & (last["CompositionType"] == phase)
        out[f"pressure_profile_error_{name}"] = float(np.sqrt((err[sel] ** 2).mean()) / scale)
        out[f"max_speed_{name}"] = float(speed[sel].max())
        out[f"max_speed_{name}_rel"] = float(speed[sel].max() / free)
    return out


def main(argv=None):
    """Print the hydrostatic-tank metrics of OUTDIR as JSON."""
    parser = argparse.ArgumentParser(prog="python -m analysis hydrostatic")
    parser.add_argument("outdir", help="run OutputDir holding snapshot_NNN.hdf5")
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    print(json.dumps(measure(args.outdir), indent=2))
    return 0
