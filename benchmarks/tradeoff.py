"""`python -m benchmarks tradeoff [--scenes a,b] [--out DIR] [--quick] [--np k] [--reuse]
[--no-modules]`: what each method pays for a given accuracy, and what each optional module costs.

Accuracy against cost: MFM (h/dx = 1.5) and SPH at h/dx = 1.5, 2 and 3, each at three or more
resolutions, on the scenes with analytic answers:
  sound_wave           L1 error of u_x after one period (relative to the amplitude)
  shear_wave           |decay rate / (nu k^2) - 1|
  square_droplet       |Laplace-jump error|, mean over 0.4 <= t <= 1.0 (the scene averages to
                       t = 3 by default; the shorter window costs a third and adds ~1 % noise)
  oscillating_droplet  |period error| against the exact linear theory (analysis.normal_modes; the
                       results committed before issue #16 are against Lamb's), sigma = 10 (Lamb period
                       0.0726, a third of sigma = 1's, so the runs fit the hour), 2.5 periods
Cost is whole-process CPU seconds and peak resident memory of the run (run_summary.json; the
memory of small runs is mostly the MPI and library baseline). For each scene and method the
Pareto front (runs that no other run of the method beats in both cost and error), a figure
with error against CPU seconds and against peak memory, and the cost of reaching a given error,
interpolated log-log between the two front points that bracket it (cost_to_reach): the number
a user picks a method by. Targets are the decades and half-decades inside the errors measured.

Modules ("model only what a scene requires"): each optional module built out, built in but
idle, and active, on a short run (~MODULE_STEPS steps) of a scene that uses it, both methods,
median of --repeat runs: surface tension (square droplet: no SURFACE_TENSION / sigma = 0 /
sigma = 1), viscosity (shear wave: no VISCOSITY / mu = 0 / mu = 0.01), dimension (shear wave
2D against 3D at about the same particle count) and kernel (shear wave with KERNEL_FUNCTION 3,
6, 7, 9 at h/dx = 1.5). The figures are particle updates per CPU second, bytes per particle
record, and the saving of compiling a module out against carrying it idle.

Writes DIR/tradeoff.json, DIR/tradeoff.md, DIR/pareto_<scene>.png, DIR/cost_to_reach.png and
DIR/command.txt. DIR defaults to benchmarks/results/tradeoff (tradeoff_quick with --quick);
runs go to benchmarks/results/runs/<DIR name>/ (git-ignored) when DIR is under
benchmarks/results, else DIR/runs. A failed run is recorded with its error and the rest go on.
--quick: the sound and shear waves at N = 16, 24, 32 (shear wave to t = 0.2), modules at small
N, one repeat (about two minutes on one core).
"""

import json
import math
import os
import shlex
import statistics
import sys
from dataclasses import dataclass, field

from ics.kernels import DEFAULT_KERNEL, KERNEL_NAMES

from . import cli
from .perf import git_revision, machine
from .run_setup import PACKAGE_DIR
from .runner import make_setup
from .variant import VariantSetup, run_variant, work_dir

RESULTS_DIR = os.path.join(PACKAGE_DIR, "results")
"""benchmarks/results: tables and figures; run folders under its git-ignored runs/."""
CONFIGS = (("mfm", 1.5), ("sph", 1.5), ("sph", 2.0), ("sph", 3.0))
"""(method, h/dx) of every accuracy-cost curve."""
MODULE_STEPS = 150
"""Steps of a module-cost run (its end time is this many acoustic steps)."""


@dataclass
class TradeScene:
    """A scene of the accuracy-cost study: its error metric (absolute value taken), label,
    resolutions (default and --quick), end time (None: scene default) and scene options."""

    error_key: str
    label: str
    resolutions: tuple
    quick_resolutions: tuple
    tmax: float = None
    quick_tmax: float = None
    options: dict = field(default_factory=dict)


def _drop_tmax(periods, sigma=10.0):
    """End time of `periods` Lamb periods of the oscillating drop at sigma."""
    from .scenes import oscillating_droplet

    return oscillating_droplet.end_time(sigma, 2, periods)


