"""The comparison report: DIR/report.md and a self-contained DIR/report.html (figures embedded).

Read in this order: the verdict (one row per run: the scene's key error against its
reference, the cost, a sentence comparing it with the block's other runs, and flags for runs
below a scene's validity limit or timed on a loaded machine), then per scene the figures,
the cost (steps, particle updates, CPU-seconds, updates per core-second, peak memory, from
each run's output/run_summary.json: whole runs, parts before a restart included), the
scene's own tables, every run's scalar metrics side by side, the IC files, and what
reproduces it (the commands, each method's Config.sh, each run's parameter file); the git
revision and the machine last. Paths under the repository are written relative to it, so a
committed report carries no machine's folders.

Command line: python -m benchmarks.report DIR   (re-renders DIR/comparison.json)
"""

import base64
import html
import json
import os
import platform
import re
import subprocess
import sys

from .run_setup import REPO_ROOT

VERDICT_METRICS = {
    "shear_wave": ("decay_rate_rel_error", "decay-rate error against nu k^2", True),
    "sound_wave": ("l1_error", "L1 velocity error against the linear wave", True),
    "square_droplet": ("pressure_jump_rel_error", "pressure-jump error against Laplace's sigma/R", True),
    "oscillating_droplet": ("period_rel_error", "period error against the exact linear normal mode "
                            "(analysis.normal_modes)", True),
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
KE_NOTES = {
    "oscillating_droplet": "The drop's early peak above E_kin(0) is the IC relaxing, not the n = 2 mode: the lattice "
                           "drop's staircase interface turns surface energy into particle motion within a few hundredths "
                           "of a period (below about 3600 particles more than the mode holds, README 'What the "
                           "methods do'); the period fit starts after it.",
}
"""Scene -> what its kinetic-energy curve shows besides dissipation (added to the figure's caption)."""
TIME_UNITS = {"kh_jet": ("ms", 1e3)}
"""Scene -> (time unit, factor from code time) of its figures; other scenes use code time."""

COST_KEYS = ("n_particles", "nranks", "steps", "particle_updates", "wall_seconds", "cpu_seconds",
             "max_rss_bytes", "updates_per_cpu_second")
"""run_summary.json figures shown in the cost table (not repeated among the metrics)."""
SETUP_KEYS = ("scene", "method", "dims", "N", "hdx", "kernel", "tmax", "executable", "config_flags",
              "label", "figure", "options")
"""metrics.json keys that describe the run rather than measure it."""


# ---------------------------------------------------------------- provenance

def _output(cmd, cwd=None):
    """Return the stripped stdout of cmd, or "" if it fails."""
    try:
        return subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=30).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return ""


def git_info(root=REPO_ROOT):
    """Return the git revision, whether the tree is dirty, and the changed paths."""
    status = _output(["git", "status", "--porcelain"], cwd=root)
    changed = [line[3:] for line in status.splitlines() if line.strip()]
    return {"revision": _output(["git", "rev-parse", "HEAD"], cwd=root) or "unknown",
            "describe": _output(["git", "describe", "--always", "--dirty"], cwd=root),
            "dirty": bool(changed), "changed": changed}


def _cpu_model():
    """Return the CPU model name from /proc/cpuinfo (or platform.processor())."""
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor()


def _memory_gib():
    """Return MemTotal in GiB (None if unknown)."""
    try:
        with open("/proc/meminfo") as f:
            for line in f:
                if line.startswith("MemTotal"):
                    return round(int(line.split()[1]) / 2**20, 1)
    except OSError:
        pass
    return None


def machine_info():
    """Return the host, OS, CPU, core count, memory, load, MPI, compiler and Python versions."""
    return {"host": platform.node(), "os": platform.platform(), "cpu": _cpu_model(),
            "cores": os.cpu_count(), "memory_gib": _memory_gib(),
            "load_average": list(os.getloadavg()) if hasattr(os, "getloadavg") else None,
            "mpirun": (_output(["mpirun", "--version"]).splitlines() or [""])[0],
            "mpicc": (_output(["mpicc", "--version"]).splitlines() or [""])[0],
            "python": sys.version.split()[0]}


