"""The stability sweep's wall scene: the hydrostatic tank's axes (density ratio, CourantFac) and
their RunSpecs, the checks leaving wall particles out, the tank's spurious-flow and
pressure-profile checks, and --merge. Hand-made snapshots and the scene's own IC, no engine run
(the --quick sweep's engine runs are test_bench_tradeoff_stability.test_stability_quick's)."""

import json

import numpy as np
import pytest

from analysis.walls import wall_surfaces
from benchmarks import runner, stability, stability_checks, stability_plan, stability_report
from benchmarks.scenes import hydrostatic
from ics.kernels import DEFAULT_KERNEL

TANK_AXES = ("density_ratio_tank", "courant_tank")


# ---------------------------------------------------------------- the plan

def test_tank_axes_give_the_scene_at_each_value(tmp_path):
    """Each tank case is the hydrostatic scene with walls and gravity, at its own density ratio
    (gas rho0 = 1 / ratio, the same kinematic viscosity, the scene's sound speeds) or CourantFac,
    its floor and cap from its own step estimate; the base case is one run on both axes."""
    cases = stability_plan.plan(["mfm", "sph"], TANK_AXES, False, work=str(tmp_path))
    assert [(c.axis, c.value) for c in cases if c.method == "mfm"] == \
        [(a, v) for a in TANK_AXES for v in stability_plan.AXES[a].values]
    assert stability_plan.AXES["density_ratio_tank"].values == (1.0, 10.0, 100.0, 1e3, 1e4)
    assert max(stability_plan.AXES["courant_tank"].values) == 1.0  # the most the engine accepts
    for case in cases:
        spec, knobs = case.setup, case.knobs
        assert spec.scene == "hydrostatic" and spec.method == case.method and spec.N == 32 and spec.dims == 2
        assert knobs[stability_plan.AXES[case.axis].knob] == case.value
        assert {"BOX_BND_PARTICLES", "GRAVITY_UNIFORM", "VISCOSITY"} <= set(runner.run_flags(spec))
        params = runner.run_params(spec)
        ratio = knobs["density_ratio"]
        assert params["PhaseReferenceDensity"] == pytest.approx([1.0, 1.0 / ratio], rel=1e-15)
        assert params["PhaseSoundSpeed"] == list(hydrostatic.SOUND_SPEED) == [10.0, 10.0]
        nu = np.array(params["PhaseDynamicViscosity"]) / np.array(params["PhaseReferenceDensity"])
        assert nu == pytest.approx([0.01, 0.01], rel=1e-12)
        assert params["CourantFac"] == knobs["courant"] and params["TimeMax"] == hydrostatic.DEFAULT_TMAX
        assert params["GravityAcceleration_Y"] == -hydrostatic.GRAVITY
        dt0 = stability_plan.tank_timestep_estimate(knobs)
        assert params["MinSizeTimestep"] == pytest.approx(stability_plan.DT_FLOOR_FACTOR * dt0)
        # acoustic: C 1.5 dx / c on the hexagonal lattice's sqrt(dx dy) = sqrt(2 / sqrt 3) / 32, c = 10 of
        # the gas or 1.6 % (ratio 10) to 3.3 % (ratio 1) more in the liquid compressed at the bottom
        assert dt0 == pytest.approx(knobs["courant"] * 1.5 * (2 / 3**0.5) ** 0.5 / 32 / 10, rel=0.04)
        assert params["TimeLimitCPU"] > stability_plan.WALL_CAP_MIN
    base = [c for c in cases if c.method == "mfm" and c.knobs == stability_plan.TANK_BASE]
    assert {c.axis for c in base} == set(TANK_AXES) and len({stability_plan.run_key(c) for c in base}) == 1
    quick = stability_plan.plan(["sph"], TANK_AXES, True, work=str(tmp_path))
    assert {(c.knobs["N"], c.knobs["tmax"]) for c in quick} == {(16, 1.0)}


