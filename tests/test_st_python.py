"""The droplet ICs, analyses, scenes and sweep without running the binary (fast)."""

import argparse
import json

import numpy as np
import pytest

import benchmarks.scenes as scenes
from analysis import damped_fit, interface
from analysis.normal_modes import lamb_period
from analysis.params import read_params
from benchmarks.runner import make_setup
from benchmarks.scenes import oscillating_droplet as osc_scene
from benchmarks.scenes.oscillating_droplet import ic as oscillating_droplet
from benchmarks.scenes.oscillating_droplet.metrics import drop_theory
from benchmarks.scenes.square_droplet import ic as square_droplet
from benchmarks.scenes.square_droplet.metrics import block_means
from ics import kernels, lattice
from ics.kernels import support_radius


@pytest.fixture(autouse=True)
def registered_scenes(monkeypatch):
    """The droplet scenes in the registry, whether or not it lists them yet."""
    missing = tuple(s for s in ("square_droplet", "oscillating_droplet") if s not in scenes.SCENES)
    if missing:
        monkeypatch.setattr(scenes, "SCENES", tuple(scenes.SCENES) + missing)


def periodic_kernel_sum(pos, i, H, box, dims, kernel=7):
    """Brute-force sum_j W(x_i - x_j, H) over a periodic box (self included)."""
    d = pos[:, :dims] - pos[i, :dims]
    d -= box * np.round(d / box)
    r = np.sqrt(np.sum(d**2, axis=1))
    return kernels.NORMALISATION[kernel][dims] / H**dims * np.sum(kernels.shape(kernel, r / H))


def test_square_ic_geometry_and_calibrated_masses():
    """60^2 lattice, 18^2 drop particles (l = 0.6), masses such that m sum W = rho0 exactly."""
    p = square_droplet.make(60, 2, 1.5, 7)
    assert p.n == 3600 and np.sum(p.phase == 0) == 324 and p.box_size == 2.0
    assert np.sum(square_droplet.make(30, 2, 1.5, 7).phase == 0) == 81  # odd l/dx = 9: centred on a row
    H = support_radius(7, 2, 1.5, 2.0 / 60)
    assert np.all(p.H == H)
    for i in (0, 1234):
        assert p.mass[i] * periodic_kernel_sum(p.pos, i, H, 2.0, 2) == pytest.approx(1.0, rel=1e-12)
    plain = square_droplet.make(60, 2, 1.5, 7, calibrate=False)
    assert plain.mass[0] == pytest.approx((2.0 / 60) ** 2, rel=1e-14)
    assert lattice.lattice_kernel_sum(2, 1.5, 7) == pytest.approx(1.0015767, abs=1e-6)


def test_square_ic_3d_cube():
    """A 3D lattice (L = 1.2) puts a cube of edge 0.6 in the middle; R = (3/(4 pi))^(1/3) l."""
    p = square_droplet.make(20, 3, 1.5, 7)
    assert p.n == 8000 and np.sum(p.phase == 0) == 10**3 and p.box_size == 1.2
    q = square_droplet.make(25, 3, 1.5, 7)  # l/dx = 12.5 rounds to 12, edges between rows
    assert np.sum(q.phase == 0) == 12**3
    assert square_droplet.laplace_jump(1.0, 3) == pytest.approx(2.0 / ((3 / (4 * np.pi)) ** (1 / 3) * 0.6))


