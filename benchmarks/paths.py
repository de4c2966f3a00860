"""Where results and runs live: the one place for the benchmark commands' folders.

Reports (small, committed) go to benchmarks/results/<name>/; the runs behind them (snapshots,
logs; git-ignored) to benchmarks/results/runs/...:
  run       benchmarks/results/runs/<scene>_<method>_<dims>d_N<N>
  compare   benchmarks/results/runs/compare/<report folder relative to benchmarks/results>
  sweep     benchmarks/results/runs/<sweep name>
  tradeoff, stability   benchmarks/results/runs/<report folder relative to results, '/' as '_'>
A report folder outside benchmarks/results keeps its runs in <report folder>/runs. The
schemes are those the committed results and the runs in progress were made with.

Committed reports carry no machine paths: `portable` writes a path relative to the
repository root (or to a given folder) before it goes into a JSON, Markdown or HTML file.
"""

import os
import re

PACKAGE_DIR = os.path.dirname(os.path.abspath(__file__))
"""Folder of the benchmarks package."""
REPO_ROOT = os.path.dirname(PACKAGE_DIR)
"""Repository root (holds the Makefile)."""
RESULTS_DIR = os.path.join(PACKAGE_DIR, "results")
"""benchmarks/results: committed reports; its runs/ subfolder (snapshots) is git-ignored."""
RUNS_DIR = os.path.join(RESULTS_DIR, "runs")
"""benchmarks/results/runs: the git-ignored work folders."""


def default_run_dir(scene, method, dims, n):
    """Return benchmarks/results/runs/<scene>_<method>_<dims>d_N<n> (absolute): `run`'s folder."""
    return os.path.join(RUNS_DIR, f"{scene}_{method}_{dims}d_N{n}")


def _under_results(path):
    """Return path relative to benchmarks/results when it lies strictly inside it, else None."""
    rel = os.path.relpath(os.path.abspath(path), RESULTS_DIR)
    return None if rel == "." or rel.startswith("..") else rel


def compare_work_dir(out_dir, work=None):
    """Return the folder of a comparison's runs: `work` if given, benchmarks/results/runs/compare/<rel>
    for a report folder under benchmarks/results, else out_dir/runs."""
    if work:
        return os.path.abspath(work)
    rel = os.path.relpath(os.path.abspath(out_dir), RESULTS_DIR)
    if not rel.startswith(".."):
        return os.path.join(RUNS_DIR, "compare", rel)
    return os.path.join(os.path.abspath(out_dir), "runs")


def command_work_dir(out_dir):
    """Return the folder of a tradeoff or stability command's runs: benchmarks/results/runs/<rel
    with '/' as '_'> for a report folder under benchmarks/results, else out_dir/runs."""
    rel = _under_results(out_dir)
    return os.path.join(RUNS_DIR, rel.replace(os.sep, "_")) if rel else os.path.join(os.path.abspath(out_dir), "runs")


def sweep_work_dir(name, out=None):
    """Return the folder of a sweep's runs: benchmarks/results/runs/<name>, or <out>/runs for an --out folder."""
    return os.path.join(RUNS_DIR, name) if out is None else os.path.join(os.path.abspath(out), "runs")


def portable(path, base=REPO_ROOT):
    """Return `path` relative to `base` (default the repository root) when it lies inside it;
    other absolute paths come back unchanged (None stays None)."""
    if not path:
        return path
    full = os.path.abspath(path)
    rel = os.path.relpath(full, base)
    return full if rel.startswith("..") else rel


def checkout_roots(*paths, report_dir=None):
    """Return the folders to strip from a report's text, longest first: this checkout's root, that
    of any path given that lies under some checkout's benchmarks/results (where the runs ran), and
    report_dir when it lies outside the repository (its paths then read relative to it)."""
    roots = {REPO_ROOT}
    for path in paths:
        marker = os.sep + os.path.join("benchmarks", "results")
        if path and marker in path:
            roots.add(path.split(marker)[0])
    if report_dir and portable(report_dir) == os.path.abspath(report_dir):
        roots.add(os.path.abspath(report_dir))
    return sorted((r.rstrip(os.sep) for r in roots if r and r != os.sep), key=len, reverse=True)


ABSOLUTE_PATH = re.compile(r"(?:^|(?<=[\s\"'`(=:\[]))/(?:[\w.+-]+/)+[\w.+-]*")
"""An absolute path of two or more parts, after a start, space, quote, backtick, '(', '=', ':' or '['."""
DATA_URI = re.compile(r"data:[\w/+.-]+;base64,[A-Za-z0-9+/=]+")
"""An embedded figure (its base64 text is not a path)."""


def absolute_paths(text):
    """Return the absolute paths in text (a committed report must have none)."""
    return ABSOLUTE_PATH.findall(DATA_URI.sub("", text))


def strip_roots(text, roots=None):
    """Return text with the absolute repository folders removed: 'ROOT/x' becomes 'x' and ROOT
    alone '.', so the paths read relative to the repository root."""
    for root in roots or checkout_roots():
        text = text.replace(root + os.sep, "")
        text = re.sub(re.escape(root) + r"(?![\w.-])", ".", text)
    return text


def portable_json(value, roots=None, report_dir=None):
    """Return a JSON-ready value (dicts, lists, strings, numbers) with strip_roots applied to every
    string (roots default: checkout_roots of the absolute paths inside it and of report_dir)."""
    if roots is None:
        found = []
        _strings(value, found)
        roots = checkout_roots(*[s for s in found if os.path.isabs(s)], report_dir=report_dir)
    if isinstance(value, str):
        return strip_roots(value, roots)
    if isinstance(value, dict):
        return {k: portable_json(v, roots) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [portable_json(v, roots) for v in value]
    return value


def _strings(value, found):
    """Append every string inside a JSON-ready value to `found`."""
    if isinstance(value, str):
        found.append(value)
    elif isinstance(value, dict):
        for v in value.values():
            _strings(v, found)
    elif isinstance(value, (list, tuple)):
        for v in value:
            _strings(v, found)