SCENES = {
    "sound_wave": TradeScene("l1_error", "L1 error of u_x after one period", (32, 48, 64, 96, 128), (16, 24, 32)),
    "shear_wave": TradeScene("decay_rate_rel_error", "|decay-rate error|", (24, 32, 48), (16, 24, 32),
                             quick_tmax=0.2),
    "square_droplet": TradeScene("pressure_jump_rel_error", "|Laplace-jump error|", (30, 45, 60), (24, 30, 36),
                                 tmax=1.0, quick_tmax=0.6),
    "oscillating_droplet": TradeScene("period_rel_error", "|period error| (sigma = 10)", (24, 32, 48),
                                      (16, 20, 24), tmax=_drop_tmax(2.5), quick_tmax=_drop_tmax(2.5),
                                      options={"sigma": 10.0}),
}
"""The scenes with analytic answers, in report order."""
QUICK_SCENES = ("sound_wave", "shear_wave")
"""Scenes of --quick unless --scenes names others."""


# ---------------------------------------------------------------- fronts and interpolation

def pareto_front(points):
    """Return the non-dominated points of (cost, error, ...) tuples, sorted by cost: each has a
    smaller error than every cheaper one (ties in cost keep the smaller error)."""
    front, best = [], math.inf
    for p in sorted(points, key=lambda p: (p[0], p[1])):
        if p[1] < best:
            front.append(p)
            best = p[1]
    return front


def cost_to_reach(front, target):
    """Return (cost, how) of reaching error <= target along a Pareto front (sorted by cost).

    how: "interpolated" (log-log between the two front points that bracket the target),
    "cheapest run" (the cheapest point is already below the target: its cost, an upper bound),
    or "not reached" (cost None: no point is below the target)."""
    if not front or front[-1][1] > target:
        return None, "not reached"
    if front[0][1] <= target:
        return front[0][0], "cheapest run"
    for (c0, e0, *_), (c1, e1, *_) in zip(front, front[1:]):
        if e0 > target >= e1:
            s = (math.log(target) - math.log(e0)) / (math.log(e1) - math.log(e0))
            return math.exp(math.log(c0) + s * (math.log(c1) - math.log(c0))), "interpolated"
    return None, "not reached"  # not reached: the loop covers every bracket


def target_errors(errors):
    """Return the decades and half-decades 10^(k/2) inside [min, max] of the positive errors
    (the geometric mean when none falls inside)."""
    errors = [e for e in errors if e and e > 0 and math.isfinite(e)]
    if not errors:
        return []
    lo, hi = min(errors), max(errors)
    ks = range(math.ceil(2 * math.log10(lo)), math.floor(2 * math.log10(hi)) + 1)
    targets = [10 ** (k / 2) for k in ks]
    return targets or [math.sqrt(lo * hi)]


def convergence_order(resolutions, errors):
    """Return the observed order p of error ~ N^-p (least squares in log-log; None below two runs).

    The front rewards a lucky run (an error that cancels at one N); the order says whether a
    method's error keeps falling with resolution."""
    if len(resolutions) < 2 or len(set(resolutions)) < 2:
        return None
    x = [math.log(n) for n in resolutions]
    y = [math.log(e) for e in errors]
    mx, my = sum(x) / len(x), sum(y) / len(y)
    slope = sum((a - mx) * (b - my) for a, b in zip(x, y)) / sum((a - mx) ** 2 for a in x)
    return -slope


# ---------------------------------------------------------------- the accuracy runs

def config_label(method, hdx):
    """Return 'MFM' or 'SPH h/dx=2' (MFM runs only at 1.5)."""
    return "MFM" if method == "mfm" and hdx == 1.5 else f"{method.upper()} h/dx={hdx:g}"


