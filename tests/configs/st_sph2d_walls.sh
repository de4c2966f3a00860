# test configuration st_sph2d_walls: surface tension next to walls (tests/test_walls.py)
HYDRO_SPH
BOX_SPATIAL_DIMENSION=2
BOX_PERIODIC
KERNEL_FUNCTION=7
VISCOSITY
SURFACE_TENSION
GRAVITY_UNIFORM
BOX_BND_PARTICLES
