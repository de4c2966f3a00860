"""`python -m benchmarks results-doc [--out docs/results.md]`: the measured results page, generated
from the committed results under benchmarks/results/ so that its numbers cannot drift from them.

Sections: speed against a baseline revision (*/perf_vs_baseline.json), every sweep
(sweep_*/sweep.json: the drop's period and damping errors against the exact normal mode, the
square drop's Laplace jump), the comparisons (*/comparison.json: the KH jet's metrics at each run's
end and the scene's verdict on the paper's claims), single runs kept as their metrics
(*/<scene>_<method>_N<N>.json: each scene's key metric, e.g. the wall scenes), the trade-off
studies (tradeoff*/tradeoff.json: error and cost per config, module costs), and the stability
map (stability/stability.json).
Each table names the file it came from; a result file this page does not know is listed by name.
"""

import argparse
import glob
import json
import os
import sys

from .report_tables import VERDICT_METRICS, markdown_table
from .paths import PACKAGE_DIR, REPO_ROOT

RESULTS_DIR = os.path.join(PACKAGE_DIR, "results")
"""The committed results."""
DEFAULT_OUT = os.path.join(REPO_ROOT, "docs", "results.md")
"""Where the page is written."""

SWEEP_COLUMNS = {
    "oscillating_droplet": (("sigma", "σ"), ("density_ratio", "ρ_d/ρ_o"), ("n_particles", "particles"),
                            ("period_rel_error", "period vs exact"), ("damping_rel_error", "damping vs exact"),
                            ("period_lamb_rel_error", "period vs Lamb"), ("periods_fitted", "periods fitted")),
    "square_droplet": (("n_particles", "particles"), ("pressure_jump_rel_error", "Laplace jump error"),
                       ("max_spurious_speed", "max spurious speed")),
}
"""Scene -> (sweep.json key, column title) of its sweep tables."""
PERCENT_KEYS = ("period_rel_error", "damping_rel_error", "period_lamb_rel_error", "pressure_jump_rel_error")
"""Keys shown in per cent."""
KH_KEYS = (("time_final", "t end (ms)", 1e3), ("uy_noise_gas_final", "gas u_y noise (m/s)", 1.0),
           ("energy_dissipated_fraction_final", "kinetic energy dissipated", 100.0),
           ("numerical_dissipation_fraction_final", "numerical remainder (% of K0)", 100.0),
           ("interface_growth_final", "interface / initial", 1.0), ("fragments_final", "liquid clusters", 1.0))
"""KH comparison columns: metrics key, title, factor (100: per cent)."""


def rel(path):
    """Path relative to the repository (what the page prints)."""
    return os.path.relpath(path, REPO_ROOT)


def cell(key, value):
    """One table cell."""
    if value is None:
        return "–"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        return f"{100 * value:+.2f} %" if key in PERCENT_KEYS else f"{value:.4g}"
    return str(value)


def loaded(paths):
    """Yield (path, parsed JSON) of each result file."""
    for path in paths:
        with open(path) as f:
            yield path, json.load(f)


def perf_section(paths):
    """Markdown lines of the speed comparisons."""
    lines = []
    for path, d in loaded(paths):
        rev = d.get("revisions", {})
        machine = d.get("machine") or {}
        lines += [f"### Speed of {str(rev.get('new', '?'))[:7]} against {str(rev.get('baseline', '?'))[:7]} (`{rel(path)}`)",
                  "", f"Command: `{d.get('command', '')}`; machine: {machine.get('cpu', '?')}, "
                  f"{machine.get('cores', '?')} cores; CPU seconds to the same simulated time, medians of "
                  f"{d.get('pairs', '?')} alternating pairs.", ""]
        rows = [[c.get("scene"), c.get("method"), c.get("dims"), c.get("N"), c.get("n_particles"),
                 cell("", c.get("cpu_seconds_baseline_median")), cell("", c.get("cpu_seconds_new_median")),
                 f"{c.get('ratio_median', float('nan')):.2f} ({c.get('ratio_min', float('nan')):.2f}–"
                 f"{c.get('ratio_max', float('nan')):.2f})", f"{c.get('load_min', 0):.1f}–{c.get('load_max', 0):.1f}"]
                for c in d.get("cases", {}).values()]
        lines += [markdown_table(["scene", "method", "D", "N", "particles", "CPU s baseline", "CPU s new",
                                  "speed-up (range)", "load average"], rows), ""]
    return lines


