"""What the scenes with two phases and surface tension (square and oscillating drop, KH jet) share."""


def surface_tension_on(setup):
    """Return False only for a setup that switches surface tension off."""
    return bool(getattr(setup, "surface_tension", True))


def flags(setup):
    """Config.sh flags: viscosity, and surface tension unless switched off."""
    return ["VISCOSITY"] + (["SURFACE_TENSION"] if surface_tension_on(setup) else [])
