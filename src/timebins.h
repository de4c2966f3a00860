/* Individual time steps (Config.sh INDIVIDUAL_TIMESTEPS[=K], off by default): power-of-two
 * time bins, docs/timebins.md.
 *
 * A cycle starts with every particle at one time t: each particle's step dt_i (the engine's
 * criterion, src/timestep.h) puts it in bin k_i, stepping base 2^k_i, with base the smallest
 * step (TIMEBINS_MARGIN below it) and k_i at most K; the neighbour limiter then keeps every
 * particle within one bin of each of its neighbours. The cycle runs 2^kmax sub-steps of base:
 * all particles drift every sub-step and the density is summed for all, but gradients are
 * computed only for the particles that an active one needs and fluxes only for pairs with an
 * active member (one whose step ends at the sub-step). A pair's impulse is F tau, tau the step
 * of its faster member, given to both members: the faster one adds F to acc (applied over its
 * own step), the slower one to acc_fast, applied over half its step at each of the faster one's
 * sub-steps, so that momentum is exchanged exactly in pairs (pair_acc below). A particle whose
 * criterion, at the end of one of its steps inside the cycle, asks for less than its bin, or a
 * pair that comes within reach two bins apart, rolls the cycle back to its start and runs it
 * again, those particles capped to the bins they need (src/timebins.c). */
#ifndef MFMSPH_TIMEBINS_H
#define MFMSPH_TIMEBINS_H

#include <stddef.h>
#include <stdint.h>
#include "common.h"
#include "particles.h"

#ifdef INDIVIDUAL_TIMESTEPS
#ifdef BOX_BND_PARTICLES
#error "INDIVIDUAL_TIMESTEPS does not work with BOX_BND_PARTICLES yet: remove one of them from Config.sh"
#endif
#ifdef SPH_TRANSPORT_VELOCITY
#error "INDIVIDUAL_TIMESTEPS does not work with SPH_TRANSPORT_VELOCITY yet: remove one of them from Config.sh"
#endif
/* The deepest bin: a cycle is at most 2^TIMEBINS_DEPTH sub-steps (the flag's value, 4 for a bare flag). */
#if (INDIVIDUAL_TIMESTEPS + 0) < 0
#error "INDIVIDUAL_TIMESTEPS=K takes K from 1 to 16 (the deepest bin, 2^K sub-steps)"
#elif (INDIVIDUAL_TIMESTEPS + 0) > 0
#define TIMEBINS_DEPTH (INDIVIDUAL_TIMESTEPS + 0)
#else
#define TIMEBINS_DEPTH 4
#endif
#if TIMEBINS_DEPTH > 16
#error "INDIVIDUAL_TIMESTEPS=K takes K from 1 to 16 (the deepest bin, 2^K sub-steps)"
#endif
#endif

/* A particle that a cycle found too slow (by ID), and the slowest bin it may take when the cycle
 * runs again. */
struct bin_cap {
    uint64_t id;
    int bin;
};

/* A cycle's base step is this fraction of the smallest step the particles allow, and a
 * particle goes to bin k only when it allows base 2^k / TIMEBINS_MARGIN: headroom, so that a
 * step that shrinks slowly does not roll every cycle back. */
#define TIMEBINS_MARGIN 0.97
/* Tries of one cycle at one depth (each with the caps the earlier ones found) before one bin fewer. */
#define TIMEBINS_TRIES 4

/* The acceleration sum that particle `self`'s share of a pair with `other` goes to: acc_fast
 * when other is in a faster bin (the pair's impulse then lasts other's step), else acc. */
static inline __attribute__((always_inline)) double *pair_acc(struct particles *P, size_t self, size_t other)
{
#ifdef INDIVIDUAL_TIMESTEPS
    return P->bin[other] < P->bin[self] ? P->acc_fast[self] : P->acc[self];
#else
    (void)other;
    return P->acc[self];
#endif
}

#endif
