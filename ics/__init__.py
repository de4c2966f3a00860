"""Initial conditions for mfmsph (GIZMO HDF5): the IC library.

Lattices (ics/lattice.py: Cartesian and hexagonal, the lattice kernel sum and the masses that
calibrate it), wall lattices (ics/walls.py), the particle set (ics/particles.py), the kernels
(ics/kernels.py) and the writer (ics/gizmo_hdf5.py). The scenes' IC builders live with their
scenes (benchmarks/scenes/, the one registry); `python -m ics SCENE -o ic.hdf5` writes one.
"""
