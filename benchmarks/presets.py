"""Named comparison configurations, and the cost estimate printed before any comparison starts.

    python -m benchmarks compare --preset NAME [--np k]     run it (the estimate comes first)
    python -m benchmarks.presets [NAME ...] [--np k]        print the estimates only

Presets: `small` (what `make compare` runs), `kh2d_N100` (the 2D comparison of the issue),
`kh2d_N100_2ms` and `kh2d_N200_2ms` (to the paper's 2 ms at h/dx 1.5: N = 100, and N = 200 with 100),
`kh2d_early_budget` (the first 0.2 ms of both, snapshots every 4 us), `kh3d_N40_short` (a short
3D run on 2 ranks), and the paper-scale `paper_kh2d_N200`,
`paper_kh2d_N300` (MFM h/dx 1.5; SPH h/dx 1.5, 2, 3; to 2 ms) and `paper_kh3d_N200`
(both methods, h/dx 1.5, to 2 ms; cluster-sized).

The estimate: the number of steps from the engine's time-step criterion (benchmarks.timestep:
acoustic, viscous and capillary limits on the IC's speeds at the reference densities, dx = L/N),
times the particles, gives the particle updates; divided by a measured rate (updates per
core-second: the run of the same scene, method and dimension in benchmarks/results/rates,
today's code's speed written by `python -m benchmarks.rates`, else the largest earlier such run
under benchmarks/results; scaled by the neighbour ratio (h/dx_measured / h/dx)^d; or, when there
is none and the run is big, a calibration run of a few hundred steps at small N) it gives
the CPU hours. The paper-scale runs are meant for many MPI ranks: the wall time is about
CPU hours / ranks.
"""

import argparse
import glob
import json
import math
import os
import sys
import tempfile

import numpy as np

from .compare_plan import Block, make_setup
from .paths import RESULTS_DIR
from . import timestep
from .runner import run_params, run_scene
from .scenes import scene_module

CALIBRATE_ABOVE = 1e8
"""Particle updates above which a missing rate is measured by a calibration run."""
CALIBRATION_STEPS = 300
"""Steps of a calibration run."""
CALIBRATION_N = {2: 48, 3: 16}
"""Particles per side of a calibration run."""
ESTIMATE_IC_N = 64
"""Largest N at which the estimate builds the IC (speeds do not depend on N)."""


def _blocks(**spec):
    """Return a fresh list of benchmarks.compare_plan.Block."""
    return [Block(**b) for b in spec["blocks"]]


PAPER_2D_RUNS = [("mfm", None, 1.5), ("sph", None, 1.5), ("sph", None, 2.0), ("sph", None, 3.0)]
"""MFM at h/dx 1.5, SPH at 1.5, 2 and 3 (the paper's Fig. 4 set; N filled per preset)."""


def _runs(N, runs=PAPER_2D_RUNS):
    """Return the (method, N, h/dx) triples of `runs` at N."""
    return [(m, N, h) for m, _, h in runs]


