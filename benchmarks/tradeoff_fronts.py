"""The trade-off's arithmetic: Pareto fronts of (cost, error), the cost of reaching an error along
a front (log-log between the two points that bracket it), target errors, the observed order of
convergence, and the relative costs of the optional modules."""

import math
CONFIGS = (("mfm", 1.5), ("sph", 1.5), ("sph", 2.0), ("sph", 3.0))
"""(method, h/dx) of every accuracy-cost curve."""


def config_label(method, hdx):
    """Return 'MFM' or 'SPH h/dx=2' (MFM runs only at 1.5)."""
    return "MFM" if method == "mfm" and hdx == 1.5 else f"{method.upper()} h/dx={hdx:g}"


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


def scene_summary(label, entries):
    """Fronts and costs to reach the target errors of one scene's entries, per config (label: the
    scene's error metric in words)."""
    done = [e for e in entries if e["error"] and e["cpu_seconds"] and e["max_rss_bytes"]]
    targets = target_errors([e["error"] for e in done])
    configs = {}
    for method, hdx in CONFIGS:
        config = config_label(method, hdx)
        mine = [e for e in done if e["config"] == config]
        cpu_front = pareto_front([(e["cpu_seconds"], e["error"], e["N"]) for e in mine])
        mem_front = pareto_front([(e["max_rss_bytes"], e["error"], e["N"]) for e in mine])
        reach = []
        for t in targets:
            cpu, how = cost_to_reach(cpu_front, t)
            mem, how_mem = cost_to_reach(mem_front, t)
            reach.append({"target": t, "cpu_seconds": cpu, "how": how, "max_rss_bytes": mem, "how_memory": how_mem})
        configs[config] = {"method": method, "hdx": hdx, "resolutions": sorted(e["N"] for e in mine),
                          "order": convergence_order([e["N"] for e in mine], [e["error"] for e in mine]),
                          "cpu_front": [list(p) for p in cpu_front], "memory_front": [list(p) for p in mem_front],
                          "cost_to_reach": reach}
    cheapest = []
    for k, t in enumerate(targets):
        costs = [(c["cost_to_reach"][k]["cpu_seconds"], name) for name, c in configs.items()
                 if c["cost_to_reach"][k]["cpu_seconds"] is not None]
        cheapest.append({"target": t, "config": min(costs)[1] if costs else None,
                         "cpu_seconds": min(costs)[0] if costs else None})
    return {"label": label, "targets": targets, "configs": configs, "cheapest": cheapest}


def module_summary(entries):
    """Relative costs per module and method: CPU per fluid-particle update over the module's first
    variant (the reference: compiled out, 2D, or the cubic spline); without walls every particle is
    a fluid one. Entries from before the fluid rate was recorded use the rate of all updates."""
    def rate(e):
        return e.get("fluid_updates_per_cpu_second") or e["updates_per_cpu_second"]

    for e in entries:
        ref = next((r for r in entries if r["module"] == e["module"] and r["method"] == e["method"]), None)
        ok = ref and rate(ref) and rate(e)
        e["cost_relative"] = rate(ref) / rate(e) if ok else None
    savings = []
    for method in sorted({e["method"] for e in entries}):
        for module in ("surface tension", "viscosity", "walls"):
            rows = [e for e in entries if e["method"] == method and e["module"] == module]
            out = next((e for e in rows if e["variant"] == "compiled out"), None)
            idle = next((e for e in rows if e["variant"].startswith("compiled in")), None)
            if out and idle and out["updates_per_cpu_second"] and idle["updates_per_cpu_second"]:
                saving = 1.0 - idle["updates_per_cpu_second"] / out["updates_per_cpu_second"]
                savings.append({"method": method, "module": module, "saving": saving,
                                "record_bytes_saved": (idle["particle_record_bytes"] or 0) -
                                                      (out["particle_record_bytes"] or 0)})
    return savings