def scaling_section(paths):
    """Markdown lines of the 2-core scaling measurements (`perf --scaling`)."""
    lines = []
    for path, d in loaded(paths):
        machine = d.get("machine") or {}
        lines += [f"### Two cores against one, {str(d.get('revision', {}).get('new', '?'))[:7]} (`{rel(path)}`)", "",
                  f"Command: `{d.get('command', '')}`; machine: {machine.get('cpu', '?')}, {machine.get('cores', '?')} "
                  f"cores; wall-time speed-up over one core, medians of {d.get('pairs', '?')} rounds (range); "
                  "two independent one-core runs at once are the machine's ceiling; the 2-rank bound is what "
                  "the decomposition allows before any message (benchmarks/scaling_model.py).", ""]

        def speedup(c, layout):
            s = c.get(f"speedup_{layout}") or []
            return f"{c[f'speedup_{layout}_median']:.2f} ({min(s):.2f}–{max(s):.2f})" if s else "–"

        def bound(c):
            b = (c.get("rank_bound") or {}).get("speedup_bound_2_ranks")
            return f"{b:.2f}" if b else "–"

        rows = [[name, c.get("n_particles"), speedup(c, "1x2"), speedup(c, "2x1"), bound(c), speedup(c, "2jobs"),
                 cell("", c.get("answers", {}).get("threads_bitwise_equal"))]
                for name, c in d.get("cases", {}).items() if "error" not in c]
        lines += [markdown_table(["case", "particles", "2 threads", "2 ranks", "2-rank bound", "2 runs at once",
                                  "threads bitwise"], rows), ""]
    return lines


def timebins_section(paths):
    """Markdown lines of the individual-time-step measurements (`python -m benchmarks.timebins_gain`)."""
    lines = []
    for path, d in loaded(paths):
        machine = d.get("machine") or {}
        lines += [f"### Individual time steps on the 2D KH jet, N = {d.get('N')}, to {1e3 * d.get('tmax', 0):g} ms "
                  f"(`{rel(path)}`)", "", f"Command: `{d.get('command', '')}`; machine: {machine.get('cpu', '?')}, "
                  f"{machine.get('cores', '?')} cores; speed-up = CPU s of the global step over the binned run's "
                  "(alternating pairs, median and range); metrics at the end against the global run, within "
                  "3x the change a 3 % smaller Courant factor makes.", ""]
        rows = []
        for method, r in d.get("methods", {}).items():
            if "error" in r:
                rows.append([method.upper(), "failed: " + r["error"][:80], "–", "–", "–"])
                continue
            t = r.get("timing") or {}
            speed = (f"{t['ratio_median']:.2f} ({t['ratio_min']:.2f}–{t['ratio_max']:.2f})" if t else "–")
            comp = r.get("comparison", {})
            rows.append([method.upper(), f"{r['updates_ratio']:.2f}", speed, f"{r['side_by_side_cpu_ratio']:.2f}",
                         f"{sum(c['within'] for c in comp.values())} of {len(comp)}"])
        lines += [markdown_table(["method", "fewer particle updates", "speed-up (range)", "speed-up, long runs",
                                  "metrics within tolerance"], rows), ""]
    return lines


def sweep_section(paths):
    """Markdown lines of every sweep."""
    lines = []
    for path, d in loaded(paths):
        columns = SWEEP_COLUMNS.get(d.get("scene"))
        if not columns:
            continue
        rows = []
        for run in d.get("runs", []):
            status = "unstable" if run.get("unstable") else ("failed" if run.get("error") else "")
            rows.append([run.get("method", "").upper()] + [cell(k, run.get(k)) for k, _ in columns] + [status])
        lines += [f"### {d.get('scene')}, {d.get('dims')}D (`{rel(path)}`)", "",
                  f"Command: `{d.get('command', '')}`", "",
                  markdown_table(["method"] + [t for _, t in columns] + ["status"], rows), ""]
    return lines


