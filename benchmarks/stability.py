"""`python -m benchmarks stability [--out DIR] [--quick] [--methods mfm,sph] [--axes a,b,...]
[--N n] [--np k] [--reuse] [--merge] [--dry-run]`: numerical stability beyond the comfortable range.

Each axis varies one setting away from a base case and keeps the others at their base values;
every run is classified stable or failed, with the reason. The drop axes' base case is the oscillating
drop of paper III-B (benchmarks.scenes.oscillating_droplet: density ratio 1000, viscosity
ratio 100, impedance-matched sound speeds 30 / 359, gamma 7 / 1) at sigma = 10 (Lamb period
0.0726, three times shorter than at sigma = 1, so that more runs fit the hour), N = 32
particles per side (R/dx = 6.4), h/dx = 1.5, CourantFac 0.25, two Lamb periods. The axes:
  density_ratio    rho_d / rho_o from 1 to 1e4; the outer sound speed follows so that both
                   phases keep the same B (impedance matching), a_o = 359 sqrt(0.001 / rho_o)
  viscosity_ratio  mu_d / mu_o from 1 to 1e4 (mu_d = 0.05)
  sigma            surface tension from 1 to 1e4; above ~500 (N = 32) the capillary limit
                   0.25 sqrt(rhobar h^3 / (2 pi sigma)) sets the step instead of the acoustic one,
                   and above ~100 the Laplace pressure sigma / R nears the drop's B = 129
  courant          CourantFac from 0.1 to 1.0, the most the engine accepts (src/runparams.c)
  courant_sound    the same on the linear sound wave (one phase, inviscid), where the
                   acoustic limit alone sets the step; in the drop the acceleration limit
                   0.25 sqrt(h / |a|) of the light phase takes over above C ~ 0.5
  hdx              h/dx from 1.0 to 3.0
  mach             both sound speeds scaled by a factor 2 ... 1/16: Mach number max|u0| / a_d
                   of the drop's initial field from 0.006 to 0.2
  long             ten Lamb periods
  density_ratio_tank  the hydrostatic tank (benchmarks.scenes.hydrostatic, walls and gravity:
                   liquid under gas at rest, the exact Tait pressure profile) at rho_l / rho_g
                   from 1 to 1e4: the gas's rho0 = 1 / ratio, its mu keeping nu = 0.01, its sound
                   speed the scene's a = 10 sqrt(g H) (as in both phases of the scene: the step,
                   and so the cost, stays that of the liquid; matching the impedance as the drop
                   does would cut it 100-fold at 1e4)
  courant_tank     CourantFac 0.1 ... 1.0 on the tank at ratio 10, where the acoustic limit sets
                   the step (the viscous limit is 20 times longer, gravity's 40 times)
The tank's base case is the scene's own (walls_2d): N = 32 rows, h/dx = 1.5, ratio 10,
CourantFac 0.25, to t = 5 (50 sound crossings, 7 free-fall times); --quick N = 16 to t = 1. The
wall scene is the tank alone: it has an exact answer at every time (rest) on both axes, where
Poiseuille's (the transient series) is one phase, with no density ratio, and its step is the
0.4 x viscous cap (benchmarks.scenes.poiseuille.VISCOUS_STEP_FRACTION) from N = 32 on, so a
CourantFac axis there would vary the cap's margin rather than the acoustic step.
Every run starts from an IC consistent with its own constants: the drop at the density of its
Laplace pressure under its own EOS, the outer phase at its own reference density (the scene's
IC masses scaled per phase).

Classification (first reason found, in this order; all reasons are kept):
  non-finite             the engine stopped on a non-finite position, velocity, acceleration,
                         density, pressure or smoothing length (run_summary.json's failure
                         record, benchmarks.failure, names the step, particle ID and quantity;
                         the state at failure is saved apart)
  time-step collapse     the step fell below MinSizeTimestep, set per run to DT_FLOOR_FACTOR
                         times the estimated initial step (acoustic with the compressed drop's
                         sound speed, viscous, capillary); or the wall-clock cap stopped a run
                         whose last step was below DT_SLOW_FACTOR times its first
  engine error           any other failure (the failure record's message is kept; a run folder
                         from before the record: the log's tail)
  timeout                the wall-clock cap (TimeLimitCPU) stopped a run whose step had not
                         collapsed: slower than WALL_CAP_FACTOR times the estimate
  interpenetration       at some snapshot at least max(1, INTRUDED_FRACTION x the smaller
                         phase's particle count) particles have >= INTRUDED_SHARE of their
                         kernel neighbours (r < H, at least MIN_NEIGHBOURS of them) in the other
                         phase: a particle of one phase about a kernel radius deep in the other
  kinetic-energy growth  the scenes have no forcing. The sound wave's kinetic energy is constant:
                         growth is its largest KE (conservation.txt) above KE_GROWTH_FACTOR times
                         KE(t = 0). The drop's KE is no such reference: the lattice drop's
                         staircase surface and its discrete Laplace balance release energy in the
                         first oscillations (at sigma = 10, N = 32 the KE rises to ~25 x KE(0),
                         the imposed U0 = 1 field being small beside it), the only sources there
                         are; growth is the largest KE over the second half of the run above
                         KE_GROWTH_FACTOR times the largest over the first quarter
  clumping               at some snapshot more than PAIRED_FRACTION of the particles have a
                         neighbour closer than PAIR_DISTANCE times their own spacing (m/rho)^(1/d)
  compressibility        (two phases) at some snapshot the volume sum(m / rho) of a phase differs
                         from its initial value by more than VOLUME_CHANGE: a drop whose area is off by
                         3 % has its radius, and so its Lamb period (~R^1.5), off by ~2 %, an
                         error of the artificial sound speed (bulk modulus gamma B against the
                         Laplace and dynamic pressures) the size of the methods' own
  wall penetration       (tank) at some snapshot at least ESCAPED_PARTICLES = 1 fluid particle is
                         past a wall surface (those of the first snapshot; none of the stable runs
                         has one)
  spurious flow          (tank) at some snapshot the largest fluid speed over its phase's sound
                         speed is above SPURIOUS_MACH = 0.01 (dynamic pressure 1 % of the phase's
                         hydrostatic difference; stable runs stay near 1e-5 ... 1e-3); the tank
                         starts at rest, so it has no kinetic-energy reference and no KE check
  pressure-profile error (tank) at some snapshot the RMS of p - p_exact(y) over the fluid is
                         above PRESSURE_PROFILE_ERROR = 10 % of the exact bottom-to-top difference
                         (the coarsest committed tank error is 2.7 %); a snapshot with a non-finite
                         speed or pressure is non-finite, with no number
Wall particles (WallFlag 1) are left out of every check: they are neither a phase's neighbours,
nor a pair, nor part of a phase's volume (benchmarks.stability_checks).
A failed run's outputs are checked: every snapshot written before the failure, conservation.txt
and the failure snapshot must read back (outputs_intact in stability.json).

Writes DIR/stability.json (every run: setup, status, reasons, the engine's failure message,
metrics), DIR/stability.md (criteria, one table per axis, methods side by side),
DIR/stability_map_<method>.png (one row per axis, a cell per value coloured by the reason) and
DIR/command.txt. DIR defaults to benchmarks/results/stability (stability_quick with --quick);
run folders go to benchmarks/results/runs/<DIR name>/ (git-ignored) when DIR is under
benchmarks/results, else DIR/runs. --quick: N = 16, one period, a few values per axis (under a
minute on one core). --dry-run lists the runs with their estimated cost; the defaults (82
distinct runs, each base case once) come to ~47 CPU minutes at its assumed rate, the tank's 18 to ~11.
--merge keeps the rows of DIR/stability.json whose (method, axis) this sweep did not run (the
committed results are merged so: `--axes density_ratio_tank,courant_tank --merge`), naming the
command and git revision they came from.
"""

