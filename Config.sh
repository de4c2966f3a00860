# mfmsph compile-time configuration: the template that lists every flag.
# Copy it, uncomment what a scene needs, build with
#     make CONFIG=path/Config.sh EXEC=path/mfmsph
# One flag per line; "#" starts a comment. FLAG=value sets a value.
# Physics that is not switched on here is not compiled at all.

# ---- hydrodynamics: exactly one of these two ----
HYDRO_SPH                       # weakly-compressible SPH of Wicker et al., eqs. (15)-(17)
#HYDRO_MESHLESS_FINITE_MASS    # Meshless Finite Mass (Hopkins 2015), HLLC fluxes, zero mass flux

# ---- geometry ----
BOX_SPATIAL_DIMENSION=2         # 2 or 3 (default 3); in 2D the z coordinate is zero
BOX_PERIODIC                    # periodic box of side BoxSize (without it the box is open)

# ---- kernel (GIZMO's numbering) ----
KERNEL_FUNCTION=7               # 3 cubic spline, 6 Wendland C2, 7 Wendland C4 (default), 9 Wendland C6

# ---- optional physics ----
VISCOSITY                       # Newtonian viscosity, PhaseDynamicViscosity per phase
#SURFACE_TENSION                # Adami et al. (2010) surface tension, SurfaceTensionCoeff
#GRAVITY_UNIFORM                # uniform body force on the fluid, GravityAcceleration_X/_Y/_Z
#BOX_BND_PARTICLES              # wall particles: PartType0/WallFlag = 1 in the IC marks them; they are
                                # never kicked, move with their IC velocity, and give the fluid a no-slip
                                # wall (SPH: Adami et al. 2012; MFM: faces reflecting along the wall's
                                # normal); docs/walls.md
#BOX_BND_FREE_SLIP              # with BOX_BND_PARTICLES: free-slip walls at rest (walls take the fluid's mean
                                # velocity, no viscous wall shear) instead of no-slip
#SPH_DENSITY_WEIGHTED_PRESSURE  # SPH only: Adami et al. (2010) pressure force (V_i^2+V_j^2) and
                                # (rho_j p_i + rho_i p_j)/(rho_i + rho_j) instead of the paper's (16);
                                # (density ratio 1000, see hydro/sph/hydro_sph.h)
#SPH_TRANSPORT_VELOCITY         # SPH only: Adami et al. (2013) transport velocity: the momentum equation
                                # sees p - p0, the uniform p0 only moves the particles (no lattice
                                # elasticity); the oscillating drop uses it. Unstable on the KH jet.

# ---- time integration ----
#INDIVIDUAL_TIMESTEPS           # power-of-two time bins: each particle steps as its own criterion allows
                                # (=K: at most 2^K sub-steps per bin cycle; 4 for the bare flag); fluxes
                                # exchanged in pairs, momentum conserved to round-off; docs/timebins.md.
                                # Off by default: on the KH jet MFM 1.08x, SPH 0.66x (benchmarks/results/timebins)

# ---- parallelism ----
#OPENMP                        # threads inside each MPI rank (set OMP_NUM_THREADS)

# ---- diagnostics ----
#DEBUG_CHECKS                   # extra invariant checks in the step (slower)
