"""report.html: the same document as report.md, self-contained (CSS inline, figures embedded)."""

import base64
import html
import os

from .report_markdown import ic_lines, physics_text, took_text, whole_run_command, relative_paths
from .report_tables import cost_table, fmt, html_table, load_warning, metrics_table, scene_verdicts, verdict_rows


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
    h.append(f"<p>{e(took_text(record))} Snapshots and full logs: <code>{e(record['work_dir'])}</code> (not part of "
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
                 f"{block['kernel']}, {block['nranks']} MPI rank(s) per run, {e(physics_text(block))}"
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
        ic_md = ic_lines(block)
        h.append(f"<h3>Initial conditions</h3><p>{e(ic_md[0])}</p><ul>"
                 + "".join(f"<li>{e(line[2:])}</li>" for line in ic_md[2:]) + "</ul>")
        h.append("<h3>Reproduce</h3>")
        for method, b in block["builds"].items():
            h.append(f"<p>{e(method)}: <code>{e(b['command'])}</code> (binary sha256 <code>{e(b['sha256'][:16])}…</code>)"
                     f"</p><pre>{e(b['config_text'])}</pre>")
        for run in block["runs"]:
            command, note = whole_run_command(run)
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