def accuracy_setups(scene, quick, work, nranks=1, methods=("mfm", "sph")):
    """Return the VariantSetups of one scene: every config of `methods` at every resolution."""
    spec = SCENES[scene]
    resolutions = spec.quick_resolutions if quick else spec.resolutions
    tmax = spec.quick_tmax if quick and spec.quick_tmax else spec.tmax
    setups = []
    for method, hdx in (c for c in CONFIGS if c[0] in methods):
        for N in resolutions:
            base = make_setup(scene, method, N=N, dims=2, hdx=hdx, nranks=nranks, tmax=tmax,
                              run_dir=os.path.join(work, scene, f"{method}_hdx{hdx:g}_N{N}"))
            setups.append(VariantSetup(**base.as_dict(), options=dict(spec.options),
                                       label=config_label(method, hdx)))
    return setups


def _cached(path, reuse):
    """Return the JSON at path when reuse and it exists, else None."""
    if reuse and os.path.exists(path):
        with open(path) as f:
            return json.load(f)
    return None


def accuracy_run(setup, error_key, reuse=False):
    """Run one accuracy setup (or reuse its entry.json); return its tradeoff.json entry."""
    path = os.path.join(setup.run_dir, "entry.json")
    cached = _cached(path, reuse)
    if cached:
        return cached
    outcome = run_variant(setup)
    summary, metrics = outcome["summary"] or {}, outcome["metrics"] or {}
    signed = metrics.get(error_key)
    entry = {"scene": setup.scene, "method": setup.method, "hdx": setup.hdx, "config": setup.label, "N": setup.N,
             "tmax": setup.tmax, "run_dir": setup.run_dir, "status": outcome["status"],
             "error": abs(signed) if isinstance(signed, (int, float)) and math.isfinite(signed) else None,
             "error_signed": signed, "failure": (outcome["failure"] or {}).get("message")}
    for key in ("n_particles", "steps", "cpu_seconds", "wall_seconds", "max_rss_bytes", "particle_record_bytes"):
        entry[key] = summary.get(key)
    with open(path, "w") as f:
        json.dump(entry, f, indent=2)
        f.write("\n")
    return entry


def scene_summary(scene, entries):
    """Fronts and costs to reach the target errors of one scene's entries, per config."""
    done = [e for e in entries if e["error"] and e["cpu_seconds"] and e["max_rss_bytes"]]
    targets = target_errors([e["error"] for e in done])
    configs = {}
    for method, hdx in CONFIGS:
        label = config_label(method, hdx)
        mine = [e for e in done if e["config"] == label]
        cpu_front = pareto_front([(e["cpu_seconds"], e["error"], e["N"]) for e in mine])
        mem_front = pareto_front([(e["max_rss_bytes"], e["error"], e["N"]) for e in mine])
        reach = []
        for t in targets:
            cpu, how = cost_to_reach(cpu_front, t)
            mem, how_mem = cost_to_reach(mem_front, t)
            reach.append({"target": t, "cpu_seconds": cpu, "how": how, "max_rss_bytes": mem, "how_memory": how_mem})
        configs[label] = {"method": method, "hdx": hdx, "resolutions": sorted(e["N"] for e in mine),
                          "order": convergence_order([e["N"] for e in mine], [e["error"] for e in mine]),
                          "cpu_front": [list(p) for p in cpu_front], "memory_front": [list(p) for p in mem_front],
                          "cost_to_reach": reach}
    cheapest = []
    for k, t in enumerate(targets):
        costs = [(c["cost_to_reach"][k]["cpu_seconds"], label) for label, c in configs.items()
                 if c["cost_to_reach"][k]["cpu_seconds"] is not None]
        cheapest.append({"target": t, "config": min(costs)[1] if costs else None,
                         "cpu_seconds": min(costs)[0] if costs else None})
    return {"label": SCENES[scene].label, "targets": targets, "configs": configs, "cheapest": cheapest}


# ---------------------------------------------------------------- the module runs

@dataclass
class ModuleCase:
    """One module-cost variant: module, variant name, scene, dims, N (default, --quick), kernel,
    scene options, Config.sh flags taken out, parameter changes."""

    module: str
    variant: str
    scene: str
    dims: int
    N: int
    quick_N: int
    kernel: int = DEFAULT_KERNEL
    options: dict = field(default_factory=dict)
    drop_flags: tuple = ()
    set_params: dict = field(default_factory=dict)