def test_tank_base_is_the_scene_unchanged(tmp_path):
    """At the default ratio the sweep's tank writes the scene's own EOS and viscosity tags, so the
    base case is the walls_2d tank (the option changes nothing there)."""
    spec = stability_plan.tank_setup("mfm", dict(stability_plan.TANK_BASE), str(tmp_path / "a"))
    plain = runner.run_params(runner.make_setup("hydrostatic", "mfm", N=32, run_dir=str(tmp_path / "b")))
    for tag in ("PhaseReferenceDensity", "PhaseSoundSpeed", "PhasePolytropicIndex", "PhaseDynamicViscosity",
                "MaxSizeTimestep", "BackgroundPressure"):
        assert runner.run_params(spec)[tag] == plain[tag], tag


def test_tank_ic_follows_its_density_ratio(tmp_path):
    """The IC is the exact Tait column of its own ratio: the gas (gamma 1, rho = rho0 exp(g s / a^2))
    scales with its rho0, the liquid carries the gas's weight, p = p0 at the top."""
    ics = {}
    for ratio in (10.0, 1e3):
        knobs = dict(stability_plan.QUICK_TANK_BASE, density_ratio=ratio)
        ics[ratio] = runner.make_ic(stability_plan.tank_setup("sph", knobs, str(tmp_path / f"r{ratio:g}")))
        top, bottom = hydrostatic.pressure([hydrostatic.FLUID_HEIGHT, 0.0], ratio)
        weight = hydrostatic.GRAVITY * (hydrostatic.LIQUID_DEPTH + (1 - hydrostatic.LIQUID_DEPTH) / ratio)
        assert top == hydrostatic.P0 and bottom - top == pytest.approx(weight, rel=0.01)
    a, b = ics[10.0], ics[1e3]
    gas = (a.wall == 0) & (a.phase == 1)
    assert np.array_equal(a.phase, b.phase) and gas.sum() > 50
    assert b.mass[gas] / a.mass[gas] == pytest.approx(np.full(gas.sum(), 0.01), rel=1e-9)
    liquid = (a.wall == 0) & (a.phase == 0)
    assert np.all(b.mass[liquid] < a.mass[liquid])  # less gas above: less compressed


# ---------------------------------------------------------------- the checks, walls left out

def lattice_snapshots(walled):
    """Two snapshots of a 12 x 12 lattice of two phase slabs with 'wall' particles that would fail
    every pair and volume check if they were fluid: four of phase 1 alone inside phase 0, two of
    them a tenth of a spacing from a fluid particle, their density ten times up in the second snapshot.
    walled: WallFlag 1 on them (else no WallFlag: all fluid)."""
    n, box = 12, 1.0
    dx = box / n
    g = (np.arange(n) + 0.5) * dx
    x, y = np.meshgrid(g, g, indexing="ij")
    pos = np.column_stack([x.ravel(), y.ravel(), np.zeros(n * n)])
    phase = (pos[:, 0] > 0.5).astype(int)
    odd = [3 * n + 3, 3 * n + 8, 2 * n + 2, 4 * n + 6]
    phase[odd] = 1
    pos[odd[2], :2] = pos[odd[2] + 1, :2] + 0.1 * dx
    pos[odd[3], :2] = pos[odd[3] + 1, :2] + 0.1 * dx
    wall = np.zeros(n * n, int)
    wall[odd] = 1
    snaps = []
    for t, rho_wall in ((0.0, 1.0), (1.0, 10.0)):
        rho = np.ones(n * n)
        rho[odd] = rho_wall
        snap = {"Coordinates": pos, "CompositionType": phase, "SmoothingLength": np.full(n * n, 2.5 * dx),
                "Masses": np.full(n * n, dx**2), "Density": rho, "box_size": box, "time": t}
        if walled:
            snap["WallFlag"] = wall
        snaps.append(snap)
    return snaps


def test_pair_and_volume_checks_leave_wall_particles_out():
    """Flagged as walls, the odd particles change nothing (stable); as fluid, the same snapshots
    are interpenetration, clumping and compressibility: the checks see what they judge."""
    ok = {"status": "ok", "failure": None}
    walled = stability_checks.check_snapshots(lattice_snapshots(True), 2)
    assert walled["intruded_max"] == 0 and walled["paired_fraction_max"] == 0.0
    assert walled["volume_change_max"] == pytest.approx(0.0, abs=1e-15)
    assert stability_checks.classify(ok, walled, None) == []
    fluid = stability_checks.check_snapshots(lattice_snapshots(False), 2)
    assert fluid["intruded_max"] >= 2 and fluid["paired_fraction_max"] > stability_checks.PAIRED_FRACTION
    assert stability_checks.classify(ok, fluid, None) == ["interpenetration", "clumping", "compressibility"]


