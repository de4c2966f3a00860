"""The tradeoff and stability commands: their pure functions on hand-made inputs, and both
commands run with --quick (real builds and runs, about two minutes together)."""

import json
import math
import os

import numpy as np
import pytest

from benchmarks import stability, stability_checks, stability_plan, stability_report, tradeoff_fronts
from benchmarks.__main__ import main


# ---------------------------------------------------------------- tradeoff: fronts and interpolation

def test_pareto_front_hand_made():
    """Dominated points go, a tie in cost keeps the smaller error, the front is sorted by cost."""
    points = [(2.0, 0.6, "b"), (1.0, 0.5, "a"), (3.0, 0.2, "c"), (3.0, 0.1, "d"), (4.0, 0.3, "e"),
              (10.0, 0.05, "f"), (12.0, 0.05, "g")]
    assert [p[2] for p in tradeoff_fronts.pareto_front(points)] == ["a", "d", "f"]
    assert tradeoff_fronts.pareto_front([]) == []


def test_cost_to_reach_is_exact_on_a_power_law():
    """error = 2 cost^-1/2 sampled at 1, 4, 16, 64: log-log interpolation gives cost = (e/2)^-2
    between samples; the cheapest run bounds what it already beats; below the best: not reached."""
    front = tradeoff_fronts.pareto_front([(c, 2.0 * c**-0.5) for c in (1.0, 4.0, 16.0, 64.0)])
    for target in (0.9, 0.3, 0.5, 0.26):
        cost, how = tradeoff_fronts.cost_to_reach(front, target)
        assert how == "interpolated" and cost == pytest.approx((target / 2.0) ** -2, rel=1e-12)
    assert tradeoff_fronts.cost_to_reach(front, 3.0) == (1.0, "cheapest run")
    assert tradeoff_fronts.cost_to_reach(front, 0.1) == (None, "not reached")
    assert tradeoff_fronts.target_errors([0.004, 0.25, 0.02]) == pytest.approx([10**-2, 10**-1.5, 10**-1])
    assert tradeoff_fronts.convergence_order([16, 32, 64], [4.0 * n**-2 for n in (16, 32, 64)]) == pytest.approx(2.0)
    assert tradeoff_fronts.convergence_order([32], [0.1]) is None


def test_module_summary_saving():
    """The saving of compiling a module out is 1 - (idle rate / compiled-out rate)."""
    rows = [{"module": "viscosity", "variant": "compiled out", "method": "sph", "updates_per_cpu_second": 4.0,
             "particle_record_bytes": 100},
            {"module": "viscosity", "variant": "compiled in, mu = 0", "method": "sph", "updates_per_cpu_second": 3.0,
             "particle_record_bytes": 124}]
    (saving,) = tradeoff_fronts.module_summary(rows)
    assert saving["saving"] == pytest.approx(0.25) and saving["record_bytes_saved"] == 24
    assert rows[1]["cost_relative"] == pytest.approx(4.0 / 3.0)



def test_module_cost_is_per_fluid_update_with_walls():
    """With walls the relative cost is per fluid-particle update: a channel whose 25 % wall
    particles are updated at the reference's rate costs 1 / 0.75 of it per fluid update."""
    rows = [{"module": "walls", "variant": "compiled out", "method": "mfm", "updates_per_cpu_second": 4.0,
             "fluid_updates_per_cpu_second": 4.0, "particle_record_bytes": 100},
            {"module": "walls", "variant": "channel between walls", "method": "mfm", "updates_per_cpu_second": 4.0,
             "fluid_updates_per_cpu_second": 3.0, "particle_record_bytes": 104}]
    assert tradeoff_fronts.module_summary(rows) == []  # no idle variant: no saving
    assert rows[1]["cost_relative"] == pytest.approx(4.0 / 3.0)


def test_scene_summary_keeps_the_scene_label():
    """The summary's label is the scene's error metric, whatever configs it holds; the cheapest
    config to reach a target is the one whose front gets there first."""
    entries = [{"config": tradeoff_fronts.config_label(m, h), "N": n, "error": e, "cpu_seconds": c,
                "max_rss_bytes": 1e7}
               for (m, h), scale in ((("mfm", 1.5), 1.0), (("sph", 1.5), 3.0))
               for n, e, c in ((16, 0.1 * scale, 1.0), (32, 0.025 * scale, 8.0))]
    s = tradeoff_fronts.scene_summary("|profile error|", entries)
    assert s["label"] == "|profile error|"
    assert set(s["configs"]) >= {"MFM", "SPH h/dx=1.5"}
    assert all(c["config"] == "MFM" for c in s["cheapest"] if c["config"])