# ---------------------------------------------------------------- a figure every scene gets

def fig_kinetic_energy(runs, path):
    """Draw E_kin(t)/E_kin(0) from each run's conservation.txt into path; return (caption, path).

    runs: list of (label, outdir, metrics)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from analysis.snapshot import read_conservation

    scenes = {(m or {}).get("scene") for _, _, m in runs}
    unit, factor = next((TIME_UNITS[s] for s in scenes if s in TIME_UNITS), ("code units", 1.0))
    fig, ax = plt.subplots(figsize=(6.0, 3.6))
    peaks = []
    for label, outdir, _ in runs:
        try:
            table = read_conservation(outdir)
        except (OSError, ValueError):
            continue
        e = table["kinetic_energy"]
        if len(e) and e[0] > 0:
            ax.plot(table["time"] * factor, e / e[0], label=label, lw=1.2)
            k = int(e.argmax())
            if e[k] > 1.05 * e[0]:
                peaks.append(f"{label}: {e[k] / e[0]:.2g} E_kin(0) at t = {table['time'][k] * factor:.3g}")
    ax.set_xlabel(f"t ({unit})")
    ax.set_ylabel(r"$E_{kin}(t) / E_{kin}(0)$")
    ax.grid(alpha=0.3)
    if ax.lines:
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    caption = (f"Total kinetic energy against time in {unit} (conservation.txt, every step): what falls is "
               "dissipated by viscosity and the scheme.")
    if peaks:
        caption += " Peak above the start: " + "; ".join(peaks) + "."
    notes = [KE_NOTES[s] for s in sorted(s for s in scenes if s in KE_NOTES)]
    return (" ".join([caption] + notes), path)


# ---------------------------------------------------------------- tables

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


# ---------------------------------------------------------------- the verdict and its flags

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
    """Return a sentence when the load average per core exceeded LOAD_PER_CORE_MAX as the runs started, else ""."""
    machine = record.get("machine") or {}
    load, cores = machine.get("load_average"), machine.get("cores")
    if not load or not cores or max(load) / cores <= LOAD_PER_CORE_MAX:
        return ""
    return (f"The machine was loaded when the runs started: load average {', '.join(f'{v:.2f}' for v in load)} "
            f"(1, 5, 15 min) on {cores} cores, above {LOAD_PER_CORE_MAX:g} per core; wall times and rates "
            "are slower than the code's, and the runs flagged in the verdict did not get their cores.")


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


def _whole_run_command(run):
    """Return (command, note): a resumed run's command is shown as the fresh one, with a note."""
    command = run["command"]
    if command.endswith(" 1"):
        return command[:-2], " (run in parts: cut short and resumed from its restart files, `... 1`)"
    return command, ""


def _took(record):
    """The sentence on the comparison's time, separating this invocation from the runs' whole cost."""
    runs = [r for b in record["blocks"] if not b.get("skipped") for r in b["runs"]]
    wall = sum(((r["metrics"] or {}).get("wall_seconds") or 0.0) for r in runs)
    parts = any(r.get("reused") or r["command"].endswith(" 1") for r in runs)
    text = f"Started {record['started']}; this invocation took {record.get('seconds', 0):.0f} s"
    if parts:
        text += (f"; some runs were reused or resumed from an earlier invocation, and the runs' whole wall "
                 f"time (every part) is {wall:.0f} s")
    return text + "."


def relative_paths(text, record):
    """Return text with the repository's absolute folder (here and where the runs ran) removed:
    paths read relative to the repository root."""
    roots = {REPO_ROOT}
    work = record.get("work_dir") or ""
    if "/benchmarks/results" in work:
        roots.add(work.split("/benchmarks/results")[0])
    for root in sorted(roots, key=len, reverse=True):
        if root and root != "/":
            root = root.rstrip("/")
            text = text.replace(root + "/", "")
            text = re.sub(re.escape(root) + r"(?![\w.-])", ".", text)  # the root itself: make -C .
    return text


