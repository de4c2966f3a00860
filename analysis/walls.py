"""Wall particles in snapshots of BOX_BND_PARTICLES runs (docs/walls.md)."""


def wall_surfaces(snap, scene):
    """Return (y_lo, y_hi): the wall surfaces below and above the fluid (length), each half-way
    between the outermost fluid row and the next wall row beyond it (docs/walls.md).

    scene names the caller in the errors: a snapshot without WallFlag (a build without
    BOX_BND_PARTICLES) or without wall rows on both sides of the fluid."""
    if "WallFlag" not in snap:
        raise ValueError(f"{scene}: the snapshot has no WallFlag dataset (a build without BOX_BND_PARTICLES?)")
    y = snap["Coordinates"][:, 1]
    wall = snap["WallFlag"] != 0
    fy = y[~wall]
    lo, hi = fy.min(), fy.max()
    below, above = y[wall & (y < lo)], y[wall & (y > hi)]
    if len(below) == 0 or len(above) == 0:
        raise ValueError(f"{scene}: no wall rows below and above the fluid")
    return 0.5 * (lo + below.max()), 0.5 * (hi + above.min())