PRESETS = {
    "small": {
        "doc": "make compare: small 2D kh_jet (N = 64 to 0.1 ms) and oscillating droplet (N = 60: the 3600 "
               "particles below which the drop is no period measurement; sigma = 1, 2.5 Lamb periods), MFM "
               "and SPH at h/dx 1.5, 2 ranks",
        "blocks": [
            dict(scene="kh_jet", dims=2, tmax=0.1e-3, nranks=2,
                 runs=[("mfm", 64, 1.5), ("sph", 64, 1.5)]),
            dict(scene="oscillating_droplet", dims=2, tmax=0.574, nranks=2,
                 runs=[("mfm", 60, 1.5), ("sph", 60, 1.5)]),
        ],
    },
    "kh2d_N100": {
        "doc": "2D kh_jet, N = 100, to 0.6 ms: MFM h/dx 1.5, SPH h/dx 1.5, 2, 3",
        "blocks": [dict(scene="kh_jet", dims=2, tmax=0.6e-3, nranks=2, runs=_runs(100))],
    },
    "kh2d_N100_2ms": {
        "doc": "2D kh_jet, N = 100, to the paper's 2.0 ms: MFM and SPH at h/dx 1.5 (the low end of the "
               "N = 100 / 200 convergence series), 1 rank each, one after the other",
        "blocks": [dict(scene="kh_jet", dims=2, tmax=2e-3, nranks=1,
                        runs=[("mfm", 100, 1.5), ("sph", 100, 1.5)])],
    },
    "kh2d_N200_2ms": {
        "doc": "2D kh_jet to the paper's 2.0 ms at N = 200 and 100: MFM and SPH at h/dx 1.5 (the paper's Figs. "
               "4a/4c and 5a/5c, and the two-resolution convergence series), 1 rank each, one after the other",
        "blocks": [dict(scene="kh_jet", dims=2, tmax=2e-3, nranks=1,
                        runs=[("mfm", 200, 1.5), ("sph", 200, 1.5), ("mfm", 100, 1.5), ("sph", 100, 1.5)])],
    },
    "kh2d_early_budget": {
        "doc": "2D kh_jet's first 0.2 ms at N = 200 and 100, MFM and SPH at h/dx 1.5, snapshots every 4 us (the "
               "energy budget of the IC's relaxing shear layer, which 0.05 ms snapshots leave unresolved), 1 rank each",
        "blocks": [dict(scene="kh_jet", dims=2, tmax=2e-4, nranks=1, options={"snapshot_interval": 4e-6},
                        runs=[("mfm", 200, 1.5), ("sph", 200, 1.5), ("mfm", 100, 1.5), ("sph", 100, 1.5)])],
    },
    "kh3d_N40_short": {
        "doc": "3D kh_jet, N = 40, to 10 us (about 400 steps), MFM and SPH at h/dx 1.5, on 2 ranks",
        "blocks": [dict(scene="kh_jet", dims=3, tmax=1e-5, nranks=2, options={"snapshot_interval": 2.5e-6},
                        runs=[("mfm", 40, 1.5), ("sph", 40, 1.5)])],
    },
    "paper_kh2d_N200": {
        "doc": "paper Fig. 4/5 at N = 200: MFM h/dx 1.5, SPH h/dx 1.5, 2, 3, to 2 ms",
        "blocks": [dict(scene="kh_jet", dims=2, tmax=2e-3, nranks=16, runs=_runs(200))],
    },
    "paper_kh2d_N300": {
        "doc": "paper Fig. 4/5 at N = 300: MFM h/dx 1.5, SPH h/dx 1.5, 2, 3, to 2 ms",
        "blocks": [dict(scene="kh_jet", dims=2, tmax=2e-3, nranks=32, runs=_runs(300))],
    },
    "paper_kh3d_N200": {
        "doc": "paper Fig. 6: 3D N = 200, MFM and SPH at h/dx 1.5, to 2 ms (cluster-sized)",
        "blocks": [dict(scene="kh_jet", dims=3, tmax=2e-3, nranks=512,
                        options={"snapshot_interval": 0.1e-3},
                        runs=[("mfm", 200, 1.5), ("sph", 200, 1.5)])],
    },
}
"""Named configurations: a description and the Blocks (see benchmarks.compare.Block)."""


def preset_blocks(name):
    """Return the Blocks of preset `name`, or raise ValueError naming the known presets."""
    if name not in PRESETS:
        raise ValueError(f"unknown preset {name!r}; known: {', '.join(PRESETS)}")
    return _blocks(**PRESETS[name])


# ---------------------------------------------------------------- the estimate

