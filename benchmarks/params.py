"""Write a GIZMO-style parameter file: `Tag value` lines, lists comma-separated; and compare two
such files as the runs they describe."""

import os


def format_value(value):
    """Return `value` as the parameter file writes it (lists joined with commas)."""
    if isinstance(value, (list, tuple)):
        return ",".join(format_value(v) for v in value)
    if isinstance(value, float):
        return repr(value)
    return str(value)


def params_text(params):
    """Return the file text of the dict tag -> value, one `Tag value` line each."""
    width = max(len(tag) for tag in params)
    return "".join(f"{tag:<{width}} {format_value(v)}\n" for tag, v in params.items())


def write_params(path, params):
    """Write the dict tag -> value to `path` as a parameter file."""
    with open(path, "w") as f:
        f.write(params_text(params))


PATH_TAGS = ("InitCondFile", "OutputDir")
"""Parameter tags holding paths: the same file reached by another path (a symbolic link, a
worktree whose run folder links to this one) is the same run."""


def params_lines(text):
    """Return the parameter-file text as a dict tag -> value (paths resolved), None for None."""
    if text is None:
        return None
    tags = {}
    for line in text.splitlines():
        words = line.split(None, 1)
        if words and not words[0].startswith("%"):
            value = words[1].strip() if len(words) > 1 else ""
            tags[words[0]] = os.path.realpath(value) if words[0] in PATH_TAGS else value
    return tags


def params_differences(have, want):
    """Return the tags whose values differ between two parameter-file texts ("Tag: a -> b")."""
    a, b = params_lines(have) or {}, params_lines(want) or {}
    return [f"{t}: {a.get(t, '(none)')} -> {b.get(t, '(none)')}" for t in sorted(set(a) | set(b)) if a.get(t) != b.get(t)]


def same_params(have, want):
    """Whether two parameter-file texts are the same run's (paths compared resolved)."""
    return have is not None and params_lines(have) == params_lines(want)