# ---------------------------------------------------------------- the tank's physics check

def tank_snapshots(ratio, N=16):
    """Snapshots at t = 0 and 1 of the scene's tank IC at rest with the exact pressure on the fluid;
    the wall particles get a large speed and a wrong pressure, which the checks must not see."""
    p = hydrostatic.make(N, 2, 1.5, DEFAULT_KERNEL, ratio)
    snap = {"Coordinates": p.pos, "WallFlag": p.wall.astype(int), "CompositionType": p.phase,
            "SmoothingLength": p.H, "Masses": p.mass, "box_size": p.box_size, "time": 0.0}
    y0 = wall_surfaces(snap, "test")[0]
    assert y0 == pytest.approx(p.geometry["y_lo"], abs=1e-12)
    pressure = hydrostatic.pressure(p.pos[:, 1] - y0, ratio)
    rho = np.where(p.phase == 0, hydrostatic.density(0, pressure, ratio), hydrostatic.density(1, pressure, ratio))
    walls = p.wall == 1
    vel = np.zeros((p.n, 3))
    vel[walls, 0] = 5.0 * hydrostatic.SOUND_SPEED[0]
    snap.update(Velocities=vel, Pressure=np.where(walls, 1e3, pressure), Density=rho)
    return [snap, dict(snap, time=1.0)]


def judged(snaps, ratio):
    """classify() of the tank snapshots with both checks, as the sweep judges a tank run."""
    checks = stability_checks.check_snapshots(snaps, len(snaps), 2)
    checks.update(stability_checks.check_tank(snaps, ratio))
    return checks, stability_checks.classify({"status": "ok", "failure": None}, checks, None)