def time_step(setup):
    """Return (dt, limiting criterion, particles) of the engine's first step on the setup's IC
    (time units): benchmarks.timestep's criterion on the IC's speeds and phases, built at
    min(N, ESTIMATE_IC_N) (speeds do not depend on N), at the reference densities and the spacing
    of the full N: the small IC's mean spacing (box^d / particles)^(1/d), which is L/N for a
    scene whose N counts particles per box side and the right one for those whose N counts them
    across a feature (the dam break's column); the acceleration limit needs the forces and is left out."""
    module = scene_module(setup.scene)
    params = run_params(setup)
    small = setup.replace(N=min(setup.N, ESTIMATE_IC_N))
    particles = module.make_ic(small)
    n_particles = int(round(particles.n * (setup.N / small.N) ** setup.dims))
    rho = np.asarray(params["PhaseReferenceDensity"], float)[particles.phase]
    dx = (particles.box_size**setup.dims / particles.n) ** (1.0 / setup.dims) * small.N / setup.N
    mass = rho * dx**setup.dims
    limits = timestep.particle_limits(params, setup.dims, mass, rho, particles.vel, particles.phase)
    dt, which = timestep.smallest(limits, params["MaxSizeTimestep"])
    return dt, which, n_particles


def _metrics_files(root=RESULTS_DIR):
    """Yield the metrics.json paths under root."""
    yield from glob.glob(os.path.join(root, "**", "metrics.json"), recursive=True)


def _matching_runs(paths, scene, method, dims):
    """Return [(metrics, path)] of the runs among `paths` of this scene, method and dimension
    that measured a rate."""
    found = []
    for path in paths:
        try:
            with open(path) as f:
                m = json.load(f)
        except (OSError, ValueError):
            continue
        if m.get("scene") != scene or m.get("method") != method or m.get("dims") != dims:
            continue
        if m.get("updates_per_cpu_second") and m.get("particle_updates"):
            found.append((m, path))
    return found


def measured_rate(scene, method, dims, hdx, root=RESULTS_DIR):
    """Return (updates per core-second, source), or (None, ""): from root/rates (today's code,
    `python -m benchmarks.rates`; the run of the nearest h/dx), else from the largest
    earlier matching run under root."""
    found = _matching_runs(_metrics_files(os.path.join(root, "rates")), scene, method, dims)
    if found:  # the nearest h/dx (its neighbour count is the nearest), then the largest run
        m, path = min(found, key=lambda c: (abs(math.log(float(c[0].get("hdx", hdx)) / hdx)),
                                            -c[0]["particle_updates"]))
    else:
        found = _matching_runs(_metrics_files(root), scene, method, dims)
        if not found:
            return None, ""
        m, path = max(found, key=lambda c: c[0]["particle_updates"])
    scale = (float(m.get("hdx", hdx)) / hdx) ** dims
    source = f"measured {m['updates_per_cpu_second']:.3g}/s at h/dx {m.get('hdx'):g} N {m.get('N')} ({os.path.relpath(path, root)})"
    if scale != 1.0:
        source += f" x neighbour ratio {scale:.3g}"
    return m["updates_per_cpu_second"] * scale, source


def calibration_rate(setup):
    """Run CALIBRATION_STEPS steps of the scene at small N on one rank; return (rate, source)."""
    n = CALIBRATION_N[setup.dims]
    probe = setup.replace(N=n, nranks=1, ic_file=None,
                          run_dir=os.path.join(RESULTS_DIR, "runs", "calibration",
                                               f"{setup.scene}_{setup.method}_{setup.dims}d_N{n}_hdx{setup.hdx:g}"))
    dt, _, _ = time_step(probe)
    probe = probe.replace(tmax=CALIBRATION_STEPS * dt)
    probe = probe.replace(options_update={"snapshot_interval": probe.tmax})
    metrics = run_scene(probe)
    rate = metrics.get("updates_per_cpu_second")
    return rate, f"calibration run N {n}, {metrics.get('steps')} steps: {rate:.3g}/s"