# ---------------------------------------------------------------- the document

def _physics(block):
    """Return the optional physics the block's builds switch on (and a switched-off surface tension)."""
    flags = set()
    for b in block["builds"].values():
        flags.update(line.strip() for line in b["config_text"].splitlines())
    on = [f for f in ("VISCOSITY", "SURFACE_TENSION") if f in flags]
    text = "Config.sh physics: " + (", ".join(on) if on else "none beyond the method")
    if not block["surface_tension"]:
        text += " (surface tension switched OFF: a development option)"
    return text


def _ic_lines(block):
    """Return the markdown lines on the block's IC files."""
    lines = ["Every method of one (N, h/dx) reads the very same IC file (InitCondFile below). "
             "SmoothingLength in the IC is the kernel support H = gamma_K (h/dx) dx, so runs at "
             "another h/dx read their own IC, whose positions, velocities, masses, phases and IDs "
             "are identical (checked: 'same particles' below).", ""]
    for ic in block["ics"]:
        same = ic.get("same_as_first_but_h")
        lines.append(f"- N = {ic['N']}, h/dx = {ic['hdx']:g}: `{ic['path']}`, {ic['n_particles']} particles, "
                     f"H = {ic['smoothing_length']:.4g}, sha256 `{ic['sha256'][:16]}…`"
                     + ("" if same is None else f", same particles as the first IC of this N: {fmt(same)}"))
    return lines


def _run_failures(block):
    """Return markdown lines on failed runs and failed analyses."""
    lines = []
    for run in block["runs"]:
        if run["status"] != "ok":
            lines += [f"**{run['label']} failed**:", "", "```", run["error"].strip()[-3000:], "```", ""]
        if run.get("analysis_error"):
            lines += [f"**{run['label']}: analysis failed**: `{run['analysis_error']}`", ""]
    return lines


def render_markdown(record, out_dir):
    """Return report.md's text."""
    md = ["# mfmsph comparison report", ""]
    md += [f"Command: `{record['command']}`" if record.get("command") else "", "",
           _took(record) + f" Snapshots and full logs: `{record['work_dir']}` (not part of the report).", ""]
    md += ["## Verdict", "", markdown_table(*verdict_rows(record)), ""]
    for name, (title, header, rows) in scene_verdicts(record):
        md += [f"### {name}: {title}", "", markdown_table(header, rows), ""]
    warning = load_warning(record)
    if warning:
        md += [f"**Warning:** {warning}", ""]
    for block in record["blocks"]:
        md += [f"## {block['name']}", ""]
        if block.get("skipped"):
            md += [f"Skipped: {block['skipped']}.", ""]
            continue
        md += [f"Scene `{block['scene']}`, {block['dims']}D, t_max = {block['tmax']:g}, kernel "
               f"{block['kernel']}, {block['nranks']} MPI rank(s) per run, {_physics(block)}"
               + (f", options {block['options']}" if block["options"] else "") + ".", ""]
        md += _run_failures(block)
        md += ["### Figures", ""]
        for caption, path in block["figures"]:
            md += [f"![{caption}]({path})" if path else "", "", f"*{caption}*", ""]
        if block.get("run_figures"):
            md += ["Each run's own figure:", "", " ".join(f"![{c}]({p})" for c, p in block["run_figures"]), "",
                   "*" + "; ".join(c for c, _ in block["run_figures"]) + "*", ""]
        md += ["### Cost (whole runs)", "", markdown_table(*cost_table(block["runs"])), ""]
        for title, header, rows in (t for t in block["tables"] if not t[0].startswith("Verdict")):
            md += [f"### {title}", "", markdown_table(header, rows), ""]
        md += ["### Metrics (metrics.json of each run)", "", markdown_table(*metrics_table(block["runs"])), ""]
        md += ["### Initial conditions", ""] + _ic_lines(block) + [""]
        md += ["### Reproduce", "", "Builds:", ""]
        for method, b in block["builds"].items():
            md += [f"- {method}: `{b['command']}` (binary sha256 `{b['sha256'][:16]}…`"
                   + (", the copy the earlier runs used" if b.get("reused") else "") + ")", "", "```",
                   b["config_text"].rstrip(), "```", ""]
        md += ["Runs:", ""]
        for run in block["runs"]:
            command, note = _whole_run_command(run)
            md += [f"- {run['label']}: `{command}`{note}; files kept in "
                   f"`{block['name']}/runs/{run['slug']}/`", "", "```", run["params_text"].rstrip(), "```", ""]
    md += _provenance_md(record)
    return relative_paths("\n".join(md) + "\n", record)