def comparison_section(paths):
    """Markdown lines of the KH comparisons (final metrics and the scene's verdict)."""
    lines = []
    for path, d in loaded(paths):
        for block in d.get("blocks", []):
            if block.get("scene") != "kh_jet":
                continue
            rows = [[run["label"]] + [cell("", (run.get("metrics") or {}).get(k) * f
                                           if isinstance((run.get("metrics") or {}).get(k), (int, float)) else None)
                                      for k, _, f in KH_KEYS] for run in block.get("runs", [])]
            lines += [f"### KH jet, {block.get('dims')}D (`{rel(path)}`)", "",
                      markdown_table(["run"] + [t for _, t, _ in KH_KEYS], rows), ""]
            for title, header, trows in block.get("tables", []):
                if title.startswith("Verdict"):
                    lines += [f"{title}:", "", markdown_table(header, trows), ""]
    return lines


def run_files(results_dir):
    """The committed single-run metrics files: */<scene>_<method>_N<N>.json of a scene with a key metric."""
    out = []
    for path in sorted(glob.glob(os.path.join(results_dir, "*", "*_N*.json"))):
        name = os.path.basename(path)
        scene = next((s for s in VERDICT_METRICS if name.startswith(s + "_")), None)
        if scene and name[len(scene) + 1:].split("_")[0] in ("mfm", "sph"):
            out.append(path)
    return out


def runs_section(paths):
    """Markdown lines of the single runs, one table per results folder: the scene's key metric."""
    lines, by_dir = [], {}
    for path, d in loaded(paths):
        by_dir.setdefault(os.path.dirname(path), []).append(d)
    for folder, runs in by_dir.items():
        rows = []
        for d in sorted(runs, key=lambda d: (d.get("scene", ""), d.get("method", ""), d.get("N") or 0)):
            key, what, relative = VERDICT_METRICS[d["scene"]]
            v = d.get(key)
            value = "–" if not isinstance(v, (int, float)) else (f"{100 * v:.2f} %" if relative else f"{v:.3g}")
            if d.get("unstable"):  # no number from a run that went unstable
                value = "unstable: " + str(d.get("unstable_reason", "see the folder's README"))
            switched = [k for k, v in (d.get("options") or {}).items() if v is True and k != "surface_tension"]
            method = str(d.get("method", "")).upper() + (f" ({', '.join(switched)})" if switched else "")
            rows.append([d["scene"], method, d.get("N"), d.get("n_particles"),
                         f"{key}: {value}", cell("", d.get("cpu_seconds"))])
        lines += [f"### Runs in `{rel(folder)}`", "", markdown_table(["scene", "method", "N", "particles",
                                                                      "key metric", "CPU s"], rows), ""]
    return lines


def tradeoff_section(paths):
    """Markdown lines of each trade-off study: per scene and config the finest run's error, its CPU
    seconds and the observed order; then the module costs (CPU per fluid update, relative)."""
    lines = []
    for path, d in loaded(paths):
        lines += [f"### `{rel(path)}`", "", f"Command: `{d.get('command', '')}`", ""]
        for scene, block in d.get("scenes", {}).items():
            rows = []
            for config, c in block["summary"]["configs"].items():
                runs = [e for e in block["runs"] if e["config"] == config and e["status"] == "ok"]
                if not runs:
                    continue
                finest = max(runs, key=lambda e: e["N"])
                rows.append([config, finest["N"], cell("", finest["error"]), cell("", finest["cpu_seconds"]),
                             cell("", c.get("order"))])
            unstable = [f"{e['config']} N {e['N']}" for e in block["runs"] if e["status"] != "ok"]
            lines += [f"{scene}: {block['summary']['label']}", "",
                      markdown_table(["config", "finest N", "error", "CPU s", "observed order"], rows), ""]
            if unstable:
                lines += ["Not ok (no number): " + ", ".join(unstable) + ".", ""]
        modules = d.get("modules") or []
        if modules:
            rows = [[e["module"], e["variant"], e["method"].upper(),
                     cell("", e.get("fluid_updates_per_cpu_second") or e.get("updates_per_cpu_second")),
                     cell("", e.get("cost_relative"))] for e in modules]
            lines += ["Module costs:", "",
                      markdown_table(["module", "variant", "method", "fluid updates / CPU s", "relative cost"], rows), ""]
    return lines


