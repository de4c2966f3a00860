# test configuration sph2d_walls_open: walls and gravity in an open box, no BOX_PERIODIC (tests/test_walls_open_box.py)
HYDRO_SPH
BOX_SPATIAL_DIMENSION=2
KERNEL_FUNCTION=7
VISCOSITY
GRAVITY_UNIFORM
BOX_BND_PARTICLES
