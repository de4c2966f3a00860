"""The report's tables: the verdict (key metric per run, cost, a sentence, flags), the cost and
the metrics side by side, in Markdown or HTML."""

import html

VERDICT_METRICS = {
    "shear_wave": ("decay_rate_rel_error", "decay-rate error against nu k^2", True),
    "sound_wave": ("l1_error", "L1 velocity error against the linear wave", True),
    "square_droplet": ("pressure_jump_rel_error", "pressure-jump error against Laplace's sigma/R", True),
    "oscillating_droplet": ("period_rel_error", "period error against the exact linear normal mode "
                            "(analysis.normal_modes)", True),
    "poiseuille": ("profile_l2_error", "relative L2 error of the steady channel profile against the series solution",
                   True),
    "hydrostatic": ("pressure_profile_error", "RMS pressure error against the exact hydrostatic Tait profile, relative "
                    "to the tank's pressure difference", True),
    "wall_drop": ("contact_angle_error_deg", "contact-angle error against the neutral 90 degrees, in degrees "
                  "(lower is better)", False),
    "dam_break": ("front_position_error", "largest relative error of the surge front against Martin & Moyce "
                  "(1952), T <= 3", True),
    "kh_jet": ("uy_noise_gas_final", "gas u_y noise about its smoothed field at the end, m/s (no analytic "
               "reference: lower is cleaner)", False),
}
"""Scene -> (metrics.json key, what it measures against what, whether it is a relative error)."""
VALIDITY = {
    "oscillating_droplet": (3600, "below 3600 particles the lattice drop's staircase interface releases more "
                                  "energy than the n = 2 mode holds: no period measurement"),
}
"""Scene -> (least particles for a valid measurement, why)."""
CORE_SHARE_MIN = 0.8
"""A run whose CPU seconds are below this share of wall seconds x ranks did not get its cores."""
LOAD_PER_CORE_MAX = 1.0
"""Load average per core above which the report warns that timings were taken on a loaded machine."""
COST_KEYS = ("n_particles", "nranks", "steps", "particle_updates", "wall_seconds", "cpu_seconds",
             "max_rss_bytes", "updates_per_cpu_second")
"""run_summary.json figures shown in the cost table (not repeated among the metrics)."""
SETUP_KEYS = ("scene", "method", "dims", "N", "hdx", "kernel", "tmax", "executable", "config_flags",
              "label", "figure", "options")
"""metrics.json keys that describe the run rather than measure it."""


def fmt(value):
    """Return a table cell for value: numbers to 4 significant digits."""
    if value is None:
        return "–"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return f"{value:.4g}"
    return str(value)


def is_scalar(value):
    """Return True for numbers, strings, booleans and None."""
    return value is None or isinstance(value, (int, float, str, bool))


def cost_table(runs):
    """Return (header, rows) of the cost table."""
    header = ["run", "status", "ranks", "particles", "steps", "particle updates", "wall s", "CPU s",
              "updates per core-second", "peak memory MiB"]
    rows = []
    for run in runs:
        m = run["metrics"] or {}
        rss = m.get("max_rss_bytes")
        rows.append([run["label"], run["status"] + (" (reused)" if run.get("reused") else ""), m.get("nranks"),
                     m.get("n_particles"), m.get("steps"), m.get("particle_updates"), m.get("wall_seconds"),
                     m.get("cpu_seconds"), m.get("updates_per_cpu_second"),
                     rss / 2**20 if rss else None])
    return header, rows


def metrics_table(runs):
    """Return (header, rows): every top-level scalar metric (not cost, not setup), one column per run."""
    keys = []
    for run in runs:
        for key, value in (run["metrics"] or {}).items():
            if key in COST_KEYS or key in SETUP_KEYS or not is_scalar(value) or key in keys:
                continue
            keys.append(key)
    header = ["metric"] + [run["label"] for run in runs]
    rows = [[key] + [(run["metrics"] or {}).get(key) for run in runs] for key in keys]
    return header, rows


def markdown_table(header, rows):
    """Return a markdown table."""
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(fmt(v) for v in row) + " |" for row in rows]
    return "\n".join(lines)