def stability_section(path):
    """Markdown lines of the stability map's counts per method."""
    if not os.path.exists(path):
        return []
    with open(path) as f:
        d = json.load(f)
    counts, failed = {}, {}
    for run in d.get("runs", []):  # the outcome, not the exit status: a run can end and be unstable
        outcome = run.get("outcome", "stable" if run.get("status") == "ok" else run.get("status"))
        c = counts.setdefault(run.get("method"), [0, 0])
        c[0] += outcome == "stable"
        c[1] += 1
        if outcome != "stable":
            reasons = failed.setdefault(run.get("method"), {})
            reasons[outcome] = reasons.get(outcome, 0) + 1
    rows = [[m.upper(), f"{ok} of {n}", ", ".join(f"{r} {k}" for r, k in failed.get(m, {}).items()) or "-"]
            for m, (ok, n) in sorted(counts.items())]
    merged = [f"rows of {', '.join(m['axes'])} from `{m['command']}`" for m in d.get("merged_from", [])]
    return [f"### Stability map (`{rel(path)}`)", "", f"Command: `{d.get('command', '')}`" +
            (f" ({'; '.join(merged)})" if merged else ""), "",
            markdown_table(["method", "stable cases", "failed, by reason"], rows), ""]


def render(results_dir=RESULTS_DIR):
    """Return the page's Markdown."""
    perf = sorted(glob.glob(os.path.join(results_dir, "*", "perf_vs_baseline*.json")))
    perf = [p for p in perf if not os.path.dirname(p).endswith("_quick")]
    scaling = sorted(glob.glob(os.path.join(results_dir, "perf_scaling", "perf_scaling.json")))
    sweeps = sorted(glob.glob(os.path.join(results_dir, "sweep_*", "sweep.json")))
    comparisons = sorted(glob.glob(os.path.join(results_dir, "*", "comparison.json")))
    lines = ["# Measured results", "",
             "Generated by `python -m benchmarks results-doc` from the committed files under "
             "`benchmarks/results/`; do not edit by hand. Each result folder's README says how it was made "
             "and on which machine.", ""]
    timebins = sorted(glob.glob(os.path.join(results_dir, "timebins", "gain_*", "timebins_gain.json")))
    lines += ["## Speed", ""] + perf_section(perf) + scaling_section(scaling) + timebins_section(timebins)
    lines += ["## Sweeps", ""] + sweep_section(sweeps)
    lines += ["## Comparisons", ""] + comparison_section(comparisons)
    tradeoffs = [p for p in sorted(glob.glob(os.path.join(results_dir, "tradeoff*", "tradeoff.json")))
                 if not os.path.dirname(p).endswith("_quick")]
    lines += ["## Speed-accuracy trade", ""] + tradeoff_section(tradeoffs)
    lines += ["## Single runs", ""] + runs_section(run_files(results_dir))
    lines += ["## Stability", ""] + stability_section(os.path.join(results_dir, "stability", "stability.json"))
    return "\n".join(lines) + "\n"


def add_parser(subparsers):
    """Add the `results-doc` command."""
    p = subparsers.add_parser("results-doc", help="write docs/results.md from the committed results")
    p.add_argument("--out", default=DEFAULT_OUT, help="the page (default docs/results.md)")


def command(args):
    """Write the results page."""
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    with open(args.out, "w") as f:
        f.write(render())
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    _parser = argparse.ArgumentParser(prog="python -m benchmarks.results_doc")
    add_parser(_parser.add_subparsers(dest="command", required=True))
    sys.exit(command(_parser.parse_args(["results-doc"] + sys.argv[1:])))
