# test configuration sph3d_walls: walls and gravity in 3D (tests/test_walls_3d.py)
HYDRO_SPH
BOX_SPATIAL_DIMENSION=3
BOX_PERIODIC
KERNEL_FUNCTION=7
VISCOSITY
GRAVITY_UNIFORM
BOX_BND_PARTICLES