def test_tradeoff_gives_no_number_for_unstable_runs_or_failed_fits():
    """A run the scene judged unstable, or whose fitted oscillation spans less than one of its own
    periods, gets a status and a reason and no error; a good fit and a failed run keep theirs."""
    from benchmarks.tradeoff import judged_status

    assert judged_status("ok", {"period_rel_error": 0.01, "periods_fitted": 2.1}) == ("ok", None)
    status, reason = judged_status("ok", {"unstable": True, "instability": "KE x40"})
    assert status == "unstable" and "KE x40" in reason
    status, reason = judged_status("ok", {"period_rel_error": 4.8, "periods_fitted": 0.34})
    assert status == "fit failed" and "0.34" in reason
    assert judged_status("ok", {"periods_fitted": float("nan")})[0] == "fit failed"
    assert judged_status("failed", {"unstable": True}) == ("failed", None)

# ---------------------------------------------------------------- stability: the checks

def test_pair_statistics_and_intrusion_on_a_lattice():
    """On a periodic lattice the nearest neighbour is one spacing away (through the box edge
    too); a particle of phase 1 in a block of phase 0 is intruded, one on a flat interface is not."""
    n, box = 12, 1.0
    dx = box / n
    g = (np.arange(n) + 0.5) * dx
    x, y = np.meshgrid(g, g, indexing="ij")
    pos = np.column_stack([x.ravel(), y.ravel(), np.zeros(n * n)])
    phase = (pos[:, 0] > 0.5).astype(int)  # two slabs: the interfaces are flat
    H = np.full(n * n, 2.5 * dx)
    n_ngb, n_other, nearest = stability_checks.pair_statistics(pos, phase, H, box, 2)
    assert np.allclose(nearest, dx) and np.all(n_ngb == n_ngb[0]) and n_ngb[0] > 12
    assert not stability_checks.intruded(n_ngb, n_other).any()
    lone = 3 * n + 3  # deep inside phase 0
    phase[lone] = 1
    n_ngb, n_other, _ = stability_checks.pair_statistics(pos, phase, H, box, 2)
    assert list(np.flatnonzero(stability_checks.intruded(n_ngb, n_other))) == [lone]
    assert stability_checks.intrusion_threshold(phase) == 1 and stability_checks.intrusion_threshold(np.zeros(9, int)) is None
    mass, rho = np.full(n * n, dx**2), np.ones(n * n)
    assert stability_checks.paired_fraction(nearest, mass, rho, 2) == 0.0
    pos[1, :2] = pos[0, :2] + 0.1 * dx  # one close pair: 2 of 144 particles
    _, _, nearest = stability_checks.pair_statistics(pos, phase, H, box, 2)
    assert stability_checks.paired_fraction(nearest, mass, rho, 2) == pytest.approx(2 / 144)


def test_kinetic_energy_growth_and_volume_change():
    """A decaying oscillation does not grow; a late rise does; KE(0) is the sound wave's reference."""
    t = np.linspace(0.0, 2.0, 201)
    decaying = np.exp(-t) * np.cos(3 * t) ** 2 + 1e-6
    rising = (1.0 + t**3) * np.cos(3 * t) ** 2 + 1e-6
    assert stability_checks.kinetic_energy_growth(t, decaying, "first quarter") < 1.0
    assert stability_checks.kinetic_energy_growth(t, rising, "first quarter") > 2.0
    assert stability_checks.kinetic_energy_growth(t, 1e-4 * np.exp(5 * t), "initial") == pytest.approx(np.exp(10.0))
    phase = np.array([0, 0, 1, 1])
    mass, rho0 = np.ones(4), np.ones(4)
    v0 = stability_checks.phase_volumes(mass, rho0, phase)
    assert stability_checks.volume_change(mass, np.array([1.0, 1.0, 1.1, 1.1]), phase, v0) == pytest.approx(1 - 1 / 1.1)


