"""The trade-off's report: tradeoff.md (runs, costs to reach each error, module costs) and its
figures (error against cost per scene, the cost of reaching an error)."""

from .tradeoff_plan import MODULE_STEPS


def fmt(v, spec=".3g"):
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
            err = fmt(e["error"]) if e["status"] == "ok" else f"{e['status']}: {(e['failure'] or '')[:60]}"
            mb = e["max_rss_bytes"] / 2**20 if e["max_rss_bytes"] else None
            lines.append(f"| {e['config']} | {e['N']} | {fmt(e['n_particles'], 'd') if e['n_particles'] else '-'} | "
                         f"{e['steps'] or '-'} | {fmt(e['cpu_seconds'])} | {fmt(mb, '.1f')} | {err} |")
        labels = list(s["configs"])
        lines += ["", "Observed order p (error ~ N^-p, least squares over the runs): " +
                  ", ".join(f"{label} {fmt(c['order'], '.2f')}" for label, c in s["configs"].items()) + "."]
        if s["targets"]:
            lines += ["", "CPU seconds to reach an error (log-log along each method's Pareto front; "
                      "'<=': the cheapest run already does better; '-': not reached):", "",
                      "| error | " + " | ".join(labels) + " | cheapest |", "|---|" + "---|" * (len(labels) + 1)]
            for k, t in enumerate(s["targets"]):
                cells = []
                for label in labels:
                    r = s["configs"][label]["cost_to_reach"][k]
                    mark = "<=" if r["how"] == "cheapest run" else ""
                    cells.append(f"{mark}{fmt(r['cpu_seconds'])}")
                lines.append(f"| {t:.3g} | " + " | ".join(cells) + f" | {s['cheapest'][k]['config'] or '-'} |")
            lines += ["", "Peak memory (MB) to reach an error:", "",
                      "| error | " + " | ".join(labels) + " |", "|---|" + "---|" * len(labels)]
            for k, t in enumerate(s["targets"]):
                cells = []
                for label in labels:
                    r = s["configs"][label]["cost_to_reach"][k]
                    mb = r["max_rss_bytes"] / 2**20 if r["max_rss_bytes"] else None
                    cells.append(("<=" if r["how_memory"] == "cheapest run" else "") + fmt(mb, ".1f"))
                lines.append(f"| {t:.3g} | " + " | ".join(cells) + " |")
        lines += ["", f"Figure: pareto_{scene}.png", ""]
    if record.get("modules"):
        lines += ["## Optional modules: built out, built in idle, active", "",
                  f"Short runs ({MODULE_STEPS} acoustic steps), median of {record['repeat']}; cost relative to the "
                  "module's first row (CPU per fluid-particle update: wall particles are neighbours that are "
                  "never updated, so a walled scene pays for them per fluid update).", "",
                  "| module | variant | method | particles | walls | updates / CPU s | fluid updates / CPU s "
                  "| relative cost | record bytes | peak MB |",
                  "|---|---|---|---|---|---|---|---|---|---|"]
        for e in record["modules"]:
            mb = e["max_rss_bytes"] / 2**20 if e["max_rss_bytes"] else None
            ok = e["status"] == "ok"
            rate = fmt(e["updates_per_cpu_second"]) if ok else f"{e['status']}: {(e['failure'] or '')[:50]}"
            fluid = fmt(e.get("fluid_updates_per_cpu_second") or e["updates_per_cpu_second"]) if ok else "-"
            n, walls = e["n_particles"], e.get("n_wall_particles")
            share = f"{100 * walls / n:.0f} %" if n and walls else ("0" if walls == 0 else "-")
            lines.append(f"| {e['module']} | {e['variant']} | {e['method']} | {n or '-'} | {share} | {rate} | {fluid} | "
                         f"{fmt(e['cost_relative'], '.2f')} | {e['particle_record_bytes'] or '-'} | {fmt(mb, '.1f')} |")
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
