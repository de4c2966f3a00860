/* The hydro method interface, and the one place that picks the compiled-in method.
 *
 * Each method folder (hydro/sph, hydro/mfm) provides, as static inline functions
 * with exactly these names:
 *
 *   struct hydro_part                      method data per particle (opaque to src/)
 *   HYDRO_NAME                             printable name of the method
 *   HYDRO_HAS_GRADIENT_LOOP                1 if the method needs a loop between
 *                                          density and force (MFM gradients), else 0
 *   hydro_init_density(P, rp, i)           zero the method's density-loop sums
 *   hydro_density_pair(P, rp, i, j, g, both)   density-loop terms of pair (i, j)
 *   HYDRO_DENSITY_BATCHED                  1 if the density pass hands the method batches of
 *                                          pairs (hydro_density_batch), 0 for hydro_density_pair
 *   hydro_density_batch(P, rp, b, both)    the density terms of every pair of batch b (its dx, r,
 *                                          Wi, Wj known), added as hydro_density_pair adds them
 *   hydro_end_density(P, rp, i)            density, pressure, sound speed, ... of i
 *   hydro_init_gradient / hydro_gradient_pair / hydro_end_gradient   (empty without the loop)
 *   HYDRO_GRADIENT_BATCHED                 1 if the gradient loop hands the method batches of
 *                                          pairs (hydro_gradient_batch), 0 for hydro_gradient_pair
 *   hydro_gradient_prepare(P, rp)          before each gradient loop, once (serial context):
 *                                          what the method's gradient batches read, from all slots
 *   hydro_gradient_batch(P, rp, b, both)   the gradient sums of every pair of batch b, added
 *                                          as hydro_gradient_pair adds them, in b's order
 *   hydro_init_force(P, rp, i)             zero the force sums
 *   hydro_force_pair(P, rp, i, j, g, both) accelerations from pair (i, j)
 *   HYDRO_FORCE_BATCHED                    1 if the force loop hands the method batches of
 *                                          pairs (the two below), 0 for hydro_force_pair
 *   hydro_force_prepare(P, rp)             before each force loop, once (serial context):
 *                                          what the method's batches read, from all slots
 *   hydro_force_batch(P, rp, b)            the force terms of every pair of batch b
 *                                          (src/pair_batch.h) at once, kept in the batch
 *   hydro_force_apply(P, rp, b, k, g, both) add pair k of b (geometry g) to the
 *                                          accelerations: the same sums as hydro_force_pair
 *   hydro_end_force(P, rp, i)              finish i's acceleration
 *   hydro_drift_velocity(P, i, k, dt)      velocity component k that i drifts with (u for a
 *                                          Lagrangian method)
 *   hydro_wall_force_pair(P, rp, i, j, g, both)   with BOX_BND_PARTICLES: the force of a pair
 *                                          of one fluid and one wall particle (src/walls.h)
 *   hydro_wall_noslip_fraction(H_f, H_w)   with BOX_BND_PARTICLES: the fraction of the way from
 *                                          a fluid to a wall particle at which the viscous stress
 *                                          takes the wall's velocity (0: none; the wall gap of
 *                                          src/timestep.h's viscous limit)
 *
 * Pair functions add i's share and, when `both` is 1, j's share too (when j is a
 * ghost, `both` is 0 and j's owner computes j's share itself). The engine has
 * already summed wsum = sum_j W(r, H_i) (self included) before hydro_end_density.
 * The per-particle functions reach the driver as the method's hooks in the module table
 * (src/modules.c); the pair functions are called by name from pair_interact (src/forces.c),
 * so that they inline into the neighbour loop. The time step is the engine's
 * (src/timestep.h), the same for every method. */
#ifndef MFMSPH_HYDRO_H
#define MFMSPH_HYDRO_H

#include "common.h"

#if defined(HYDRO_SPH) && defined(HYDRO_MESHLESS_FINITE_MASS)
#error "Config.sh sets both HYDRO_SPH and HYDRO_MESHLESS_FINITE_MASS: keep exactly one"
#elif defined(HYDRO_SPH)
#include "hydro/sph/hydro_sph.h"
#ifdef BOX_BND_PARTICLES
#include "hydro/sph/sph_wall.h" /* hydro_wall_force_pair: a fluid-wall pair */
#endif
#elif defined(HYDRO_MESHLESS_FINITE_MASS)
#ifdef SPH_DENSITY_WEIGHTED_PRESSURE
#error "SPH_DENSITY_WEIGHTED_PRESSURE is an SPH option: remove it from a HYDRO_MESHLESS_FINITE_MASS Config.sh"
#endif
#ifdef SPH_TRANSPORT_VELOCITY
#error "SPH_TRANSPORT_VELOCITY is an SPH option: remove it from a HYDRO_MESHLESS_FINITE_MASS Config.sh"
#endif
#include "hydro/mfm/hydro_mfm.h"
#ifdef BOX_BND_PARTICLES
#include "hydro/mfm/mfm_wall.h" /* hydro_wall_force_pair: a fluid-wall pair */
#endif
#else
#error "Config.sh must set one hydro method: HYDRO_SPH or HYDRO_MESHLESS_FINITE_MASS"
#endif

#endif