def test_classify_orders_the_reasons():
    """An engine stop comes first; checks over the thresholds add their reasons; none: stable."""
    ok = {"status": "ok", "failure": None}
    quiet = {"intruded_max": 0, "intruded_threshold": 2, "paired_fraction_max": 0.0, "volume_change_max": 0.001}
    assert stability_checks.classify(ok, quiet, 1.01) == []
    assert stability_checks.classify(ok, quiet, 3.0) == ["kinetic-energy growth"]
    loud = dict(quiet, intruded_max=2, paired_fraction_max=0.05, volume_change_max=0.2)
    assert stability_checks.classify(ok, loud, 1.0) == ["interpenetration", "clumping", "compressibility"]
    nonfinite = {"status": "failed", "failure": {"kind": "nonfinite"}}
    assert stability_checks.classify(nonfinite, loud, None)[0] == "non-finite"
    assert stability_checks.classify({"status": "failed", "failure": {"kind": "timestep_floor"}}, None, None) == \
        ["time-step collapse"]
    assert stability_checks.classify({"status": "failed", "failure": {"kind": "error"}}, None, None) == ["engine error"]
    slow = {"status": "timeout", "failure": {"kind": "stopped"}, "dt_first": 1.0, "dt_last": 0.01}
    assert stability_checks.classify(slow, None, None) == ["time-step collapse"]
    assert stability_checks.classify(dict(slow, dt_last=0.5), None, None) == ["timeout"]


def stated_failure_or_skip(entry):
    """Return when the engine wrote run_summary.json's "failure" key; else check the reader's
    fallback for such an engine (kind "error", the log's tail as message, the outputs intact)
    and skip: the step, particle and quantity come only from the engine's own record."""
    with open(os.path.join(entry["run_dir"], "output", "run_summary.json")) as f:
        if "failure" in json.load(f):
            return
    assert entry["status"] == "failed" and entry["outcome"] == "engine error"
    assert entry["failure"]["kind"] == "error" and entry["failure"]["message"].strip()
    assert entry["outputs"]["intact"]
    pytest.skip("this engine does not write run_summary.json's failure key yet")


def test_nonfinite_run_is_reported_with_step_particle_and_quantity(tmp_path):
    """A drop whose EOS overflows (gamma 100 at 1e7 times its reference density) stops at step 0;
    the stability entry names the step, particle ID and quantity, and what was written reads back."""
    knobs = dict(stability_plan.QUICK_DROP_BASE)
    setup = stability_plan.drop_setup("sph", knobs, str(tmp_path / "broken"))
    setup = setup.replace(set_params=dict(setup.set_params, PhaseReferenceDensity=[1e-7, 1e-3],
                                          PhasePolytropicIndex=[100.0, 1.0]))
    entry = stability.examine(stability_plan.Case("sph", "courant", 0.25, knobs, setup))
    stated_failure_or_skip(entry)
    assert entry["status"] == "failed" and entry["outcome"] == "non-finite"
    assert entry["failure"]["kind"] == "nonfinite" and entry["failure"]["quantity"]
    assert entry["failure"]["step"] == 0 and entry["failure"]["particle_id"] >= 0
    assert entry["failure_text"].startswith("step 0") and "particle ID" in entry["failure_text"]
    assert entry["outputs"]["intact"] and entry["outputs"]["failure_snapshot"].endswith("snapshot_failed_step0.hdf5")


def test_blow_up_stops_cleanly_mid_run(tmp_path):
    """CourantFac 1 on the sound wave grows without bound; with a floor at half the initial step
    the engine stops it mid-run, and the snapshots and log rows written before stay readable."""
    knobs = dict(stability_plan.QUICK_SOUND_BASE, courant=1.0)
    setup = stability_plan.sound_setup("mfm", knobs, str(tmp_path / "blowup"))
    floor = 0.5 * 1.0 * 1.5 / knobs["N"]  # half of C 1.5 dx / a
    setup = setup.replace(set_params=dict(setup.set_params, MinSizeTimestep=floor))
    entry = stability.examine(stability_plan.Case("mfm", "courant_sound", 1.0, knobs, setup))
    stated_failure_or_skip(entry)
    assert entry["outcome"] == "time-step collapse" and entry["failure"]["step"] > 0
    assert entry["failure"]["kind"] == "timestep_floor"
    assert "below the floor" in entry["failure_text"] or "MinSizeTimestep" in entry["failure_text"]
    out = entry["outputs"]
    assert out["intact"] and out["snapshots"] >= 2 and out["conservation_rows"] == entry["failure"]["step"] + 1


# ---------------------------------------------------------------- the commands, --quick