def estimate_run(setup, rate=None, calibrate=True):
    """Return a dict: steps, dt, limit, n_particles, particle_updates, rate, rate_source,
    cpu_seconds, wall_seconds (cpu / ranks) of a setup; rate None when nothing measured it."""
    dt, limit, n_particles = time_step(setup)
    steps = int(math.ceil(setup.tmax / dt))
    updates = float(steps) * n_particles
    source = "given"
    if rate is None:
        rate, source = measured_rate(setup.scene, setup.method, setup.dims, setup.hdx)
    if rate is None and calibrate and updates > CALIBRATE_ABOVE:
        try:
            rate, source = calibration_rate(setup)
        except (RuntimeError, ValueError) as err:
            rate, source = None, f"calibration failed: {str(err).splitlines()[0]}"
    est = {"dt": dt, "limit": limit, "steps": steps, "n_particles": n_particles,
           "particle_updates": updates, "rate": rate, "rate_source": source or "no measured rate"}
    est["cpu_seconds"] = updates / rate if rate else None
    est["wall_seconds"] = est["cpu_seconds"] / setup.nranks if rate else None
    return est


def format_estimate(est):
    """Return a one-line description of an estimate."""
    line = (f"dt {est['dt']:.3g} ({est['limit']}), {est['steps']:.3g} steps x {est['n_particles']} particles"
            f" = {est['particle_updates']:.3g} updates")
    if est["cpu_seconds"] is None:
        return line + f"; CPU time unknown ({est['rate_source']})"
    return (line + f"; {est['cpu_seconds'] / 3600.0:.3g} CPU hours at {est['rate']:.3g} updates per "
            f"core-second [{est['rate_source']}], ~{est['wall_seconds'] / 3600.0:.3g} h wall")


def preset_estimate(name, nranks=None, calibrate=True):
    """Print the estimate of every run of preset `name`; return the total CPU seconds (None if unknown)."""
    total, known = 0.0, True
    print(f"{name}: {PRESETS[name]['doc']}")
    for block in preset_blocks(name):
        if nranks:
            block.nranks = nranks
        for method, N, hdx in block.runs:
            setup = make_setup(block, method, N, hdx, os.path.join(tempfile.gettempdir(), "estimate"))
            est = estimate_run(setup, calibrate=calibrate)
            print(f"  {setup.label} on {block.nranks} ranks: {format_estimate(est)}")
            if est["cpu_seconds"] is None:
                known = False
            else:
                total += est["cpu_seconds"]
    print(f"  total: {total / 3600.0:.3g} CPU hours" + ("" if known else " (some runs unknown)"))
    return total if known else None


def print_estimate(scene, setups):
    """Print each run's estimated steps, particle updates and CPU time, and the total."""
    total, unknown = 0.0, 0
    for setup in setups:
        est = estimate_run(setup)
        if est.get("cpu_seconds") is None:
            unknown += 1
        else:
            total += est["cpu_seconds"]
        print(f"  {setup.label}: {format_estimate(est)}", flush=True)
    if unknown == len(setups):
        print(f"  {scene}: CPU time unknown (nothing measured these runs yet)", flush=True)
    else:
        print(f"  {scene}: estimated {total / 3600.0:.2f} CPU hours in all"
              + (f" ({unknown} run(s) unknown)" if unknown else ""), flush=True)


def main(argv=None):
    """Print the estimates of the named presets (all when none is named)."""
    parser = argparse.ArgumentParser(prog="python -m benchmarks.presets",
                                     description="Print the estimated cost of comparison presets.")
    parser.add_argument("names", nargs="*", help=f"presets ({', '.join(PRESETS)}); default all")
    parser.add_argument("--np", type=int, default=None, dest="nranks", help="MPI ranks per run")
    parser.add_argument("--no-calibrate", action="store_true", help="never run a calibration")
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    for name in args.names or list(PRESETS):
        if name not in PRESETS:
            print(f"unknown preset {name!r}; known: {', '.join(PRESETS)}", file=sys.stderr)
            return 1
        preset_estimate(name, args.nranks, calibrate=not args.no_calibrate)
    return 0


if __name__ == "__main__":
    sys.exit(main())