@pytest.mark.parametrize("ratio", [1.0, 1e3])
def test_tank_check_passes_the_exact_state_and_flags_a_failure(ratio):
    """The exact resting tank is stable (walls' speed and pressure unseen); one fluid particle at
    Mach 0.02 is spurious flow, a pressure off by 20 % of the difference a profile error, the same
    state judged against another ratio's profile too, a fluid particle past the right wall's
    surface wall penetration, a NaN speed non-finite with no number."""
    snaps = tank_snapshots(ratio)
    checks, reasons = judged(snaps, ratio)
    assert reasons == [] and checks["spurious_mach_max"] == 0.0 and checks["profile_error_max"] < 1e-12
    assert checks["intruded_threshold"] and checks["intruded_max"] == 0  # two phases, a flat surface
    fast, biased, broken = (dict(snaps[1]) for _ in range(3))
    fluid = np.flatnonzero(snaps[1]["WallFlag"] == 0)
    fast["Velocities"] = snaps[1]["Velocities"].copy()
    fast["Velocities"][fluid[len(fluid) // 2], 1] = 2 * stability_checks.SPURIOUS_MACH * hydrostatic.SOUND_SPEED[0]
    checks, reasons = judged([snaps[0], fast], ratio)
    assert reasons == ["spurious flow"] and checks["spurious_mach_max"] == pytest.approx(0.02)
    assert checks["spurious_time"] == 1.0
    scale = hydrostatic.pressure(0.0, ratio) - hydrostatic.pressure(hydrostatic.FLUID_HEIGHT, ratio)
    biased["Pressure"] = snaps[1]["Pressure"] + 2 * stability_checks.PRESSURE_PROFILE_ERROR * scale
    checks, reasons = judged([snaps[0], biased], ratio)
    assert reasons == ["pressure-profile error"] and checks["profile_error_last"] == pytest.approx(0.2)
    assert judged(snaps, 1e4 if ratio == 1.0 else 1.0)[1] == ["pressure-profile error"]
    out = dict(snaps[1], Coordinates=snaps[1]["Coordinates"].copy())
    right = fluid[np.argmax(snaps[1]["Coordinates"][fluid, 0])]  # the fluid's right-most particle
    geom = hydrostatic.tank_geometry(16, 1.5, DEFAULT_KERNEL)[2]
    surface = geom["x_hi"] - 0.25 * geom["dx"]  # the wall surface of tests.engine_run.tank_wall_surfaces
    assert surface - snaps[1]["Coordinates"][right, 0] == pytest.approx(0.25 * geom["dx"])
    out["Coordinates"][right, 0] = surface - 0.01 * geom["dx"]  # still inside the right wall's surface
    checks, reasons = judged([snaps[0], out], ratio)
    assert checks["escaped_max"] == 0 and "wall penetration" not in reasons
    out["Coordinates"][right, 0] = surface + 0.01 * geom["dx"]  # now past it
    checks, reasons = judged([snaps[0], out], ratio)
    assert checks["escaped_max"] == 1 and checks["escaped_time"] == 1.0 and "wall penetration" in reasons
    broken["Velocities"] = fast["Velocities"].copy()
    broken["Velocities"][fluid[0], 0] = np.nan
    checks, reasons = judged([snaps[0], broken], ratio)
    assert reasons[0] == "non-finite" and checks["nonfinite_time"] == 1.0
    assert checks["spurious_mach_max"] is None and checks["profile_error_last"] is None
    assert set(stability_checks.check_tank([], ratio).values()) == {None}  # no snapshot, no number
    entry = {"outcome": reasons[0], "reasons": reasons, "checks": checks, "failure_text": ""}
    assert stability_report.cell_text(entry) == "**non-finite** in the snapshot at t = 1"


# ---------------------------------------------------------------- --merge

def record_of(quick, command, rows):
    """A stability.json record with rows (method, axis, value, outcome)."""
    runs = [{"method": m, "axis": a, "value": v, "outcome": o, "reasons": [] if o == "stable" else [o],
             "status": "ok", "steps": 10, "cpu_seconds": 1.0, "checks": {}} for m, a, v, o in rows]
    return {"quick": quick, "command": command, "git": "abc1234567890", "machine": {"cpu": "EPYC"},
            "methods": sorted({r[0] for r in rows}), "axes": list(dict.fromkeys(r[1] for r in rows)),
            "criteria": stability_report.criteria(), "runs": runs,
            **{f"{s}_base": b[1 if quick else 0] for s, b in stability_plan.BASES.items()}}


def test_merge_keeps_the_other_axes_rows(tmp_path):
    """--merge replaces the rows of the (method, axis) pairs run now and keeps the rest, naming
    the command they came from; a quick sweep does not merge into a full one."""
    old = record_of(False, "python -m benchmarks stability", [
        ("mfm", "density_ratio", 1.0, "stable"), ("sph", "density_ratio", 1.0, "clumping"),
        ("mfm", "courant_tank", 1.0, "stable")])
    path = tmp_path / "stability.json"
    path.write_text(json.dumps(old))
    new = record_of(False, "python -m benchmarks stability --axes courant_tank --merge", [
        ("mfm", "courant_tank", 1.0, "spurious flow"), ("sph", "courant_tank", 1.0, "stable")])
    out = stability.merged(new, str(path))
    assert [(e["method"], e["axis"], e["outcome"]) for e in out["runs"]] == [
        ("mfm", "density_ratio", "stable"), ("mfm", "courant_tank", "spurious flow"),
        ("sph", "density_ratio", "clumping"), ("sph", "courant_tank", "stable")]
    assert out["axes"] == ["density_ratio", "courant_tank"] and out["methods"] == ["mfm", "sph"]
    assert out["merged_from"] == [{"command": old["command"], "git": old["git"], "machine": old["machine"],
                                   "axes": ["density_ratio"]}]
    text = stability_report.markdown(out)
    assert "Rows of density_ratio from `python -m benchmarks stability`" in text
    assert "## CourantFac (tank)" in text and "hydrostatic tank N = 32" in text
    path.write_text(json.dumps(out))  # merging again keeps one line per earlier command
    assert stability.merged(new, str(path))["merged_from"] == out["merged_from"]
    with pytest.raises(ValueError, match="quick"):
        stability.merged(dict(new, quick=True), str(path))
