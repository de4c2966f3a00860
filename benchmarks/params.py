"""Write a GIZMO-style parameter file: `Tag value` lines, lists comma-separated."""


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
