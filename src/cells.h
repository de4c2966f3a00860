/* Cell grid for the neighbour search over local particles and their ghosts.
 *
 * Cells are at least as wide as the largest kernel support, so every neighbour of a
 * particle lies in its own cell or in one of the 3^d - 1 cells around it. Local
 * particles and ghosts are each sorted by cell in memory; a cell holds one range
 * of each. Visiting a cell with itself and with half of its neighbours (the
 * "half stencil") meets every pair exactly once. Cells are numbered x fastest, so the half
 * stencil is contiguous ranges of slots: the cell with the next one along x, then rows of three
 * cells (x - 1 .. x + 1) above it (one row in 2D, four in 3D). */
#ifndef MFMSPH_CELLS_H
#define MFMSPH_CELLS_H

#include <stddef.h>
#include "particles.h"

struct cell_grid {
    double lo[3];        /* lower corner [length] */
    double size_inv;     /* 1 / cell width */
    int n[3];            /* cells per dimension (1 in unused dimensions) */
    size_t ncells;       /* n[0] n[1] n[2] */
    size_t *lstart;      /* first local slot of each cell (ncells + 1 entries) */
    size_t *gstart;      /* first ghost slot of each cell (ncells + 1 entries) */
    int nrows;           /* rows of three cells in the half stencil: 1 (2D) or 4 (3D) */
    int row[4][2];       /* their offsets (dy, dz) from the cell */
    size_t *cell_of;     /* scratch: cell of each slot */
    size_t cap;          /* slots of cell_of */
};

/* Most cells per local particle: a grid of tiny supports over a wide region is coarsened to
 * this (its cells only get wider, which keeps the search correct). */
#define CELLS_PER_PARTICLE 4.0

/* Lay out a grid over [lo, hi] with cells no narrower than min_size, and at most
 * CELLS_PER_PARTICLE cells per particle of the nparts local ones. */
void cells_setup(struct cell_grid *G, const double lo[3], const double hi[3], double min_size, size_t nparts);

/* The order of the n points x[] by cell, stable: order[j] is the point in sorted place j (a
 * malloc'd array of n + 1), and start[c] (ncells + 1 entries) the first place of cell c plus
 * `first`, the slot of place 0. */
size_t *cells_order(struct cell_grid *G, const double (*x)[3], size_t n, size_t first, size_t *start);

/* Sort the local particles by cell (all fields move). The ghosts are placed in cell order as
 * they arrive (domain_build_ghosts). */
void cells_sort_local(struct cell_grid *G, struct particles *P);

/* Release the grid's memory. */
void cells_free(struct cell_grid *G);

/* Linear index of the cell holding x (clamped to the grid). */
static inline size_t cells_index(const struct cell_grid *G, const double x[3])
{
    size_t c = 0;
    for (int k = 2; k >= 0; k--) {
        int i = (int)((x[k] - G->lo[k]) * G->size_inv);
        if (i < 0) i = 0;
        if (i >= G->n[k]) i = G->n[k] - 1;
        c = c * (size_t)G->n[k] + (size_t)i;
    }
    return c;
}

#endif
