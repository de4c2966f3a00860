"""Read a run's parameter file (GIZMO-style `Tag value` lines, `%` comments): the one reader the
analyses, the command lines and the benchmarks share."""

import os


def parse_value(text):
    """A tag's value: a list of floats for a comma list, a float where it parses, else the text."""
    text = text.strip()
    try:
        if "," in text:
            return [float(v) for v in text.split(",")]
        return float(text)
    except ValueError:
        return text


def read_params(path, lists=False):
    """Return {tag: value} of a parameter file (values as parse_value gives them).

    lists=True: every value as a list (one entry for a single value), for per-phase tags."""
    tags = {}
    with open(path) as f:
        for line in f:
            tag, _, value = line.split("%", 1)[0].strip().partition(" ")
            if tag:
                tags[tag] = parse_value(value)
    if lists:
        tags = {k: as_list(v) for k, v in tags.items()}
    return tags


def as_list(value):
    """A value as a list: a list stays, anything else becomes a one-entry list."""
    return list(value) if isinstance(value, (list, tuple)) else [value]


def find_params(outdir):
    """Return the path of a run's params.txt, in the folder above its OutputDir (a benchmarks run
    folder) or in the OutputDir itself; None when there is none."""
    for folder in (os.path.dirname(os.path.abspath(outdir)), outdir):
        path = os.path.join(folder, "params.txt")
        if os.path.isfile(path):
            return path
    return None