import json
import os
import shlex
import sys

from analysis.blowup import read_conservation_quietly

from . import cli
from .failure import describe, outputs_intact
from .paths import RESULTS_DIR, command_work_dir, portable_json
from .provenance import git_revision, machine
from .records import load_cached, save
from .runner import run
from .scenes.oscillating_droplet import ic as drop_ic
from .scenes.oscillating_droplet.metrics import analyse_oscillating
from .stability_checks import classify, kinetic_energy_growth, snapshot_checks, tank_checks
from .stability_plan import (AXES, BASES, WALL_CAP_FACTOR, WALL_CAP_MIN, ASSUMED_RATE, drop_constants, drop_mach,
                             drop_period, plan, run_key)
from .stability_report import cell_text, criteria, map_figure, markdown


def examine(case, timeout_margin=60.0):
    """Run one case and classify it; return its stability.json entry (also run_dir/outcome.json)."""
    setup = case.setup
    cap = setup.set_params["TimeLimitCPU"]
    outcome = run(setup, timeout=cap + timeout_margin, analyse=False)
    scene = AXES[case.axis].scene
    outputs = outputs_intact(setup.output_dir) if os.path.isdir(setup.output_dir) else None
    entry = {"method": case.method, "axis": case.axis, "value": case.value, "knobs": case.knobs,
             "run_dir": setup.run_dir, "status": outcome.status, "exit": outcome.exit,
             "failure": outcome.failure, "failure_text": describe(outcome.failure), "outputs": outputs,
             "log_tail": outcome.log_tail if outcome.status != "ok" else "",
             "min_timestep": setup.set_params["MinSizeTimestep"], "wall_cap": cap}
    summary = outcome.summary or {}
    entry.update({k: summary.get(k) for k in ("steps", "cpu_seconds", "wall_seconds", "max_rss_bytes")})
    if scene == "drop":
        entry["mach"] = drop_mach(case.knobs)
        entry["period_theory"] = drop_period(case.knobs)
    checks, growth = None, None
    judged = {"status": outcome.status, "failure": outcome.failure, "dt_first": None, "dt_last": None}
    try:
        table = read_conservation_quietly(setup.output_dir)
        steps = len(table["dt"]) > 1  # row 0 is the initial state, with dt = 0
        judged["dt_first"] = entry["dt_first"] = float(table["dt"][1]) if steps else None
        judged["dt_last"] = entry["dt_last"] = float(table["dt"][-1]) if steps else None
        entry["dt_min"] = float(table["dt"][1:].min()) if steps else None
        entry["t_reached"] = float(table["time"][-1]) if len(table["time"]) else None
        # the tank starts at rest (KE(0) = 0, no reference): its spurious-flow check stands instead
        growth = None if scene == "tank" else kinetic_energy_growth(table["time"], table["kinetic_energy"],
                                                                    "first quarter" if scene == "drop" else "initial")
        checks = snapshot_checks(setup.output_dir)
        if scene == "tank":
            checks.update(tank_checks(setup.output_dir, case.knobs["density_ratio"]))
    except (OSError, ValueError, KeyError) as err:
        entry["check_error"] = str(err)
    entry["ke_growth"] = growth
    entry["checks"] = checks
    if outcome.status == "ok" and scene == "drop" and case.knobs["periods"] >= 2:
        c = drop_constants(case.knobs)
        try:
            fit = analyse_oscillating(setup.output_dir, case.knobs["sigma"], 2, drop_ic.RADIUS, c["rho0"][0],
                                      c["rho0"][1], t_fit_start=0.25 * entry["period_theory"])
            entry["period_rel_error"] = fit["period_rel_error"]
        except (ValueError, IndexError, FloatingPointError) as err:
            entry["period_error_note"] = str(err)[:120]
    entry["reasons"] = classify(judged, checks, growth)
    entry["outcome"] = entry["reasons"][0] if entry["reasons"] else "stable"
    save(os.path.join(setup.run_dir, "outcome.json"), entry)
    return entry