def html_table(header, rows):
    """Return an HTML table."""
    head = "".join(f"<th>{html.escape(str(h))}</th>" for h in header)
    body = "".join("<tr>" + "".join(f"<td>{html.escape(fmt(v))}</td>" for v in row) + "</tr>" for row in rows)
    return f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def core_share(metrics):
    """CPU seconds / (wall seconds x ranks) of a run: about 1 when it had its cores to itself."""
    cpu, wall, ranks = (metrics or {}).get("cpu_seconds"), (metrics or {}).get("wall_seconds"), \
        (metrics or {}).get("nranks")
    if not cpu or not wall or not ranks:
        return None
    return cpu / (wall * ranks)


def run_flags(scene, metrics):
    """Return the warnings on one run: below the scene's validity limit, or timed without its cores."""
    flags = []
    limit = VALIDITY.get(scene)
    n = (metrics or {}).get("n_particles")
    if limit and n and n < limit[0]:
        flags.append(f"{n} particles: {limit[1]}")
    share = core_share(metrics)
    if share is not None and share < CORE_SHARE_MIN:
        flags.append(f"timed on a loaded machine: the run got {100 * share:.0f} % of its cores "
                     "(CPU s / (wall s x ranks)), so its wall time and rate are not its own")
    return flags


def load_warning(record):
    """Return a sentence when the 1-minute load average per core exceeded LOAD_PER_CORE_MAX as the
    runs started, else "". The 5- and 15-minute averages are printed with it but do not raise it:
    they remember jobs that had ended before the runs began. Whether a run then got its cores is
    its own CPU share (run_flags), flagged per run in the verdict."""
    machine = record.get("machine") or {}
    load, cores = machine.get("load_average"), machine.get("cores")
    if not load or not cores or load[0] / cores <= LOAD_PER_CORE_MAX:
        return ""
    return (f"The machine was loaded when the runs started: load average {', '.join(f'{v:.2f}' for v in load)} "
            f"(1, 5, 15 min) on {cores} cores, above {LOAD_PER_CORE_MAX:g} per core over the last minute; wall "
            "times and rates may be slower than the code's, and a run that did not get its cores is flagged "
            "in the verdict.")


def _value_text(value, relative):
    """A verdict cell: a relative error in percent, or the number."""
    if not isinstance(value, (int, float)) or isinstance(value, bool):
        return "–"
    return f"{100 * value:+.2f} %" if relative else f"{value:.3g}"


def verdict_rows(record):
    """Return (header, rows) of the verdict: per run, the scene's key error, the cost, a sentence, flags."""
    header = ["scene: key metric", "run", "value", "CPU s", "updates per core-second", "verdict", "flags"]
    rows = []
    for block in record["blocks"]:
        if block.get("skipped"):
            continue
        scene = block["scene"]
        key, what, relative = VERDICT_METRICS.get(scene, (None, "no key metric defined for this scene", False))
        runs = block["runs"]
        scored = [(abs(r["metrics"][key]), r) for r in runs
                  if key and r["status"] == "ok" and isinstance((r["metrics"] or {}).get(key), (int, float))]
        best = min(scored, key=lambda x: x[0]) if scored else None
        for run in runs:
            m = run["metrics"] or {}
            value = m.get(key) if key else None
            cpu = m.get("cpu_seconds")
            if run["status"] != "ok":
                sentence = "failed: " + (run["error"].strip().splitlines() or ["(no message)"])[0][:160]
            elif not isinstance(value, (int, float)):
                sentence = f"no {key} (see the analysis error below)" if key else "no key metric"
            elif len(scored) == 1:
                sentence = "the only run with this metric"
            elif run is best[1]:
                sentence = f"smallest {'error' if relative else 'value'} of the {scene} runs"
            else:
                ratio = abs(value) / best[0] if best[0] > 0 else float("inf")
                best_cpu = (best[1]["metrics"] or {}).get("cpu_seconds")
                cost = f", at {cpu / best_cpu:.2g}x its CPU seconds" if cpu and best_cpu else ""
                sentence = f"{ratio:.2g}x the {'error' if relative else 'value'} of {best[1]['label']}{cost}"
            first = run is runs[0]
            rows.append([(f"{scene}: {what}" if key else scene) if first else "", run["label"], _value_text(value, relative), cpu,
                         m.get("updates_per_cpu_second"), sentence, "; ".join(run_flags(scene, m)) or None])
    return header, rows


def scene_verdicts(record):
    """Return [(block name, (title, header, rows))]: the scene tables titled 'Verdict ...' (for example
    the KH jet's judgement of the paper's claims), shown with the verdict at the top of the report."""
    return [(block["name"], table) for block in record["blocks"] if not block.get("skipped")
            for table in block.get("tables", []) if table[0].startswith("Verdict")]
