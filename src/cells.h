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

/* Sort the local particles by cell (all fields move). */
void cells_sort_local(struct cell_grid *G, struct particles *P);

/* Sort the ghosts by cell; ghost_order (one entry per ghost) is permuted alike so that
 * it still names each slot's received record. */
void cells_sort_ghosts(struct cell_grid *G, struct particles *P, size_t *ghost_order);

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