def default_out(quick):
    """benchmarks/results/stability, or stability_quick with --quick."""
    return os.path.join(RESULTS_DIR, "stability_quick" if quick else "stability")


def add_parser(subparsers):
    """Add the `stability` command's arguments."""
    p = subparsers.add_parser("stability", help="stability maps at the extremes, failure reasons")
    p.add_argument("--out", default=None, help="folder for stability.json, stability.md and the maps")
    p.add_argument("--quick", action="store_true", help="N = 16, short runs, a few values (CI)")
    cli.add_methods(p)
    p.add_argument("--axes", default=",".join(AXES), help=f"comma-separated axes ({', '.join(AXES)})")
    p.add_argument("--N", type=int, default=None, help="particles per side of every case (base case's)")
    cli.add_nranks(p)
    p.add_argument("--reuse", action="store_true", help="keep runs whose outcome.json exists")
    p.add_argument("--merge", action="store_true",
                   help="keep DIR/stability.json's rows of the axes and methods not run now")
    p.add_argument("--dry-run", action="store_true", help="list the runs and their estimated CPU seconds only")


def merged(record, path):
    """Return `record` with the rows of the earlier record at `path` (same --quick) whose method
    and axis it did not run; the earlier commands, git revisions and axes go to "merged_from"."""
    with open(path) as f:
        old = json.load(f)
    if old["quick"] != record["quick"]:
        kinds = ("a full", "a quick")
        raise ValueError(f"--merge: {path} is {kinds[old['quick']]} sweep and this one {kinds[record['quick']]} one")
    ran = {(e["method"], e["axis"]) for e in record["runs"]}
    kept = [e for e in old["runs"] if (e["method"], e["axis"]) not in ran]
    earlier = [dict(m) for m in old.get("merged_from", [])]
    own = sorted({e["axis"] for e in kept} - {a for m in earlier for a in m["axes"]}, key=list(AXES).index)
    if own:
        earlier.append({"command": old["command"], "git": old["git"], "machine": old["machine"], "axes": own})
    axes = [a for a in AXES if a in set(record["axes"]) | {e["axis"] for e in kept}]
    methods = list(dict.fromkeys(old["methods"] + record["methods"]))
    runs = sorted(kept + record["runs"], key=lambda e: (methods.index(e["method"]), axes.index(e["axis"])))
    return dict(record, methods=methods, axes=axes, runs=runs, merged_from=earlier)


