"""Walls in an open box (BOX_BND_PARTICLES without BOX_PERIODIC), both methods: the closed tank
under gravity gives the answer of the same tank in a periodic box, the fluid thrown at a wall
stays inside, and its momentum changes by what the walls take, to round-off.

In a periodic box the tank's walls meet their opposite walls' images through the boundary; in an
open box the outer wall layers have nothing beyond them. Only the fluid's neighbours' states
matter to the fluid, and those are a support deep, so the two boxes must agree closely but not to
the bit (the deep wall particles' own kernel sums, 1/V, differ)."""

import numpy as np
import pytest

from benchmarks.runner import make_setup
from benchmarks.scenes import hydrostatic as tank
from ics.gizmo_hdf5 import write_particles
from tests.cbuild import CONFIG_DIR, build_exec, mpirun
from tests.engine_run import BUILD_ROOT, binary, read_sorted, tank_wall_surfaces, wall_momentum_error

CONFIGS = {"sph": "sph2d_walls", "mfm": "mfm2d_walls"}


def tank_binary(method, box):
    """The walls test configuration of `method`, as it is ("periodic") or without BOX_PERIODIC
    ("open": written under the build folder, so that it is not one of the suite's configurations
    whose unit tests are built too)."""
    if box == "periodic":
        return binary(CONFIGS[method])
    config = BUILD_ROOT / f"{CONFIGS[method]}_open" / "Config.sh"
    config.parent.mkdir(parents=True, exist_ok=True)
    lines = (CONFIG_DIR / f"{CONFIGS[method]}.sh").read_text().splitlines()
    text = "".join(line + "\n" for line in lines if line.strip() != "BOX_PERIODIC")
    if not config.exists() or config.read_text() != text:
        config.write_text(text)
    return build_exec(config, config.parent / "mfmsph")


def run_tank(tmp, method, box, tmax, vx0=0.0):
    """The hydrostatic scene's tank (N = 16) in a `box` ("open" or "periodic") to tmax, the fluid
    given the speed vx0 towards the right wall; returns (OutputDir, the IC's particles)."""
    tmp.mkdir(parents=True, exist_ok=True)
    setup = make_setup("hydrostatic", method, N=16, dims=2, run_dir=str(tmp), tmax=tmax)
    p = tank.make_ic(setup)
    p.vel[p.wall == 0, 0] = vx0
    write_particles(tmp / "ic.hdf5", p)
    tags = {k: ",".join(str(x) for x in v) if isinstance(v, list) else v for k, v in tank.params(setup).items()}
    tags.update(InitCondFile=tmp / "ic.hdf5", OutputDir=tmp / "out", TimeLimitCPU=0, CpuTimeBetRestartFile=0)
    (tmp / "params.txt").write_text("".join(f"{k} {v}\n" for k, v in tags.items()))
    proc = mpirun(1, tank_binary(method, box), tmp / "params.txt", timeout=600)
    assert proc.returncode == 0, proc.stderr + proc.stdout
    return tmp / "out", p


@pytest.mark.parametrize("method", ["mfm", "sph"])
def test_open_box_tank_gives_the_periodic_box_answer(tmp_path, method):
    """The resting tank to t = 1: the pressure profile's error against the exact Tait profile and
    both phases' largest speeds within 1 % of the periodic box's (measured apart: the pressure
    error by 0.25 % (MFM) and 0.06 % (SPH) of itself, the speeds by at most 0.1 %; the errors
    MFM 1.2 %, SPH 2.7 %)."""
    m = {box: tank.measure(str(run_tank(tmp_path / box, method, box, 1.0)[0])) for box in ("periodic", "open")}
    for key in ("pressure_profile_error", "max_speed_liquid_rel", "max_speed_gas_rel"):
        a, b = m["periodic"][key], m["open"][key]
        print(f"{method}: {key} periodic {a:.5e}, open {b:.5e} ({b / a - 1:+.2e})")
        assert abs(b / a - 1.0) < 0.01
    assert m["open"]["pressure_profile_error"] < {"mfm": 0.02, "sph": 0.04}[method]


def past_the_walls(snapshot, geom):
    """How far the fluid centre farthest out lies past the tank's wall surfaces
    (tests.engine_run.tank_wall_surfaces), in spacings (negative: every centre is inside)."""
    c = snapshot["Coordinates"][snapshot["WallFlag"] == 0]
    x_lo, x_hi, y_lo, y_hi = tank_wall_surfaces(geom)
    dx, dy = geom["dx"], geom["dy"]
    return float(max((x_lo - c[:, 0]).max() / dx, (c[:, 0] - x_hi).max() / dx,
                     (y_lo - c[:, 1]).max() / dy, (c[:, 1] - y_hi).max() / dy))


@pytest.mark.parametrize("method", ["mfm", "sph"])
def test_fluid_thrown_at_a_wall_of_an_open_box_stays_inside(tmp_path, method):
    """The tank's fluid (liquid under gas) at 0.05 of the sound speed towards the right wall,
    under gravity, to t = 0.1 (the fluid moves 0.05 of the tank's width and comes back): no fluid
    centre passes a wall surface in any snapshot (measured: MFM 0.17, SPH 0.11 spacings inside at
    the closest), the fluid pushes the walls along +x, and its momentum changes by M g t and the
    wall force, to round-off. At 0.2 of the sound speed the gas is squeezed past the surfaces, in
    a periodic box as much as in an open one (docs/walls.md, "Known limits")."""
    out, p = run_tank(tmp_path, method, "open", 0.1, vx0=0.05 * tank.SOUND_SPEED[0])
    worst = max(past_the_walls(read_sorted(path), p.geometry) for path in sorted(out.glob("snapshot_0*.hdf5")))
    print(f"{method}: farthest fluid centre {worst:+.3f} spacings past a wall surface")
    assert worst < 0.0
    cons = np.loadtxt(out / "conservation.txt")
    assert cons[:, 9].max() > 0.0
    steps, err = wall_momentum_error(cons, (0.0, -tank.GRAVITY))
    print(f"{method}: {steps} steps, momentum against g t and the wall force {err:.2e} of sum m|u|")
    assert steps > 20 and err < 1e-12
