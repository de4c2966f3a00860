/* Particle storage: one array per field (structure of arrays).
 *
 * Slots [0, n_local) hold this rank's particles, [n_local, n_local + n_ghost) the
 * ghost copies of other ranks' (or periodic images of its own) particles within
 * one kernel support of its domain. The method and the optional modules keep their
 * own per-particle data as one opaque block each (hydro, surften); the engine only
 * knows their sizes. Every field is registered, so sorting, migration and ghost
 * copies move all of them without knowing what they are. */
#ifndef MFMSPH_PARTICLES_H
#define MFMSPH_PARTICLES_H

#include <stddef.h>
#include <stdint.h>
#include "common.h"

#define PARTICLES_MAX_FIELDS 32
/* particles_reserve allocates n + n / PARTICLES_SPARE slots for n (a spare of 3 %). */
#define PARTICLES_SPARE 32

/* One registered field: the address of its array pointer and the bytes per particle. */
struct particle_field {
    void **array;     /* address of the array pointer in struct particles */
    size_t elem_size; /* bytes per particle */
    int refreshed;    /* 1 where a ghost refresh sends it: a field the force computation's loops and
                         hooks may change; 0 for those fixed from the ghosts' build to the force loop
                         (position, velocities, acceleration, mass, ID, phase; the walls' state loop
                         changes a wall's velocity and phase, and its refresh sends every field) */
    int built;        /* 1 where a ghost's build sends it: the fixed fields and H, all that the density
                         pass reads of a ghost; the refresh after that pass sends the others, which
                         nothing reads of a ghost before it */
};

/* Which fields a copy, pack or unpack moves: all of them, those a ghost refresh sends, or those a
 * ghost's build sends. */
enum particle_fields { PARTICLES_ALL, PARTICLES_REFRESHED, PARTICLES_BUILT };

struct particles {
    size_t n_local;   /* particles owned by this rank */
    size_t n_ghost;   /* ghost copies after the owned ones */
    size_t capacity;  /* slots allocated in every array */

    double (*pos)[3];      /* position [length]; z = 0 in 2D */
    double (*vel)[3];      /* velocity at the last full step [length/time] */
    double (*vel_pred)[3]; /* velocity predicted to the current time, used by forces */
    double (*acc)[3];      /* acceleration [length/time^2] */
    double *mass;          /* mass [mass], constant */
    double *H;             /* kernel support radius [length] (the snapshot's SmoothingLength) */
    double *wsum;          /* kernel-weighted number density omega = sum_j W(x_i - x_j, H_i) [1/length^d] */
    double *dwsum_dH;      /* d omega / dH, for the smoothing-length iteration */
    double *rho;           /* density [mass/length^d] */
    double *pressure;      /* pressure [pressure] */
    double *csound;        /* sound speed [length/time] */
    uint64_t *id;          /* particle ID, unique and constant */
    int *phase;            /* phase index (CompositionType) */
#ifdef BOX_BND_PARTICLES
    int *wall;             /* 1 for a wall particle (the IC's WallFlag), else 0 (src/walls.h) */
    double (*wall_normal)[3]; /* a wall particle's unit normal into the fluid, from the walls' own kernel sum
                                 (src/walls.h); 0 for the fluid */
    double *wall_gap;      /* a fluid particle's distance to the nearest point where its method's viscous stress
                              takes a wall's velocity (MFM: the wall face), from the wall-state loop [length];
                              INFINITY where there is none (no wall in its support, SPH, free slip) and for
                              the walls; it shortens the viscous step limit (src/timestep.h) */
#endif
#ifdef INDIVIDUAL_TIMESTEPS
    int *bin;              /* time bin k: the particle steps base 2^k (src/timebins.h) */
    unsigned char *active; /* 1 when the particle's step ends at the current sub-step */
    unsigned char *need;   /* 1 when the particle or a neighbour is active (its gradients are needed) */
    double (*acc_fast)[3]; /* acceleration from neighbours in a faster bin, this sub-step [length/time^2] */
#endif
    void *hydro;           /* the method's per-particle block (struct hydro_part) */
    void *surften;         /* the surface-tension block (struct surften_part), or NULL */

    int nfields;                                      /* registered fields */
    struct particle_field field[PARTICLES_MAX_FIELDS]; /* all of them */
    size_t record_size;                               /* sum of elem_size: bytes of one packed particle */
    size_t refresh_size;                              /* the same over the refreshed fields */
    size_t built_size;                                /* and over the fields a ghost's build sends */
};

/* Set up empty storage; hydro_size and surften_size are the bytes of the method's and
 * the module's blocks per particle (0 for none). */
void particles_init(struct particles *P, size_t hydro_size, size_t surften_size);

/* Make room for at least n slots in every field (keeps contents; when it grows, to n and a
 * spare of n / PARTICLES_SPARE). */
void particles_reserve(struct particles *P, size_t n);

/* Free every array. */
void particles_free(struct particles *P);

/* Copy particle `from` to slot `to`, all fields. */
void particles_copy(struct particles *P, size_t to, size_t from);

/* Pack particle i into buf (record_size bytes). */
void particles_pack(const struct particles *P, size_t i, char *buf);

/* Unpack a record into slot i. */
void particles_unpack(struct particles *P, size_t i, const char *buf);

/* The same for the fields `which` names (PARTICLES_REFRESHED: refresh_size bytes a record,
 * PARTICLES_BUILT: built_size; the fields in registration order). */
void particles_copy_fields(struct particles *P, size_t to, size_t from, enum particle_fields which);
void particles_pack_fields(const struct particles *P, size_t i, char *buf, enum particle_fields which);
void particles_unpack_fields(struct particles *P, size_t i, const char *buf, enum particle_fields which);

/* Reorder slots [first, first + n): slot first + k receives old slot first + order[k]. */
void particles_permute(struct particles *P, size_t first, size_t n, const size_t *order);

#endif
