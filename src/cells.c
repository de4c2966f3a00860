/* Cell grid; see cells.h. */
#include "cells.h"

#include <math.h>
#include <mpi.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "common.h"

/* realloc that stops the run with a message when memory runs out. */
static void *cells_realloc(void *p, size_t n)
{
    void *q = realloc(p, n ? n : 1);
    if (!q) {
        fprintf(stderr, "error: out of memory for the cell grid (%zu bytes)\n", n);
        MPI_Abort(MPI_COMM_WORLD, 1);
    }
    return q;
}

void cells_setup(struct cell_grid *G, const double lo[3], const double hi[3], double min_size, size_t nparts)
{
    double size = min_size;
    /* cells per dimension in floating point (ext / min_size may exceed any int), at most 4096,
     * and no more cells in all than CELLS_PER_PARTICLE per particle: wider cells stay correct */
    double nd[3] = {1.0, 1.0, 1.0}, total = 1.0;
    for (int k = 0; k < DIM; k++) {
        const double ext = hi[k] - lo[k];
        nd[k] = ext > min_size ? fmin(floor(ext / min_size), 4096.0) : 1.0;
        if (!(nd[k] >= 1.0)) nd[k] = 1.0; /* NaN extents */
        total *= nd[k];
    }
    const double limit = fmax(1.0, CELLS_PER_PARTICLE * (double)nparts);
    if (total > limit) {
        const double shrink = pow(limit / total, 1.0 / DIM);
        for (int k = 0; k < DIM; k++) nd[k] = fmax(1.0, floor(nd[k] * shrink));
    }
    size_t ncells = 1;
    for (int k = 0; k < 3; k++) {
        G->lo[k] = lo[k];
        G->n[k] = (int)nd[k];
        ncells *= (size_t)G->n[k];
    }
    /* equal width in every dimension: the widest one needed */
    for (int k = 0; k < DIM; k++) {
        const double w = (hi[k] - lo[k]) / G->n[k];
        if (w > size) size = w;
    }
    G->size_inv = 1.0 / size;
    if (ncells != G->ncells) {
        G->lstart = cells_realloc(G->lstart, (ncells + 1) * sizeof(size_t));
        G->gstart = cells_realloc(G->gstart, (ncells + 1) * sizeof(size_t));
        G->ncells = ncells;
    }
    G->nrows = 0; /* the rows of three cells after the cell's own, in cell order */
    for (int dz = 0; dz <= (DIM == 3 ? 1 : 0); dz++)
        for (int dy = dz > 0 ? -1 : 1; dy <= 1; dy++) {
            G->row[G->nrows][0] = dy;
            G->row[G->nrows][1] = dz;
            G->nrows++;
        }
}

size_t *cells_order(struct cell_grid *G, const double (*x)[3], size_t n, size_t first, size_t *start)
{
    if (G->cap < n + 1) {
        G->cap = n + 1;
        G->cell_of = cells_realloc(G->cell_of, G->cap * sizeof(size_t));
    }
    memset(start, 0, (G->ncells + 1) * sizeof(size_t));
PARALLEL_FOR
    for (size_t k = 0; k < n; k++) G->cell_of[k] = cells_index(G, x[k]);
    for (size_t k = 0; k < n; k++) start[G->cell_of[k] + 1]++;
    for (size_t c = 0; c < G->ncells; c++) start[c + 1] += start[c];
    size_t *order = cells_realloc(NULL, (n + 1) * sizeof(size_t));
    size_t *fill = cells_realloc(NULL, (G->ncells + 1) * sizeof(size_t));
    memcpy(fill, start, (G->ncells + 1) * sizeof(size_t));
    for (size_t k = 0; k < n; k++) order[fill[G->cell_of[k]]++] = k;
    free(fill);
    for (size_t c = 0; c <= G->ncells; c++) start[c] += first;
    return order;
}

void cells_sort_local(struct cell_grid *G, struct particles *P)
{
    size_t *order = cells_order(G, (const double(*)[3])P->pos, P->n_local, 0, G->lstart);
    particles_permute(P, 0, P->n_local, order);
    free(order);
}

void cells_free(struct cell_grid *G)
{
    free(G->lstart);
    free(G->gstart);
    free(G->cell_of);
    memset(G, 0, sizeof *G);
}