MODULE_CASES = (
    ModuleCase("surface tension", "compiled out", "square_droplet", 2, 48, 24, options={"surface_tension": False}),
    ModuleCase("surface tension", "compiled in, sigma = 0", "square_droplet", 2, 48, 24,
               set_params={"SurfaceTensionCoeff": 0.0}),
    ModuleCase("surface tension", "active, sigma = 1", "square_droplet", 2, 48, 24),
    ModuleCase("viscosity", "compiled out", "shear_wave", 2, 48, 24, drop_flags=("VISCOSITY",),
               set_params={"PhaseDynamicViscosity": None}),
    ModuleCase("viscosity", "compiled in, mu = 0", "shear_wave", 2, 48, 24, set_params={"PhaseDynamicViscosity": [0.0]}),
    ModuleCase("viscosity", "active, mu = 0.01", "shear_wave", 2, 48, 24),
    ModuleCase("dimension", "2D", "shear_wave", 2, 64, 32),
    ModuleCase("dimension", "3D", "shear_wave", 3, 16, 10),
) + tuple(ModuleCase("kernel", f"{k} {KERNEL_NAMES[k]}", "shear_wave", 2, 48, 24, kernel=k) for k in (3, 6, 7, 9))
"""The module-cost variants, in report order (the first of each module is its reference)."""

SCENE_STEP = {"square_droplet": (2.0, 1.2, 20.0), "shear_wave": (1.0, 1.0, 10.0)}
"""Per scene: box side in 2D, in 3D, and sound speed, for the acoustic step 0.375 L / (N a)."""


def module_setups(case, method, quick, work, repeat, nranks=1):
    """Return the `repeat` VariantSetups of one module case and method."""
    N = case.quick_N if quick else case.N
    box2, box3, a = SCENE_STEP[case.scene]
    tmax = MODULE_STEPS * 0.375 * (box2 if case.dims == 2 else box3) / (N * a)
    slug = f"{case.module}_{case.variant}".replace(" ", "_").replace(",", "").replace("=", "")
    setups = []
    for r in range(repeat):
        base = make_setup(case.scene, method, N=N, dims=case.dims, hdx=1.5, kernel=case.kernel, nranks=nranks,
                          tmax=tmax, run_dir=os.path.join(work, "modules", f"{method}_{slug}_r{r}"))
        setups.append(VariantSetup(**base.as_dict(), surface_tension=case.options.get("surface_tension", True),
                                   options=dict(case.options), drop_flags=case.drop_flags,
                                   set_params=dict(case.set_params), label=case.variant))
    return setups


def module_run(case, method, quick, work, repeat, reuse=False, nranks=1):
    """Run one module case `repeat` times; return its entry (median updates per CPU second)."""
    entry = {"module": case.module, "variant": case.variant, "method": method, "scene": case.scene,
             "dims": case.dims, "kernel": case.kernel}
    rates, runs = [], []
    for setup in module_setups(case, method, quick, work, repeat, nranks):
        path = os.path.join(setup.run_dir, "entry.json")
        run = _cached(path, reuse)
        if not run:
            outcome = run_variant(setup, analyse=False)
            s = outcome["summary"] or {}
            run = {"status": outcome["status"], "failure": (outcome["failure"] or {}).get("message"),
                   **{k: s.get(k) for k in ("n_particles", "steps", "particle_updates", "cpu_seconds",
                                            "max_rss_bytes", "particle_record_bytes")}}
            with open(path, "w") as f:
                json.dump(run, f, indent=2)
                f.write("\n")
        runs.append(run)
        if run["status"] == "ok" and run["cpu_seconds"]:
            rates.append(run["particle_updates"] / run["cpu_seconds"])
    entry["runs"] = runs
    entry["status"] = "ok" if rates else (runs[0]["status"] if runs else "not run")
    entry["failure"] = None if rates else runs[0].get("failure")
    entry["updates_per_cpu_second"] = statistics.median(rates) if rates else None
    entry["updates_per_cpu_second_all"] = rates
    for key in ("n_particles", "steps", "max_rss_bytes", "particle_record_bytes"):
        entry[key] = runs[0].get(key) if runs else None
    return entry


