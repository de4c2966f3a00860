"""The stability sweep's report: criteria, stability.md (one table per axis, methods side by
side) and the maps (one row per axis, a cell per value coloured by the outcome)."""

from analysis.blowup import KE_GROWTH_FACTOR

from .stability_checks import (DT_SLOW_FACTOR, ESCAPED_PARTICLES, INTRUDED_FRACTION, INTRUDED_SHARE, PAIR_DISTANCE,
                               PAIRED_FRACTION, PRESSURE_PROFILE_ERROR, SPURIOUS_MACH, VOLUME_CHANGE)
from .stability_plan import AXES, DT_FLOOR_FACTOR, WALL_CAP_FACTOR, WALL_CAP_MIN
REASONS = {
    "stable": "#4daf4a",
    "non-finite": "#000000",
    "time-step collapse": "#984ea3",
    "engine error": "#777777",
    "timeout": "#a65628",
    "interpenetration": "#ff7f00",
    "kinetic-energy growth": "#e41a1c",
    "clumping": "#377eb8",
    "compressibility": "#dede00",
    "wall penetration": "#8c510a",
    "spurious flow": "#f781bf",
    "pressure-profile error": "#a6cee3",
    "not run": "#ffffff",
}
"""Outcome classes in order of precedence (after 'stable') and their colours in the maps."""


def value_text(axis, entry):
    """Return the axis value as the tables and maps print it."""
    text = f"{entry['value']:g}"
    if axis == "mach":
        text += f" (Ma {entry['mach']:.2g})"
    return text


def cell_text(entry):
    """Return a table cell: the outcome, with the engine's words or the measure that decided it."""
    if entry is None:
        return "not run"
    out = entry["outcome"]
    checks = entry.get("checks") or {}
    detail = {
        "interpenetration": f"{checks.get('intruded_max')} intruded at t = {checks.get('intruded_time') or 0:.3g}",
        "kinetic-energy growth": f"KE x{entry.get('ke_growth') or 0:.3g}",
        "clumping": f"{100 * checks.get('paired_fraction_max', 0):.2g} % paired",
        "compressibility": f"volume change {100 * checks.get('volume_change_max', 0):.2g} %",
        "wall penetration": f"{checks.get('escaped_max')} past the walls at t = {checks.get('escaped_time') or 0:.3g}",
        "spurious flow": f"u_max / a {checks.get('spurious_mach_max') or 0:.2g} "
                         f"at t = {checks.get('spurious_time') or 0:.3g}",
        "pressure-profile error": f"p error {100 * (checks.get('profile_error_max') or 0):.2g} % "
                                  f"at t = {checks.get('profile_time') or 0:.3g}",
    }.get(out, entry.get("failure_text", ""))
    if out == "non-finite" and not entry.get("failure_text") and checks.get("nonfinite_time") is not None:
        detail = f"in the snapshot at t = {checks['nonfinite_time']:.3g}"
    if out == "stable":
        period = entry.get("period_rel_error")
        detail = f"period error {100 * period:+.2g} %" if period is not None else ""
        if checks.get("profile_error_last") is not None:  # the tank: its physics, stable runs only
            detail = (f"u_max / a {checks['spurious_mach_max']:.2g}, p error "
                      f"{100 * checks['profile_error_last']:.2g} % (max {100 * checks['profile_error_max']:.2g} %)")
    return f"**{out}** {detail}".strip() + (f" (+ {', '.join(entry['reasons'][1:])})" if len(entry['reasons']) > 1 else "")


def markdown(record):
    """The markdown summary: criteria, then one table per axis with the methods side by side."""
    methods = record["methods"]
    lines = [f"# Stability at the extremes ({'quick' if record['quick'] else 'full'})", "",
             f"Command: `{record['command']}`; git {record['git'][:10]}; {record['machine']['cpu']}.", "",
             "Base case: " + ", ".join(f"{k} = {v:g}" for k, v in record["drop_base"].items()) +
             " (oscillating drop); sound wave " + ", ".join(f"{k} = {v:g}" for k, v in record["sound_base"].items()) +
             ("; hydrostatic tank " + ", ".join(f"{k} = {v:g}" for k, v in record["tank_base"].items())
              if "tank_base" in record else "") + ". One axis varies at a time.", ""]
    for m in record.get("merged_from", []):  # rows kept by --merge from earlier sweeps
        lines += [f"Rows of {', '.join(m['axes'])} from `{m['command']}` (git {m['git'][:10]}; "
                  f"{m['machine']['cpu']}).", ""]
    lines += ["Classification (first reason shown, further ones in brackets):", ""]
    lines += [f"- {k}: {v}" for k, v in record["criteria"].items()]
    by_key = {(e["method"], e["axis"], e["value"]): e for e in record["runs"]}
    for name in record["axes"]:
        values = sorted({e["value"] for e in record["runs"] if e["axis"] == name})
        if not values:
            continue
        lines += ["", f"## {AXES[name].label}", "", "| value | " + " | ".join(m.upper() for m in methods) +
                  " | steps | CPU s |", "|---|" + "---|" * (len(methods) + 2)]
        for v in values:
            entries = [by_key.get((m, name, v)) for m in methods]
            first = next(e for e in entries if e)
            steps = " / ".join(str(e["steps"]) if e and e.get("steps") is not None else "-" for e in entries)
            cpu = " / ".join(f"{e['cpu_seconds']:.1f}" if e and e.get("cpu_seconds") is not None else "-"
                             for e in entries)
            lines.append(f"| {value_text(name, first)} | " + " | ".join(cell_text(e) for e in entries) +
                         f" | {steps} | {cpu} |")
    failed = [e for e in record["runs"] if e["status"] != "ok"]
    if failed:
        lines += ["", "## Failed runs: what the engine said, and the outputs", "",
                  "| method | axis | value | status | engine message | outputs intact |", "|---|---|---|---|---|---|"]
        for e in failed:
            intact = (e.get("outputs") or {}).get("intact")
            n = (e.get("outputs") or {}).get("snapshots")
            lines.append(f"| {e['method']} | {e['axis']} | {e['value']:g} | {e['status']} | "
                         f"{(e['failure'] or {}).get('message') or ''} | {intact} ({n} snapshots) |")
    lines += ["", "Maps: " + ", ".join(f"stability_map_{m}.png" for m in methods), ""]
    return "\n".join(lines)