def test_oscillating_ic():
    """Velocity (19)-(20) inside the drop only, drop at its Laplace density, impedance-matched B."""
    p = oscillating_droplet.make(60, 2, 1.5, 7, sigma=2.0)
    rel = p.pos[:, :2] - 0.5
    r = np.hypot(rel[:, 0], rel[:, 1])
    drop = p.phase == 0
    assert np.array_equal(drop, r < 0.2)
    assert not p.vel[~drop].any()
    k = np.argmin(np.where(drop, np.abs(r - 0.05), np.inf))
    x, y = rel[k]
    ux = (x / 0.05) * (1 - y**2 / (0.05 * r[k])) * np.exp(-r[k] / 0.05)
    assert p.vel[k, 0] == pytest.approx(ux, rel=1e-12)
    B = [rho * a**2 / g for rho, a, g in zip(oscillating_droplet.DENSITY, oscillating_droplet.SOUND_SPEED,
                                             oscillating_droplet.POLYTROPIC_INDEX)]
    assert B[0] == pytest.approx(B[1], rel=3e-3)
    rho_d = oscillating_droplet.tait_density(100.0 + 2.0 / 0.2, 0)
    assert B[0] * ((rho_d / 1.0) ** 7 - 1.0) == pytest.approx(10.0, rel=1e-12)
    omega = lattice.lattice_kernel_sum(2, 1.5, 7)
    assert p.mass[drop][0] * omega == pytest.approx(rho_d * (1.0 / 60) ** 2, rel=1e-12)
    assert p.mass[~drop][0] * omega == pytest.approx(0.001 * (1.0 / 60) ** 2, rel=1e-12)


def test_lamb_periods():
    """Lamb's 2D n = 2 period with both densities, its rho_o -> 0 limit (paper eq. 21), and 3D."""
    assert lamb_period(1.0, 0.2, 1.0, 0.0, 2) == pytest.approx(0.22943, abs=1e-5)
    assert lamb_period(1.0, 0.2, 1.0, 0.001, 2) == pytest.approx(
        2 * np.pi * np.sqrt(1.001 * 0.008 / 6), rel=1e-12)
    assert lamb_period(1.0, 0.2, 1.0, 0.001, 3) == pytest.approx(
        2 * np.pi * np.sqrt((3 * 1.0 + 2 * 0.001) * 0.008 / 24), rel=1e-12)


def test_viscous_damping_rate_is_the_dissipation_of_the_mode():
    """2D: the decay rate 2 n (n-1) nu / R^2 equals <dissipation> / (2 energy) of the mode's
    irrotational flow phi = r^n cos(n theta), both integrated by brute force over the disc;
    3D n = 2 is Lamb's 5 nu / R^2."""
    from analysis.normal_modes import free_drop_damping

    R, nu, n = 0.2, 0.05, 2
    r = np.linspace(0.0, R, 801)[1:]
    th = np.linspace(0.0, 2 * np.pi, 721)[:-1]
    rr, tt = np.meshgrid(r, th, indexing="ij")
    x, y = rr * np.cos(tt), rr * np.sin(tt)
    # phi = Re (x + i y)^n: for n = 2, phi = x^2 - y^2; strain e = Hessian of phi, velocity grad phi
    exx, eyy, exy = 2.0 * np.ones_like(x), -2.0 * np.ones_like(x), np.zeros_like(x)
    u2 = (2 * x) ** 2 + (2 * y) ** 2
    dA = rr * (r[1] - r[0]) * (th[1] - th[0])
    dissipation = np.sum(2.0 * nu * (exx**2 + eyy**2 + 2 * exy**2) * dA)  # per unit density
    energy = np.sum(0.5 * u2 * dA)  # kinetic energy at maximum speed = the mode's energy
    lam_numeric = 0.5 * dissipation / (2.0 * energy)  # the cycle averages half the peak dissipation
    assert free_drop_damping(n, 2, R, nu) == pytest.approx(lam_numeric, rel=5e-3)
    assert free_drop_damping(n, 2, R, nu) == pytest.approx(4 * nu / R**2, rel=1e-12)
    assert free_drop_damping(n, 3, R, nu) == pytest.approx(5 * nu / R**2, rel=1e-12)


def test_damped_fit_recovers_a_known_signal():
    """A damped cosine with drift and 1 % noise: period and damping back to 0.2 % and 3 %."""
    rng = np.random.default_rng(3)
    t = np.linspace(0, 0.6, 120)
    s = 1e-4 + 2e-4 * t + 3e-3 * np.exp(-3.5 * t) * np.cos(2 * np.pi * t / 0.23 - 0.4)
    s += 3e-5 * rng.standard_normal(t.size)
    fit = damped_fit.fit_damped_oscillation(t, s, 0.25)
    assert fit["period"] == pytest.approx(0.23, rel=2e-3)
    assert fit["damping"] == pytest.approx(3.5, rel=3e-2)


