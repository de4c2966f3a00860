"""The container every scene's `make()` returns: particle arrays plus the box."""

from dataclasses import dataclass

import numpy as np


@dataclass
class Particles:
    """A set of gas/liquid particles in a periodic box (code units).

    pos: (N, 3) positions, length (z = 0 in 2D); vel: (N, 3) velocities, length/time;
    mass: (N,) masses; phase: (N,) integer phase index (CompositionType);
    H: (N,) kernel support radius, length; box_size: box side, length; dims: 2 or 3;
    units: (cm, g, cm/s) of the code's length, mass and velocity, None for dimensionless
    code units (ics.gizmo_hdf5.SI_UNITS for a scene in metres and kilograms);
    wall: (N,) 1 for a wall particle (PartType0/WallFlag, BOX_BND_PARTICLES builds; docs/walls.md),
    None for a scene without walls.
    """

    pos: np.ndarray
    vel: np.ndarray
    mass: np.ndarray
    phase: np.ndarray
    H: np.ndarray
    box_size: float
    dims: int
    units: tuple = None
    wall: np.ndarray = None

    @property
    def n(self):
        """Number of particles."""
        return len(self.mass)