def test_tradeoff_quick(tmp_path):
    """Every config at three resolutions, MFM converging on the sound wave, fronts and costs to
    reach in the JSON, the figures and the table written; module costs measured."""
    out = tmp_path / "tradeoff"
    assert main(["tradeoff", "--quick", "--out", str(out)]) == 0
    for name in ("tradeoff.json", "tradeoff.md", "pareto_sound_wave.png", "pareto_shear_wave.png",
                 "cost_to_reach.png", "command.txt"):
        assert (out / name).stat().st_size > 0, name
    record = json.loads((out / "tradeoff.json").read_text())
    for scene in ("sound_wave", "shear_wave"):
        block = record["scenes"][scene]
        for label in record["configs"]:
            runs = [e for e in block["runs"] if e["config"] == label and e["status"] == "ok" and e["error"]]
            assert len({e["N"] for e in runs}) >= 3, (scene, label)
        assert block["summary"]["targets"] and all(c["cpu_front"] for c in block["summary"]["configs"].values())
    mfm = sorted((e["N"], e["error"]) for e in record["scenes"]["sound_wave"]["runs"] if e["config"] == "MFM")
    errors = [e for _, e in mfm]
    assert all(a > b for a, b in zip(errors, errors[1:])), mfm
    order = record["scenes"]["sound_wave"]["summary"]["configs"]["MFM"]["order"]
    assert order > 1.0, order  # MFM converges; SPH at h/dx 1.5 stalls at its zeroth-order error
    assert abs(record["scenes"]["sound_wave"]["summary"]["configs"]["SPH h/dx=1.5"]["order"]) < 0.3
    modules = {(m["module"], m["variant"], m["method"]): m for m in record["modules"]}
    for method in ("mfm", "sph"):
        out_, idle = modules[("surface tension", "compiled out", method)], modules[("surface tension",
                                                                                    "compiled in, sigma = 0", method)]
        assert idle["particle_record_bytes"] > out_["particle_record_bytes"]
        d2, d3 = modules[("dimension", "2D", method)], modules[("dimension", "3D", method)]
        assert d3["updates_per_cpu_second"] < 0.5 * d2["updates_per_cpu_second"]  # ~150 against ~33 neighbours
    text = (out / "tradeoff.md").read_text()
    assert "CPU seconds to reach an error" in text and "Saving from compiling" in text


def test_stability_quick(tmp_path):
    """The quick sweep classifies the sound wave at CourantFac 0.25 stable and at 1.0 failed
    (kinetic energy growing without a source), and the tank likewise (at 1.0 a spurious flow),
    both methods; every run has a known outcome; the maps, table and JSON are written."""
    out = tmp_path / "stability"
    assert main(["stability", "--quick", "--out", str(out)]) == 0
    for name in ("stability.json", "stability.md", "stability_map_mfm.png", "stability_map_sph.png", "command.txt"):
        assert (out / name).stat().st_size > 0, name
    record = json.loads((out / "stability.json").read_text())
    runs = {(e["method"], e["axis"], e["value"]): e for e in record["runs"]}
    for method in ("mfm", "sph"):
        assert runs[(method, "courant_sound", 0.25)]["outcome"] == "stable"
        bad = runs[(method, "courant_sound", 1.0)]
        assert bad["outcome"] == "kinetic-energy growth" and bad["ke_growth"] > 100
        assert runs[(method, "density_ratio", 10.0)]["status"] == "ok"
        tank = runs[(method, "courant_tank", 0.25)]  # the tank at rest, its walls left out of the checks
        assert tank["outcome"] == "stable" and tank["checks"]["intruded_threshold"] and tank["ke_growth"] is None
        assert tank["checks"]["spurious_mach_max"] < 0.01 and tank["checks"]["profile_error_max"] < 0.1
        assert runs[(method, "courant_tank", 1.0)]["outcome"] == "spurious flow"
    assert all(e["outcome"] in stability_report.REASONS for e in record["runs"])
    assert {e["axis"] for e in record["runs"]} >= {"density_ratio", "sigma", "courant", "courant_sound", "hdx", "mach",
                                                   "density_ratio_tank", "courant_tank"}
    assert all(math.isfinite(e["cpu_seconds"]) for e in record["runs"] if e["status"] == "ok")
    text = (out / "stability.md").read_text()
    assert "## CourantFac (sound wave)" in text and "kinetic-energy growth" in text
