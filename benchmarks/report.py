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

import json
import os
import sys

from .report_figures import fig_kinetic_energy  # noqa: F401 - the figure every comparison gets
from .report_html import render_html
from .report_markdown import render_markdown
from .report_tables import markdown_table, verdict_rows  # noqa: F401 - the report's tables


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
