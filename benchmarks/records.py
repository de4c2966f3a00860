"""The JSON record a command keeps beside each run (metrics.json, entry.json, outcome.json):
read back when the command reuses its runs, written once a run is done."""

import json
import os


def load_cached(path, reuse):
    """Return the JSON at path when reuse is set and the file exists, else None."""
    if reuse and os.path.exists(path):
        with open(path) as f:
            return json.load(f)
    return None


def save(path, record):
    """Write record to path as indented JSON (numpy scalars as floats)."""
    with open(path, "w") as f:
        json.dump(record, f, indent=2, default=float)
        f.write("\n")


def save_report(outdir, stem, result, markdown_text, indent=2):
    """A command's result as outdir/stem.json and its table as outdir/stem.md; prints the table."""
    with open(os.path.join(outdir, stem + ".json"), "w") as f:
        json.dump(result, f, indent=indent, default=float)
        f.write("\n")
    with open(os.path.join(outdir, stem + ".md"), "w") as f:
        f.write(markdown_text)
    print(markdown_text)