def test_fit_windows_agree_on_a_single_mode_and_the_cli_reads_metrics(tmp_path, capsys):
    """A pure damped cosine: every window, short or late, gives its period to 1e-6 and its
    damping to 1e-4; the windows subcommand prints the same rows from a metrics.json."""
    T = 0.07
    t = np.linspace(0, 5 * T, 201)
    s = 2e-5 + 1e-4 * t + 9e-4 * np.exp(-5.0 * t) * np.cos(2 * np.pi * t / (1.02 * T) + 0.3)
    rows = damped_fit.fit_windows(t, s, T, [(0.25, 2.5), (0.25, 5), (1, 5), (2.5, 5)])
    for r in rows:
        assert r["period_rel_error"] == pytest.approx(0.02, abs=1e-6)
        assert r["damping"] == pytest.approx(5.0, rel=1e-4)
        assert r["residual"] < 1e-6
    assert [r["samples"] for r in rows] == [91, 191, 161, 101]
    metrics = tmp_path / "metrics.json"
    metrics.write_text(json.dumps({"times": t.tolist(), "axes_signal": s.tolist(), "period_theory": T}))
    assert osc_scene.main(["windows", str(metrics), "--windows", "0.25-2.5,2.5-5"]) == 0
    out = capsys.readouterr().out
    assert "| 0.25–2.5 | +2.00 % | 5.00 |" in out and "| 2.5–5 | +2.00 % | 5.00 |" in out
    with pytest.raises(SystemExit, match="'1-x' is not START-END"):
        osc_scene.main(["windows", str(metrics), "--windows", "1-x"])
    with pytest.raises(SystemExit, match="window 4.9-5 .* holds 5 samples"):
        osc_scene.main(["windows", str(metrics), "--windows", "4.9-5"])


def synthetic_drop_snapshot(p_in, p_out, N=60):
    """A square-drop lattice as a snapshot dict with pressure p_in inside r < R, p_out outside."""
    p = square_droplet.make(N, 2, 1.5, 7)
    rel = p.pos[:, :2] - 1.0
    r = np.hypot(rel[:, 0], rel[:, 1])
    return {"Coordinates": p.pos, "Velocities": p.vel, "Masses": p.mass, "CompositionType": p.phase,
            "Density": np.ones(p.n), "SmoothingLength": p.H, "ParticleIDs": np.arange(1, p.n + 1),
            "Pressure": np.where(r < 0.3385, p_in, p_out), "box_size": 2.0, "time": 0.0}


def test_pressure_jump_and_radius_spread():
    """The jump between the two regions away from the interface; a square's spread ~0.1."""
    snap = synthetic_drop_snapshot(103.0, 100.0)
    jump, n_in, n_out, margin = interface.pressure_jump(snap, 2, 0.3385)
    assert jump == pytest.approx(3.0) and n_in > 50 and margin == 1.5
    assert 0.08 < interface.radius_spread(snap, 2) < 0.12
    assert interface.equal_area_radius_of(snap, 2) == pytest.approx(0.6 / np.sqrt(np.pi), rel=1e-12)