def dry_run(cases):
    """Print the planned runs with their estimated CPU seconds (at ASSUMED_RATE); return 0."""
    total, seen = 0.0, set()
    for case in cases:
        cap = case.setup.set_params["TimeLimitCPU"]
        seconds = (cap - WALL_CAP_MIN) / WALL_CAP_FACTOR
        repeat = run_key(case) in seen
        seen.add(run_key(case))
        total += 0.0 if repeat else seconds
        print(f"{case.method} {case.axis} = {case.value:g}: " +
              ("the base case, run once" if repeat else f"about {seconds:.0f} CPU s (cap {cap:.0f} s)"))
    print(f"{len(seen)} distinct runs, about {total / 60:.0f} CPU minutes at {ASSUMED_RATE:.2g} updates per "
          "second (MFM's rate; SPH runs about twice as fast)")
    return 0


def command(args):
    """Run the sweep; write stability.json, stability.md, the maps and command.txt."""
    methods = [m.strip() for m in args.methods.split(",") if m.strip()]
    axes = [a.strip() for a in args.axes.split(",") if a.strip()]
    for a in axes:
        if a not in AXES:
            raise ValueError(f"unknown axis {a!r}; known: {', '.join(AXES)}")
    out_dir = os.path.abspath(args.out or default_out(args.quick))
    cases = plan(methods, axes, args.quick, N=args.N, work=command_work_dir(out_dir), nranks=args.nranks)
    if args.dry_run:
        return dry_run(cases)
    os.makedirs(out_dir, exist_ok=True)
    cmdline = "python -m benchmarks " + " ".join(shlex.quote(a) for a in sys.argv[1:])
    with open(os.path.join(out_dir, "command.txt"), "a") as f:
        f.write(cmdline + "\n")
    runs, done = [], {}
    for k, case in enumerate(cases, 1):
        path = os.path.join(case.setup.run_dir, "outcome.json")
        print(f"== [{k}/{len(cases)}] {case.method} {case.axis} = {case.value:g}", flush=True)
        # the base case sits on every axis: run each distinct (method, scene, knobs) once
        key = run_key(case)
        if key in done:
            entry = dict(done[key], axis=case.axis, value=case.value, same_run_as=done[key]["run_dir"])
        elif load_cached(path, args.reuse) is not None:
            entry = load_cached(path, True)
        else:
            entry = examine(case)
        done.setdefault(key, entry)
        runs.append(entry)
        print(f"   {entry['outcome']}: {cell_text(entry)}", flush=True)
    record = {"quick": args.quick, "command": cmdline, "git": git_revision(), "machine": machine(),
              "methods": methods, "axes": axes, "criteria": criteria(),
              "runs": runs}
    record.update({f"{scene}_base": bases[1 if args.quick else 0] for scene, bases in BASES.items()})
    if args.merge and os.path.exists(os.path.join(out_dir, "stability.json")):
        record = merged(record, os.path.join(out_dir, "stability.json"))
    methods = record["methods"]
    record["maps"] = [map_figure(record, m, os.path.join(out_dir, f"stability_map_{m}.png")) for m in methods]
    with open(os.path.join(out_dir, "stability.json"), "w") as f:  # paths relative to the repository root
        json.dump(portable_json(json.loads(json.dumps(record, default=float)), report_dir=out_dir), f, indent=2)
        f.write("\n")
    text = markdown(record)
    with open(os.path.join(out_dir, "stability.md"), "w") as f:
        f.write(text)
    print(text)
    return 0
