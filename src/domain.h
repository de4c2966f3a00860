/* Domain decomposition over MPI ranks by orthogonal recursive bisection (ORB) of
 * particle counts or of the particles' measured work, migration of particles between
 * ranks, and ghost copies.
 *
 * Ghosts are copies of particles (other ranks', or periodic images of this rank's
 * own) that lie within `width` of this rank's domain, with the periodic shift
 * already applied to their positions, so that the neighbour search never has to
 * think about periodicity. */
#ifndef MFMSPH_DOMAIN_H
#define MFMSPH_DOMAIN_H

#include <mpi.h>
#include <stddef.h>
#include "particles.h"

struct cell_grid; /* cells.h */

/* One node of the ORB tree: a region and the ranks [r0, r1) that share it. */
struct orb_node {
    double lo[3], hi[3]; /* region */
    int r0, r1;          /* ranks of this region */
    int axis;            /* cut axis (inner nodes) */
    double cut;          /* cut position: x[axis] < cut goes left */
    int left, right;     /* children (-1 at leaves) */
};

struct domain {
    MPI_Comm comm;        /* communicator */
    int rank, nranks;     /* this rank, number of ranks */
    int periodic;         /* 1 for a periodic box */
    double box;           /* box side [length] */
    struct orb_node *node;/* ORB tree, node 0 the root, 2 nranks - 1 nodes */
    int nnodes;           /* nodes in use */
    int *leaf;            /* leaf node of each rank */
    MPI_Datatype record;  /* one packed particle */
    size_t record_size;   /* its bytes */
    MPI_Datatype refresh; /* one particle's refreshed fields (enum particle_fields) */
    size_t refresh_size;  /* their bytes */
    MPI_Datatype built;   /* the fields a ghost's build sends */
    size_t built_size;    /* their bytes */
    int check_fixed;      /* environment MFMSPH_CHECK_GHOST_FIELDS=1: after every refresh of the refreshed
                             fields, stop where a periodic image's other fields differ from its
                             original's (a field taken as fixed that a loop changed; the tests' check) */

    /* ghost bookkeeping, valid from domain_build_ghosts until the next migration */
    size_t nsend;          /* ghost records sent */
    size_t *send_idx;      /* local slot of each record sent, grouped by destination */
    signed char (*send_image)[3]; /* periodic image of each (-1, 0 or 1 box sides per axis): the
                                     shift added to its position, image x box */
    int *send_count, *recv_count; /* records per rank */
    size_t nself;          /* of them, records for this rank itself (periodic images): copied from
                              their local slots, never packed (no buffer holds them) */
    size_t self_send;      /* index in send_idx of the first of them */
    size_t self_recv;      /* received-order index of the first of them (after the lower ranks' records) */
    size_t *ghost_order;   /* ghost slot k holds received record ghost_order[k] */
    char *sendbuf, *recvbuf; /* packing buffers, for the records of other ranks only */
    size_t sendcap, recvcap; /* their sizes [bytes] */

    /* communication counters of this rank, for the scaling model */
    double messages_sent;  /* point-to-point messages with data (one per non-empty destination) */
    double bytes_sent;     /* bytes sent to other ranks */
    long decompositions;   /* calls of domain_decompose */
};

/* Set up for communicator comm and a box of side `box`. */
void domain_init(struct domain *D, MPI_Comm comm, int periodic, double box, const struct particles *P);

/* Free the domain's memory. */
void domain_free(struct domain *D);

/* Recompute the ORB cuts from the current particles (all ranks call it), each cut leaving the
 * share of the weights its ranks are due on either side: weight[i] for local particle i (the work
 * it costs), or 1 each where weight is NULL (particle counts). */
void domain_decompose(struct domain *D, const struct particles *P, const double *weight);

/* Rank that owns position x. */
int domain_owner(const struct domain *D, const double x[3]);

/* Wrap local positions into the periodic box (no-op for open boxes). */
void domain_wrap(const struct domain *D, struct particles *P);

/* Send every local particle to the rank owning its position; drops ghosts first. */
void domain_migrate(struct domain *D, struct particles *P);

/* Ratio of the largest of the ranks' `work` (each rank's own: its weights' sum, or its particle
 * count) to their mean. */
double domain_imbalance(const struct domain *D, double work);

/* Create ghosts of all particles within `width` of this rank's region (appended after
 * the local particles), with the fields PARTICLES_BUILT names (the fixed ones and H: what the
 * density pass reads of a ghost); the others hold whatever the slot held until the refresh after
 * that pass sends them. With a grid G the ghosts are placed sorted by its cells (stable: in
 * received order within a cell), each cell's first ghost slot in G->gstart; with G NULL in
 * received order. Requires box >= 2 width when periodic. */
void domain_build_ghosts(struct domain *D, struct particles *P, double width, struct cell_grid *G);

/* Copy the current fields `which` (enum particle_fields) of every ghost's original into the ghost
 * again: PARTICLES_REFRESHED after a loop that changed none of the others since the ghosts were
 * built (or last refreshed with PARTICLES_ALL), a third fewer bytes; PARTICLES_ALL otherwise. */
void domain_refresh_ghosts(struct domain *D, struct particles *P, enum particle_fields which);

/* How many (periodic image, field) of this rank's own particles differ in a field that refreshes
 * leave out from their originals' (the position shifted by the image); the first one's field index
 * and particle ID in *field and *id. 0 after a build or a PARTICLES_ALL refresh, and after a
 * PARTICLES_REFRESHED one where no loop changed a fixed field (MFMSPH_CHECK_GHOST_FIELDS). */
size_t domain_changed_fixed_fields(const struct domain *D, const struct particles *P, int *field, uint64_t *id);

/* The ghosts' values of one field (array: P's array of it, elem bytes per particle) from their
 * owners, over the last ghost exchange's pattern (collective). */
void domain_refresh_ghost_field(struct domain *D, struct particles *P, void *array, size_t elem);

/* Bounds of this rank's region. */
void domain_region(const struct domain *D, double lo[3], double hi[3]);

#endif