def test_block_means_do_not_move_with_round_off_in_the_snapshot_times():
    """Snapshot k at t = 0.4 + 0.01 k, blocks of 0.2 from 0.4: block b holds k = 20 b ... 20 b + 19
    (brute force over the integer k); the means are the same when every time is off by +-1e-13, as
    a run's output times are, and the last snapshot, alone in its block, counts in none."""
    k = np.arange(261)  # t = 0.4 ... 3.0
    values = np.sin(0.37 * k) + 0.01 * k
    exact = [values[k // 20 == b].mean() for b in range(13)]
    t = 0.4 + 0.01 * k
    for shift in (0.0, 1e-13, -1e-13):
        wobble = shift * np.where(k % 2 == 0, 1.0, -1.0)
        means = block_means(t + wobble, values, 0.4, 0.2)
        assert np.allclose(means, exact, rtol=0.0, atol=1e-14), shift
    assert len(block_means(t[:-1], values[:-1], 0.4, 0.2)) == 13  # t = 3.0 made no block of its own


def test_scene_parameters():
    """SurfaceTensionCoeff and SURFACE_TENSION appear only with surface tension on."""
    from benchmarks.scenes import oscillating_droplet as osc
    from benchmarks.scenes import square_droplet as sq

    base = make_setup("square_droplet", "sph", N=40, run_dir="/tmp/unused")
    on = base.replace(options={"sigma": 2.0})
    off = base.replace(surface_tension=False)
    assert sq.params(on)["SurfaceTensionCoeff"] == 2.0 and "SURFACE_TENSION" in sq.flags(on)
    assert "SurfaceTensionCoeff" not in sq.params(off) and "SURFACE_TENSION" not in sq.flags(off)
    assert sq.params(base)["SurfaceTensionCoeff"] == 1.0
    assert sq.params(on)["PhaseReferenceDensity"] == [1.0, 1.0]
    obase = make_setup("oscillating_droplet", "mfm", N=40, run_dir="/tmp/unused")
    o = obase.replace(options={"sigma": 4.0})
    assert osc.params(o)["TimeBetSnapshot"] == pytest.approx(osc.theory_period(4.0, 2) / 40)
    assert osc.params(o)["PhaseSoundSpeed"] == [30.0, 359.0]
    assert obase.tmax == pytest.approx(2.5 * lamb_period(1.0, 0.2, 1.0, 0.001, 2))


def osc_flags(setup):
    """The Config.sh flags of a setup."""
    from benchmarks.runner import run_flags

    return run_flags(setup)


def test_sweep_plan():
    """The sweep runs every (method, sigma), each to 2.5 Lamb periods of its sigma."""
    from benchmarks import sweep

    parser = argparse.ArgumentParser()
    sub = parser.add_subparsers(dest="command")
    sweep.add_parser(sub)
    args = parser.parse_args(["sweep", "oscillating_droplet", "--method", "mfm,sph", "--sigma", "1,4",
                              "--N", "40", "--out", "/tmp/st_sweep_plan"])
    out, setups = sweep.plan(args)
    assert out == "/tmp/st_sweep_plan"
    assert [(s.method, s.sigma) for s in setups] == [("mfm", 1.0), ("mfm", 4.0), ("sph", 1.0), ("sph", 4.0)]
    assert setups[1].tmax == pytest.approx(2.5 * lamb_period(4.0, 0.2, 1.0, 0.001, 2))
    assert len({s.run_dir for s in setups}) == 4
    assert "SPH_TRANSPORT_VELOCITY" not in osc_flags(setups[0])  # an SPH option only
    args = parser.parse_args(["sweep", "square_droplet", "--method", "sph", "--no-surface-tension"])
    out, setups = sweep.plan(args)
    assert out.endswith("sweep_square_droplet_2d_N60_nost") and not setups[0].surface_tension
    assert setups[0].hdx == 1.5
    args = parser.parse_args(["sweep", "oscillating_droplet", "--method", "sph", "--sigma", "1", "--hdx", "3"])
    out, setups = sweep.plan(args)
    assert out.endswith("sweep_oscillating_droplet_2d_N120_hdx3") and setups[0].hdx == 3.0
    assert "SPH_TRANSPORT_VELOCITY" in osc_flags(setups[0])


def test_density_ratio_constants_and_params():
    """--density-ratio R: outer density rho_d / R, the drop's stiffness B for the outer fluid
    unless a sound speed is given, the viscosity ratio 100 kept unless given; the params and the
    IC carry them, and the drop's measured radius and density are the lattice's and its Laplace
    pressure's."""
    from benchmarks.scenes import oscillating_droplet as osc

    c = oscillating_droplet.constants_for_ratio(10.0)
    assert c.density == (1.0, 0.1)
    assert c.stiffness(1) == pytest.approx(c.stiffness(0), rel=1e-12)
    assert c.viscosity[0] / c.viscosity[1] == pytest.approx(100.0, rel=1e-12)
    c2 = oscillating_droplet.constants_for_ratio(100.0, outer_sound_speed=50.0, viscosity_ratio=10.0)
    assert c2.sound_speed[1] == 50.0 and c2.viscosity[1] == pytest.approx(0.005)
    with pytest.raises(ValueError, match="density ratio"):
        oscillating_droplet.constants_for_ratio(0.0)
    base = make_setup("oscillating_droplet", "sph", N=40, run_dir="/tmp/unused")
    s = base.replace(options={"sigma": 10.0, "density_ratio": 10.0})
    tags = osc.params(s)
    assert tags["PhaseReferenceDensity"] == [1.0, 0.1]
    assert tags["PhaseSoundSpeed"][1] == pytest.approx(np.sqrt(128.5714285714 / 0.1), rel=1e-9)
    assert tags["PhaseDynamicViscosity"] == [0.05, 0.0005]
    p = osc.make_ic(s)
    rho = oscillating_droplet.initial_densities(10.0, 2, c)
    omega = lattice.lattice_kernel_sum(2, 1.5, 7)
    assert p.mass[p.phase == 1][0] * omega == pytest.approx(0.1 * (1.0 / 40) ** 2, rel=1e-12)
    radius, rho_d = oscillating_droplet.drop_measures(p, rho)
    assert radius == pytest.approx(oscillating_droplet.area_radius(40, 2), rel=1e-12)
    assert c.stiffness(0) * (rho_d**7 - 1.0) == pytest.approx(10.0 / 0.2, rel=1e-9)
    # the transport velocity only where it is stable; the paper's constants keep it
    assert "SPH_TRANSPORT_VELOCITY" not in osc.flags(s)
    assert "SPH_TRANSPORT_VELOCITY" in osc.flags(base.replace(options={"sigma": 10.0}))
    assert osc.default_tmax({"sigma": 10.0, "density_ratio": 10.0}, 2) == pytest.approx(
        2.5 * lamb_period(10.0, 0.2, 1.0, 0.1, 2))


def test_drop_theory_from_params(tmp_path):
    """drop_theory reads params.txt's constants: at the paper's, with the drop at its Laplace
    density, the exact period is longer than Lamb's nominal one (density 1.048 > 1: +2.4 %;
    compressibility ~+1 %), and the damping is below the free drop's 4 nu / R^2."""
    from benchmarks.params import write_params
    from benchmarks.scenes import oscillating_droplet as osc

    base = make_setup("oscillating_droplet", "mfm", N=40, run_dir=str(tmp_path))
    s = base.replace(options={"sigma": 10.0})
    write_params(tmp_path / "params.txt", osc.params(s))
    params = read_params(tmp_path / "params.txt")
    th = drop_theory(params, 10.0, 2, 0.2, oscillating_droplet.tait_density(150.0, 0))
    assert th["period_lamb"] == pytest.approx(lamb_period(10.0, 0.2, 1.0, 0.001, 2), rel=1e-12)
    assert 1.03 < th["period_theory"] / th["period_lamb"] < 1.05
    assert 0.8 * 5.0 < th["damping_theory"] < 5.0
    assert osc.theory(s)["theory_radius"] == pytest.approx(oscillating_droplet.area_radius(40, 2), rel=1e-12)


def test_blown_up_run_is_marked_unstable_everywhere(tmp_path):
    """A synthetic drop run whose kinetic energy grows 50-fold after its first quarter: the
    shared classifier (analysis.blowup, the stability benchmark's) calls it unstable, the sweep's
    table shows it as unstable without a period, and the figure leaves it out of the curves."""
    from analysis import blowup
    from benchmarks.scenes.oscillating_droplet import figures as droplet_figures
    from benchmarks import stability_checks, sweep_report

    assert stability_checks.kinetic_energy_growth is blowup.kinetic_energy_growth  # one classifier
    t = np.linspace(0.0, 0.2, 200)
    calm = 1e-3 * (1.0 + 0.5 * np.cos(80 * t)) * np.exp(-5 * t)
    blown = calm + 7.2 * (t / 0.2) ** 6
    assert blowup.energy_verdict(t, calm) == {"ke_growth": pytest.approx(blowup.kinetic_energy_growth(
        t, calm, "first quarter")), "unstable": False, "instability": None}
    verdict = blowup.energy_verdict(t, blown)
    assert verdict["unstable"] and verdict["instability"] == "kinetic-energy growth" and verdict["ke_growth"] > 50
    assert blowup.energy_verdict(t, np.where(t > 0.1, np.nan, calm))["unstable"]
    out = tmp_path / "output"
    out.mkdir()
    header = "# time dt mass momentum_x momentum_y momentum_z sum_m_abs_u kinetic_energy"
    rows = np.column_stack([t, np.full_like(t, 1e-3), np.ones_like(t), *[np.zeros_like(t)] * 4, blown])
    np.savetxt(out / "conservation.txt", rows, header=header[2:])
    assert blowup.run_verdict(str(out))["unstable"] is True
    assert blowup.run_verdict(str(tmp_path))["unstable"] is None  # nothing to judge by
    entries = [{"method": "sph", "sigma": 10.0, "density_ratio": 10.0, "period": 0.5, "period_theory": 0.08,
                "period_rel_error": 5.2, "unstable": True, "ke_growth": verdict["ke_growth"], "error": None},
               {"method": "mfm", "sigma": 10.0, "density_ratio": 10.0, "period": 0.081, "period_theory": 0.08,
                "period_rel_error": 0.0125, "unstable": False, "error": None}]
    table = sweep_report.table("oscillating_droplet", entries)
    sph_row = table.splitlines()[2]
    assert "**unstable** (KE x" in sph_row and "0.5" not in sph_row and "5.2" not in sph_row
    assert "0.081" in table.splitlines()[3]
    results, unstable = droplet_figures.sweep_fig2_inputs(entries)
    assert results == {"MFM": [(10.0, 0.081, 0.08)]} and unstable == {"SPH": [10.0]}


def test_shape_start_and_density_ratio_sweep_plan():
    """shape_amplitude eps: the drop at rest with r < R (1 + eps cos 2 phi): its area is
    pi R^2 (1 + eps^2 / 2) to the lattice's resolution and its semi-axis signal eps R to first
    order (to the staircase); the density-ratio sweep names its runs and folder by ratio and shape."""
    from benchmarks import sweep

    eps = 0.05
    p = oscillating_droplet.make(120, 2, 1.5, 7, sigma=10.0, shape_amplitude=eps)
    assert not p.vel.any()
    radius, _ = oscillating_droplet.drop_measures(p, oscillating_droplet.initial_densities(10.0, 2))
    assert radius == pytest.approx(0.2 * np.sqrt(1 + eps**2 / 2), rel=3e-3)
    d = p.phase == 0
    x, y = p.pos[d, 0] - 0.5, p.pos[d, 1] - 0.5
    # (a - b) / 2 of an ellipse a, b = R (1 +- eps): eps R; the staircase at 1.2 spacings of amplitude: -8 %
    assert np.sqrt(np.mean(x**2)) - np.sqrt(np.mean(y**2)) == pytest.approx(eps * 0.2, rel=0.15)
    with pytest.raises(ValueError, match="shape_amplitude"):
        oscillating_droplet.make(40, 2, 1.5, 7, shape_amplitude=0.7)
    parser = argparse.ArgumentParser()
    sub = parser.add_subparsers(dest="command")
    sweep.add_parser(sub)
    args = parser.parse_args(["sweep", "oscillating_droplet", "--method", "mfm,sph", "--sigma", "10", "--N", "80",
                              "--density-ratio", "1,1000", "--shape-amplitude", "0.05"])
    out, setups = sweep.plan(args)
    assert out.endswith("sweep_density_ratio_2d_N80_shape0.05")
    assert [s.slug for s in setups] == ["mfm_sigma10_ratio1_shape0.05", "mfm_sigma10_ratio1000_shape0.05",
                                        "sph_sigma10_ratio1_shape0.05", "sph_sigma10_ratio1000_shape0.05"]
    assert setups[0].tmax == pytest.approx(2.5 * lamb_period(10.0, 0.2, 1.0, 1.0, 2))
    assert "SPH_TRANSPORT_VELOCITY" not in osc_flags(setups[2]) and "SPH_TRANSPORT_VELOCITY" in osc_flags(setups[3])