def module_summary(entries):
    """Relative costs per module and method: CPU per update over the module's first variant
    (the reference: compiled out, 2D, or the cubic spline)."""
    for e in entries:
        ref = next((r for r in entries if r["module"] == e["module"] and r["method"] == e["method"]), None)
        ok = ref and ref["updates_per_cpu_second"] and e["updates_per_cpu_second"]
        e["cost_relative"] = ref["updates_per_cpu_second"] / e["updates_per_cpu_second"] if ok else None
    savings = []
    for method in sorted({e["method"] for e in entries}):
        for module in ("surface tension", "viscosity"):
            rows = [e for e in entries if e["method"] == method and e["module"] == module]
            out = next((e for e in rows if e["variant"] == "compiled out"), None)
            idle = next((e for e in rows if e["variant"].startswith("compiled in")), None)
            if out and idle and out["updates_per_cpu_second"] and idle["updates_per_cpu_second"]:
                saving = 1.0 - idle["updates_per_cpu_second"] / out["updates_per_cpu_second"]
                savings.append({"method": method, "module": module, "saving": saving,
                                "record_bytes_saved": (idle["particle_record_bytes"] or 0) -
                                                      (out["particle_record_bytes"] or 0)})
    return savings


# ---------------------------------------------------------------- report

def _fmt(v, spec=".3g"):
    """Format a number for a table ('-' for None)."""
    return "-" if v is None else format(v, spec)


def markdown(record):
    """The markdown summary: per scene the runs, the cost to reach each target error and the
    cheapest config; then the module costs."""
    lines = [f"# Speed-accuracy trade ({'quick' if record['quick'] else 'full'})", "",
             f"Command: `{record['command']}`; git {record['git'][:10]}; {record['machine']['cpu']}, "
             f"{record['machine']['cores']} cores. Whole-process CPU seconds and peak resident memory "
             "(the MPI and library baseline is most of it in small runs).", ""]
    for scene, block in record["scenes"].items():
        s = block["summary"]
        lines += [f"## {scene}: {s['label']}", "", "| config | N | particles | steps | CPU s | peak MB | error |",
                  "|---|---|---|---|---|---|---|"]
        for e in block["runs"]:
            err = _fmt(e["error"]) if e["status"] == "ok" else f"{e['status']}: {(e['failure'] or '')[:60]}"
            mb = e["max_rss_bytes"] / 2**20 if e["max_rss_bytes"] else None
            lines.append(f"| {e['config']} | {e['N']} | {_fmt(e['n_particles'], 'd') if e['n_particles'] else '-'} | "
                         f"{e['steps'] or '-'} | {_fmt(e['cpu_seconds'])} | {_fmt(mb, '.1f')} | {err} |")
        labels = list(s["configs"])
        lines += ["", "Observed order p (error ~ N^-p, least squares over the runs): " +
                  ", ".join(f"{label} {_fmt(c['order'], '.2f')}" for label, c in s["configs"].items()) + "."]
        if s["targets"]:
            lines += ["", "CPU seconds to reach an error (log-log along each method's Pareto front; "
                      "'<=': the cheapest run already does better; '-': not reached):", "",
                      "| error | " + " | ".join(labels) + " | cheapest |", "|---|" + "---|" * (len(labels) + 1)]
            for k, t in enumerate(s["targets"]):
                cells = []
                for label in labels:
                    r = s["configs"][label]["cost_to_reach"][k]
                    mark = "<=" if r["how"] == "cheapest run" else ""
                    cells.append(f"{mark}{_fmt(r['cpu_seconds'])}")
                lines.append(f"| {t:.3g} | " + " | ".join(cells) + f" | {s['cheapest'][k]['config'] or '-'} |")
            lines += ["", "Peak memory (MB) to reach an error:", "",
                      "| error | " + " | ".join(labels) + " |", "|---|" + "---|" * len(labels)]
            for k, t in enumerate(s["targets"]):
                cells = []
                for label in labels:
                    r = s["configs"][label]["cost_to_reach"][k]
                    mb = r["max_rss_bytes"] / 2**20 if r["max_rss_bytes"] else None
                    cells.append(("<=" if r["how_memory"] == "cheapest run" else "") + _fmt(mb, ".1f"))
                lines.append(f"| {t:.3g} | " + " | ".join(cells) + " |")
        lines += ["", f"Figure: pareto_{scene}.png", ""]
    if record.get("modules"):
        lines += ["## Optional modules: built out, built in idle, active", "",
                  f"Short runs ({MODULE_STEPS} acoustic steps), median of {record['repeat']}; cost relative to the "
                  "module's first row (CPU per particle update).", "",
                  "| module | variant | method | particles | updates / CPU s | relative cost | record bytes | peak MB |",
                  "|---|---|---|---|---|---|---|---|"]
        for e in record["modules"]:
            mb = e["max_rss_bytes"] / 2**20 if e["max_rss_bytes"] else None
            rate = _fmt(e["updates_per_cpu_second"]) if e["status"] == "ok" else f"{e['status']}: {(e['failure'] or '')[:50]}"
            lines.append(f"| {e['module']} | {e['variant']} | {e['method']} | {e['n_particles'] or '-'} | {rate} | "
                         f"{_fmt(e['cost_relative'], '.2f')} | {e['particle_record_bytes'] or '-'} | {_fmt(mb, '.1f')} |")
        if record.get("module_savings"):
            lines += ["", "Saving from compiling an unused module out (against carrying it idle):", "",
                      "| method | module | CPU saved per update | record bytes saved |", "|---|---|---|---|"]
            for s in record["module_savings"]:
                lines.append(f"| {s['method']} | {s['module']} | {100 * s['saving']:.1f} % | {s['record_bytes_saved']} |")
    return "\n".join(lines) + "\n"


