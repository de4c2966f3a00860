"""report.md: the verdict first, then per scene the figures, the cost, the scene's tables, the
metrics, the ICs and what reproduces each run; the revision and machine last."""

from .paths import checkout_roots, strip_roots
from .report_tables import cost_table, fmt, load_warning, markdown_table, metrics_table, scene_verdicts, verdict_rows


def relative_paths(text, record):
    """Return text with the repository's absolute folder (here and where the runs ran) removed:
    paths read relative to the repository root."""
    return strip_roots(text, checkout_roots(record.get("work_dir") or ""))  # an older comparison.json's paths


def whole_run_command(run):
    """Return (command, note): a resumed run's command is shown as the fresh one, with a note."""
    command = run["command"]
    if command.endswith(" 1"):
        return command[:-2], " (run in parts: cut short and resumed from its restart files, `... 1`)"
    return command, ""


def took_text(record):
    """The sentence on the comparison's time, separating this invocation from the runs' whole cost."""
    runs = [r for b in record["blocks"] if not b.get("skipped") for r in b["runs"]]
    wall = sum(((r["metrics"] or {}).get("wall_seconds") or 0.0) for r in runs)
    parts = any(r.get("reused") or r["command"].endswith(" 1") for r in runs)
    text = f"Started {record['started']}; this invocation took {record.get('seconds', 0):.0f} s"
    if parts:
        text += (f"; some runs were reused or resumed from an earlier invocation, and the runs' whole wall "
                 f"time (every part) is {wall:.0f} s")
    return text + "."


def physics_text(block):
    """Return the optional physics the block's builds switch on (and a switched-off surface tension)."""
    flags = set()
    for b in block["builds"].values():
        flags.update(line.strip() for line in b["config_text"].splitlines())
    on = [f for f in ("VISCOSITY", "SURFACE_TENSION") if f in flags]
    text = "Config.sh physics: " + (", ".join(on) if on else "none beyond the method")
    if not block["surface_tension"]:
        text += " (surface tension switched OFF: a development option)"
    return text


def ic_lines(block):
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


def run_failures(block):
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
           took_text(record) + f" Snapshots and full logs: `{record['work_dir']}` (not part of the report).", ""]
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
               f"{block['kernel']}, {block['nranks']} MPI rank(s) per run, {physics_text(block)}"
               + (f", options {block['options']}" if block["options"] else "") + ".", ""]
        md += run_failures(block)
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
        md += ["### Initial conditions", ""] + ic_lines(block) + [""]
        md += ["### Reproduce", "", "Builds:", ""]
        for method, b in block["builds"].items():
            md += [f"- {method}: `{b['command']}` (binary sha256 `{b['sha256'][:16]}…`"
                   + (", the copy the earlier runs used" if b.get("reused") else "") + ")", "", "```",
                   b["config_text"].rstrip(), "```", ""]
        md += ["Runs:", ""]
        for run in block["runs"]:
            command, note = whole_run_command(run)
            md += [f"- {run['label']}: `{command}`{note}; files kept in "
                   f"`{block['name']}/runs/{run['slug']}/`", "", "```", run["params_text"].rstrip(), "```", ""]
    md += provenance_md(record)
    return relative_paths("\n".join(md) + "\n", record)


def provenance_md(record):
    """Return the markdown lines on git and the machine."""
    git, machine = record["git"], record["machine"]
    lines = ["## Revision and machine", "",
             f"- git revision `{git['revision']}` ({git['describe']})"
             + (f", working tree dirty: {len(git['changed'])} changed path(s): "
                + ", ".join(f"`{p}`" for p in git["changed"][:40]) if git["dirty"] else ", clean"), ""]
    lines += [f"- {key}: {fmt(value)}" for key, value in machine.items()]
    return lines + [""]
