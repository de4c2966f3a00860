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