STYLE = {"MFM": ("#d62728", "o"), "SPH h/dx=1.5": ("#1f77b4", "s"), "SPH h/dx=2": ("#2ca02c", "^"),
         "SPH h/dx=3": ("#9467bd", "v")}
"""Colour and marker per config."""


def pareto_figure(scene, block, path):
    """Error against CPU seconds and against peak memory, one curve per config (its runs, the
    front drawn solid), the resolutions marked."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for ax, key, front_key, xlabel, scale in ((axes[0], "cpu_seconds", "cpu_front", "CPU seconds", 1.0),
                                              (axes[1], "max_rss_bytes", "memory_front", "peak memory (MB)", 2**-20)):
        for label, c in block["summary"]["configs"].items():
            colour, marker = STYLE.get(label, ("k", "x"))
            runs = sorted((e for e in block["runs"] if e["config"] == label and e["error"] and e[key]),
                          key=lambda e: e["N"])
            if not runs:
                continue
            ax.plot([e[key] * scale for e in runs], [e["error"] for e in runs], marker, color=colour, alpha=0.5)
            for e in runs:
                ax.annotate(str(e["N"]), (e[key] * scale, e["error"]), fontsize=6, xytext=(3, 3),
                            textcoords="offset points")
            front = c[front_key]
            ax.plot([p[0] * scale for p in front], [p[1] for p in front], "-", marker=marker, color=colour, label=label)
        if key == "cpu_seconds":
            ax.set_xscale("log")  # memory stays linear: small runs span a few MB above the baseline
        ax.set_yscale("log")
        ax.set_xlabel(xlabel)
        ax.set_ylabel(block["summary"]["label"])
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.suptitle(f"{scene}: error against cost (Pareto front per method, N marked)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def reach_figure(record, path):
    """CPU seconds to reach an error, one panel per scene, one curve per config (its front)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    scenes = list(record["scenes"])
    if not scenes:
        return None
    fig, axes = plt.subplots(1, len(scenes), figsize=(4.2 * len(scenes), 3.8), squeeze=False)
    for ax, scene in zip(axes[0], scenes):
        s = record["scenes"][scene]["summary"]
        for label, c in s["configs"].items():
            colour, marker = STYLE.get(label, ("k", "x"))
            front = c["cpu_front"]
            if front:
                ax.plot([p[1] for p in front], [p[0] for p in front], "-", marker=marker, color=colour, label=label)
        for t in s["targets"]:
            ax.axvline(t, color="grey", lw=0.5, ls=":")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.invert_xaxis()
        ax.set_xlabel(s["label"])
        ax.set_ylabel("CPU seconds to reach it")
        ax.set_title(scene, fontsize=9)
        ax.grid(True, which="both", alpha=0.3)
    axes[0][0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


# ---------------------------------------------------------------- command

def add_parser(subparsers):
    """Add the `tradeoff` command's arguments."""
    p = subparsers.add_parser("tradeoff", help="error against CPU and memory per method; module costs")
    p.add_argument("--scenes", default=None,
                   help=f"comma-separated scenes ({', '.join(SCENES)}; default all, --quick: {', '.join(QUICK_SCENES)})")
    p.add_argument("--out", default=None, help="folder for tradeoff.json, tradeoff.md and the figures")
    p.add_argument("--quick", action="store_true", help="small resolutions and short runs (CI)")
    cli.add_nranks(p)
    cli.add_methods(p)
    p.add_argument("--repeat", type=int, default=None, help="runs per module case (default 3, --quick 1)")
    p.add_argument("--no-modules", action="store_true", help="skip the module costs")
    p.add_argument("--reuse", action="store_true", help="keep runs whose entry.json exists")


def command(args):
    """Run everything; write tradeoff.json, tradeoff.md, the figures and command.txt."""
    scenes = [s.strip() for s in args.scenes.split(",")] if args.scenes else list(QUICK_SCENES if args.quick else SCENES)
    for s in scenes:
        if s not in SCENES:
            raise ValueError(f"unknown tradeoff scene {s!r}; known: {', '.join(SCENES)}")
    repeat = args.repeat or (1 if args.quick else 3)
    out_dir = os.path.abspath(args.out or os.path.join(RESULTS_DIR, "tradeoff_quick" if args.quick else "tradeoff"))
    os.makedirs(out_dir, exist_ok=True)
    work = work_dir(out_dir, RESULTS_DIR)
    cmdline = "python -m benchmarks " + " ".join(shlex.quote(a) for a in sys.argv[1:])
    with open(os.path.join(out_dir, "command.txt"), "a") as f:
        f.write(cmdline + "\n")
    record = {"quick": args.quick, "command": cmdline, "git": git_revision(), "machine": machine(),
              "repeat": repeat, "configs": [config_label(m, h) for m, h in CONFIGS], "scenes": {}}
    for scene in scenes:
        setups = accuracy_setups(scene, args.quick, work, args.nranks, methods=args.methods.split(","))
        entries = []
        for k, setup in enumerate(setups, 1):
            print(f"== {scene} [{k}/{len(setups)}] {setup.label} N={setup.N}", flush=True)
            entries.append(accuracy_run(setup, SCENES[scene].error_key, reuse=args.reuse))
            e = entries[-1]
            print(f"   {e['status']}: error {_fmt(e['error'])}, {_fmt(e['cpu_seconds'])} CPU s", flush=True)
        block = {"runs": entries, "summary": scene_summary(scene, entries)}
        block["figure"] = pareto_figure(scene, block, os.path.join(out_dir, f"pareto_{scene}.png"))
        record["scenes"][scene] = block
    record["reach_figure"] = reach_figure(record, os.path.join(out_dir, "cost_to_reach.png"))
    if not args.no_modules:
        modules, methods = [], args.methods.split(",")
        for k, (case, method) in enumerate(((c, m) for c in MODULE_CASES for m in methods), 1):
            print(f"== module [{k}/{len(MODULE_CASES) * len(methods)}] {case.module}: {case.variant} ({method})",
                  flush=True)
            modules.append(module_run(case, method, args.quick, work, repeat, reuse=args.reuse, nranks=args.nranks))
        record["module_savings"] = module_summary(modules)
        record["modules"] = modules
    with open(os.path.join(out_dir, "tradeoff.json"), "w") as f:
        json.dump(record, f, indent=2)
        f.write("\n")
    text = markdown(record)
    with open(os.path.join(out_dir, "tradeoff.md"), "w") as f:
        f.write(text)
    print(text)
    return 0