def map_figure(record, method, path):
    """Draw one method's map: a row per axis, a cell per value coloured by the outcome, the base
    case's value framed."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Patch, Rectangle

    rows = [a for a in record["axes"] if any(e["axis"] == a for e in record["runs"])]
    width = max(len({e["value"] for e in record["runs"] if e["axis"] == a}) for a in rows) if rows else 1
    fig, ax = plt.subplots(figsize=(3.5 + 1.1 * width, 1.2 + 0.55 * len(rows)))
    for r, name in enumerate(rows):
        axis = AXES[name]
        base = record.get(f"{axis.scene}_base", {}).get(axis.knob)
        entries = sorted((e for e in record["runs"] if e["axis"] == name and e["method"] == method),
                         key=lambda e: e["value"])
        for c, e in enumerate(entries):
            framed = e["value"] == base
            ax.add_patch(Rectangle((c, -r - 1), 1, 1, facecolor=REASONS[e["outcome"]],
                                   edgecolor="black" if framed else "white", linewidth=2 if framed else 1))
            colour = "white" if e["outcome"] in ("non-finite", "time-step collapse", "engine error") else "black"
            ax.text(c + 0.5, -r - 0.5, value_text(name, e).replace(" (", "\n("), ha="center", va="center",
                    fontsize=6.5, color=colour)
    ax.set_xlim(0, width)
    ax.set_ylim(-len(rows), 0)
    ax.set_yticks([-r - 0.5 for r in range(len(rows))])
    ax.set_yticklabels([AXES[a].label for a in rows], fontsize=8)
    ax.set_xticks([])
    used = {e["outcome"] for e in record["runs"] if e["method"] == method}
    ax.legend(handles=[Patch(color=col, label=name) for name, col in REASONS.items() if name in used],
              loc="upper center", bbox_to_anchor=(0.5, -0.02), ncol=4, fontsize=7, frameon=False)
    ax.set_title(f"{method.upper()}: outcome per value, one axis at a time (base framed)", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def criteria():
    """The classification thresholds as the report prints them."""
    return {
        "non-finite": "the engine stopped on a non-finite value (its message: step, particle ID, quantity)",
        "time-step collapse": f"dt below MinSizeTimestep = {DT_FLOOR_FACTOR:g} x the estimated initial step, "
                              f"or stopped by the wall cap with the last dt below {DT_SLOW_FACTOR:g} x the first",
        "engine error": "any other non-zero exit",
        "timeout": f"stopped by the wall cap ({WALL_CAP_FACTOR:g} x the estimate + {WALL_CAP_MIN:g} s), dt not collapsed",
        "interpenetration": f">= max(1, {INTRUDED_FRACTION:g} x smaller phase) particles with >= "
                            f"{100 * INTRUDED_SHARE:g} % of their kernel neighbours in the other phase",
        "kinetic-energy growth": f"sound wave: peak KE > {KE_GROWTH_FACTOR:g} x KE(0); drop: peak KE of the second "
                                 f"half > {KE_GROWTH_FACTOR:g} x peak KE of the first quarter (which holds the release "
                                 "of the lattice drop's excess surface energy; no forcing in the scenes)",
        "clumping": f"> {100 * PAIRED_FRACTION:g} % of particles with a neighbour closer than {PAIR_DISTANCE:g} (m/rho)^(1/d)",
        "compressibility": f"volume sum(m/rho) of a phase off its initial value by > {100 * VOLUME_CHANGE:g} %",
        "wall penetration": f"tank: >= {ESCAPED_PARTICLES} fluid particle(s) past a wall surface at some snapshot",
        "spurious flow": f"tank (at rest): the largest fluid speed over its phase's sound speed > "
                         f"{SPURIOUS_MACH:g} at some snapshot (dynamic pressure 1 % of the phase's hydrostatic "
                         "difference)",
        "pressure-profile error": f"tank: RMS of p - p_exact (the Tait profile) over the fluid > "
                                  f"{100 * PRESSURE_PROFILE_ERROR:g} % of the exact bottom-to-top difference "
                                  "at some snapshot",
        "walls": "wall particles (WallFlag 1) are left out of every check",
    }