def _provenance_md(record):
    """Return the markdown lines on git and the machine."""
    git, machine = record["git"], record["machine"]
    lines = ["## Revision and machine", "",
             f"- git revision `{git['revision']}` ({git['describe']})"
             + (f", working tree dirty: {len(git['changed'])} changed path(s): "
                + ", ".join(f"`{p}`" for p in git["changed"][:40]) if git["dirty"] else ", clean"), ""]
    lines += [f"- {key}: {fmt(value)}" for key, value in machine.items()]
    return lines + [""]


def _embed(path):
    """Return an <img> tag with the PNG at path embedded as base64."""
    with open(path, "rb") as f:
        data = base64.b64encode(f.read()).decode()
    return f'<img src="data:image/png;base64,{data}" alt="">'


CSS = """body{font-family:sans-serif;max-width:1400px;margin:2em auto;padding:0 1em;color:#222}
table{border-collapse:collapse;margin:.5em 0 1.5em;font-size:90%}td,th{border:1px solid #bbb;padding:3px 7px;
text-align:right}th{background:#eee}td:first-child,th:first-child{text-align:left}
pre{background:#f6f6f6;padding:.6em;overflow-x:auto;font-size:85%}img{max-width:100%}
figure{margin:1em 0 2em}table.figs td{border:none;vertical-align:top}figcaption{font-style:italic;font-size:90%}.fail{color:#a00}"""


