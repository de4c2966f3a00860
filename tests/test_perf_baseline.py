"""The planning and aggregation of `perf --baseline` on made-up timings (no binary, no timing)."""

import json

from benchmarks import perf_baseline as pb


def fake_runs(base, new, loads=(0.5, 0.7), start=0.0):
    """Run records of one case: pair k took base[k] CPU s on the baseline and new[k] on the new tree,
    `start` of them before the engine's own clock started (its wall seconds the rest)."""
    runs = []
    for k, (b, n) in enumerate(zip(base, new)):
        for side, cpu in (("baseline", b), ("new", n)):
            runs.append({"side": side, "pair": k, "cpu_seconds": cpu, "wall_seconds": cpu - start, "steps": 74,
                         "n_particles": 100, "load_before": loads[0],
                         "load_after": None if loads[1] is None else loads[1] + k})
    return runs


def test_plan_alternates_baseline_first():
    """Each case runs REV, new, REV, new, ... before the next case starts."""
    order = pb.plan(["a", "b"], 3)
    assert [(n, s) for n, s, _ in order[:6]] == [("a", "baseline"), ("a", "new")] * 3
    assert [k for n, _, k in order if n == "b"] == [0, 0, 1, 1, 2, 2]
    assert len(order) == 12


def test_summary_median_range_ratio():
    """Ratios are per pair (baseline / new); median and range over the pairs; loads span all runs."""
    s = pb.summarise(fake_runs([4.0, 6.0, 5.0], [2.0, 2.0, 4.0]))
    assert s["ratios"] == [2.0, 3.0, 1.25]
    assert s["ratio_median"] == 2.0 and s["ratio_min"] == 1.25 and s["ratio_max"] == 3.0
    assert s["cpu_seconds_baseline_median"] == 5.0 and s["cpu_seconds_new_median"] == 2.0
    assert s["load_min"] == 0.5 and s["load_max"] == 2.7
    assert s["steps"] == {"baseline": [74], "new": [74]}


def test_engine_loop_ratio_leaves_the_start_up_out():
    """0.5 s of start-up in every run: whole-process ratios 5.5 / 3.5, the engines' loops 5 / 3."""
    s = pb.summarise(fake_runs([5.5, 5.5, 5.5], [3.5, 3.5, 3.5], start=0.5))
    assert abs(s["ratio_median"] - 5.5 / 3.5) < 1e-12 and abs(s["loop_ratio_median"] - 5.0 / 3.0) < 1e-12


def test_summary_even_pairs_and_no_load():
    """An even number of pairs takes the mean of the middle two; a missing load average is skipped."""
    s = pb.summarise(fake_runs([3.0, 5.0], [1.0, 1.0], loads=(None, None)))
    assert s["ratio_median"] == 4.0
    assert s["load_min"] is None


def test_markdown_and_json_fields(tmp_path):
    """The table names both revisions, the machine, each case's ratio and target, a failed case's error."""
    case = {"n_particles": 100, **pb.summarise(fake_runs([4.0, 6.0, 5.0], [2.0, 2.0, 4.0])),
            "difference": {"bitwise_equal": True}}
    result = {"quick": False, "pairs": 3, "command": "python -m benchmarks perf --baseline 89718e3",
              "machine": {"cpu": "Test CPU", "cores": 2, "platform": "test"},
              "revisions": {"baseline": "89718e3" + "0" * 33, "new": "abc" + "1" * 37,
                            "new_has_uncommitted_changes": True},
              "cases": {"shear_wave_2d_mfm": case, "kh_jet_2d_sph": {"error": "build failed"}}}
    text = pb.markdown(result)
    assert "Instruction sets (-march of the builds): unknown." in text  # no case records them
    case["instruction_set"] = {"baseline": "x86-64-v2", "new": "x86-64-v3"}
    text = pb.markdown(result)
    assert "Instruction sets (-march of the builds): baseline x86-64-v2, new x86-64-v3." in text
    assert "89718e3000" in text and "abc1111111" in text and "uncommitted" in text and "Test CPU" in text
    row = next(line for line in text.splitlines() if line.startswith("| shear_wave_2d_mfm"))
    cells = [c.strip() for c in row.strip("|").split("|")]
    assert cells[5] == "**2.00**" and cells[6] == "1.25-3.00" and cells[7] == "2.0" and cells[9] == "bitwise equal"
    assert cells[10] == "2.00"  # the engine-loop ratio (wall seconds = CPU seconds in these runs)
    assert "failed: build failed" in text
    path = tmp_path / "r.json"
    path.write_text(json.dumps(result))
    back = json.loads(path.read_text())["cases"]["shear_wave_2d_mfm"]
    for key in ("ratio_median", "ratio_min", "ratio_max", "cpu_seconds_baseline", "cpu_seconds_new", "load_min"):
        assert key in back


def test_every_case_has_a_target_and_a_quick_size():
    """The issue's six cases, each with a target and a --quick size."""
    assert set(pb.CASES) == set(pb.TARGETS)
    for full, quick in pb.CASES.values():
        assert len(full) == 5 and len(quick) == 2 and quick[0] < full[3]


def test_default_folder_keeps_quick_runs_apart():
    """Without --out the result goes to benchmarks/results/perf_vs_<REV>, a --quick one beside it."""
    from types import SimpleNamespace

    full = pb.out_folder(SimpleNamespace(out=None, baseline="89718e3", quick=False))
    quick = pb.out_folder(SimpleNamespace(out=None, baseline="89718e3", quick=True))
    assert full.endswith("benchmarks/results/perf_vs_89718e3") and quick == full + "_quick"
    assert pb.out_folder(SimpleNamespace(out="/x", baseline="r", quick=True)) == "/x"
    same = pb.out_folder(SimpleNamespace(out=None, baseline="89718e3", quick=True, march="x86-64-v3"))
    assert same == full + "_x86-64-v3_quick"


def test_march_builds_apart():
    """A forced instruction set gets a build folder of its own (no objects of another -march reused);
    without one the folder is the plain config's, as before."""
    from benchmarks.build import build_dir

    plain = build_dir("HYDRO_SPH\n")
    assert plain == build_dir("HYDRO_SPH\n", march=None)
    v2, v3 = build_dir("HYDRO_SPH\n", march="x86-64-v2"), build_dir("HYDRO_SPH\n", march="x86-64-v3")
    assert len({plain, v2, v3}) == 3


def test_instruction_set_read_from_the_binary(tmp_path):
    """A binary's -march comes back from its debug information as it was given; without -g, None."""
    import shutil
    import subprocess

    import pytest

    from benchmarks.build import instruction_set

    import platform

    cc = shutil.which("cc") or shutil.which("gcc")
    if not cc or not shutil.which("readelf") or platform.machine() != "x86_64":
        pytest.skip("needs an x86-64 C compiler and readelf")
    src = tmp_path / "t.c"
    src.write_text("int main(void) { return 0; }\n")
    for march in ("x86-64-v2", "x86-64-v3"):
        exe = tmp_path / march
        subprocess.run([cc, f"-march={march}", "-g", "-O1", str(src), "-o", str(exe)], check=True)
        assert instruction_set(str(exe)) == march
    plain = tmp_path / "plain"
    subprocess.run([cc, "-O1", str(src), "-o", str(plain)], check=True)
    assert instruction_set(str(plain)) is None
    assert instruction_set(str(tmp_path / "missing")) is None