def render_html(record, out_dir):
    """Return report.html's text (self-contained: CSS inline, figures as data URIs)."""
    e = html.escape
    images = []

    def embed(path):
        """A placeholder for the figure at path (filled in after the paths are made relative)."""
        images.append(_embed(path))
        return f"@@figure{len(images) - 1}@@"

    h = [f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>mfmsph comparison</title>"
         f"<style>{CSS}</style></head><body><h1>mfmsph comparison report</h1>"]
    if record.get("command"):
        h.append(f"<p>Command: <code>{e(record['command'])}</code></p>")
    h.append(f"<p>{e(_took(record))} Snapshots and full logs: <code>{e(record['work_dir'])}</code> (not part of "
             "the report).</p>")
    h.append("<h2>Verdict</h2>" + html_table(*verdict_rows(record)))
    for name, (title, header, rows) in scene_verdicts(record):
        h.append(f"<h3>{e(name)}: {e(title)}</h3>" + html_table(header, rows))
    warning = load_warning(record)
    if warning:
        h.append(f"<p class='fail'><b>Warning:</b> {e(warning)}</p>")
    for block in record["blocks"]:
        h.append(f"<h2>{e(block['name'])}</h2>")
        if block.get("skipped"):
            h.append(f"<p class='fail'>Skipped: {e(block['skipped'])}.</p>")
            continue
        h.append(f"<p>Scene <code>{e(block['scene'])}</code>, {block['dims']}D, t_max = {block['tmax']:g}, kernel "
                 f"{block['kernel']}, {block['nranks']} MPI rank(s) per run, {e(_physics(block))}"
                 + (f", options {e(str(block['options']))}" if block["options"] else "") + ".</p>")
        if block.get("scene_doc"):
            h.append(f"<details><summary>About the scene</summary><pre>{e(block['scene_doc'])}</pre></details>")
        for run in block["runs"]:
            if run["status"] != "ok":
                h.append(f"<p class='fail'>{e(run['label'])} failed:</p><pre>{e(run['error'].strip()[-3000:])}</pre>")
            if run.get("analysis_error"):
                h.append(f"<p class='fail'>{e(run['label'])}: analysis failed: {e(run['analysis_error'])}</p>")
        h.append("<h3>Figures</h3>")
        for caption, path in block["figures"]:
            full = os.path.join(out_dir, path) if path else None
            img = embed(full) if full and os.path.exists(full) else ""
            h.append(f"<figure>{img}<figcaption>{e(caption)}</figcaption></figure>")
        if block.get("run_figures"):
            cells = "".join(f"<td><figure>{embed(os.path.join(out_dir, p))}<figcaption>{e(c)}</figcaption></figure></td>"
                            for c, p in block["run_figures"] if os.path.exists(os.path.join(out_dir, p)))
            h.append(f"<p>Each run's own figure, side by side:</p><table class='figs'><tr>{cells}</tr></table>")
        h.append("<h3>Cost (whole runs)</h3>" + html_table(*cost_table(block["runs"])))
        for title, header, rows in (t for t in block["tables"] if not t[0].startswith("Verdict")):
            h.append(f"<h3>{e(title)}</h3>" + html_table(header, rows))
        h.append("<h3>Metrics (metrics.json of each run)</h3>" + html_table(*metrics_table(block["runs"])))
        ic_md = _ic_lines(block)
        h.append(f"<h3>Initial conditions</h3><p>{e(ic_md[0])}</p><ul>"
                 + "".join(f"<li>{e(line[2:])}</li>" for line in ic_md[2:]) + "</ul>")
        h.append("<h3>Reproduce</h3>")
        for method, b in block["builds"].items():
            h.append(f"<p>{e(method)}: <code>{e(b['command'])}</code> (binary sha256 <code>{e(b['sha256'][:16])}…</code>)"
                     f"</p><pre>{e(b['config_text'])}</pre>")
        for run in block["runs"]:
            command, note = _whole_run_command(run)
            h.append(f"<details><summary>{e(run['label'])}: <code>{e(command)}</code>{e(note)}</summary>"
                     f"<pre>{e(run['params_text'])}</pre></details>")
    git = record["git"]
    h.append("<h2>Revision and machine</h2><ul>")
    h.append(f"<li>git revision <code>{e(git['revision'])}</code> ({e(git['describe'])})"
             + (f", working tree dirty: {len(git['changed'])} changed path(s): "
                + e(", ".join(git["changed"][:40])) if git["dirty"] else ", clean") + "</li>")
    h += [f"<li>{e(k)}: {e(fmt(v))}</li>" for k, v in record["machine"].items()]
    h.append("</ul></body></html>")
    text = relative_paths("\n".join(h) + "\n", record)
    for k, img in enumerate(images):
        text = text.replace(f"@@figure{k}@@", img)
    return text


def write_report(out_dir, record):
    """Write out_dir/report.md and out_dir/report.html from a comparison record; return their paths."""
    md_path, html_path = os.path.join(out_dir, "report.md"), os.path.join(out_dir, "report.html")
    with open(md_path, "w") as f:
        f.write(render_markdown(record, out_dir))
    with open(html_path, "w") as f:
        f.write(render_html(record, out_dir))
    return md_path, html_path


def main(argv=None):
    """Re-render DIR/report.md and DIR/report.html from DIR/comparison.json."""
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) != 1:
        print("usage: python -m benchmarks.report DIR", file=sys.stderr)
        return 2
    with open(os.path.join(argv[0], "comparison.json")) as f:
        record = json.load(f)
    for path in write_report(argv[0], record):
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
