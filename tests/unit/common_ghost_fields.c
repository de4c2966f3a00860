/* domain_changed_fixed_fields, the check behind MFMSPH_CHECK_GHOST_FIELDS: on one rank of a periodic
 * box every ghost is an image of a local particle. After the build it finds nothing; a fixed field
 * (velocity) changed in a local particle shows in each of its images, and stays after a refresh of
 * the refreshed fields (which leave it out) while a refreshed field (density) is carried; a refresh of
 * all fields clears it. A changed refreshed field is not the check's concern. The build itself sends the
 * fixed fields and H only (what the density pass reads of a ghost): the density waits for a refresh.
 * Built with a cell grid, the ghosts are the received-order ones placed sorted by cell: slot j holds
 * record ghost_order[j] of the received order, the cells never decrease, a cell keeps received order,
 * the grid's gstart names each cell's first ghost slot, and a refresh reaches every image. */
#include <mpi.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "cells.h"
#include "check.h"
#include "common.h"
#include "domain.h"
#include "particles.h"

int main(int argc, char **argv)
{
    MPI_Init(&argc, &argv);
    enum { NS = 6 };
    size_t n = 1;
    for (int d = 0; d < DIM; d++) n *= NS;
    struct particles P;
    particles_init(&P, 2 * sizeof(double), 0);
    particles_reserve(&P, n);
    P.n_local = n;
    for (size_t i = 0; i < n; i++) {
        size_t rest = i;
        for (int d = 0; d < 3; d++) {
            P.pos[i][d] = d < DIM ? ((double)(rest % NS) + 0.5) / NS : 0.0;
            rest /= NS;
        }
        P.id[i] = i + 1;
        P.mass[i] = 1.0;
        P.H[i] = 0.2;
        P.rho[i] = 1.0;
    }
    struct domain D;
    domain_init(&D, MPI_COMM_WORLD, 1, 1.0, &P);
    domain_decompose(&D, &P, NULL);
    domain_migrate(&D, &P);
    domain_build_ghosts(&D, &P, 0.2, NULL);
    int f;
    uint64_t id;
    check_true("the box's images exist", P.n_ghost > 0);
    check_small("changed fixed fields after the build", (double)domain_changed_fixed_fields(&D, &P, &f, &id), 0.0);
    /* particle 0 sits at the corner: it has 2^DIM - 1 images within 0.2 of the box */
    size_t images = 0;
    for (size_t g = P.n_local; g < P.n_local + P.n_ghost; g++) images += P.id[g] == 1;
    check_true("the corner particle has 2^DIM - 1 images", images == (1u << DIM) - 1);
    int built_only = 1;
    for (size_t g = P.n_local; g < P.n_local + P.n_ghost; g++)
        built_only &= P.H[g] == 0.2 && P.mass[g] == 1.0 && P.rho[g] == 0.0; /* fresh slots are zeroed */
    check_true("the build sends H and the fixed fields, not the density", built_only);
    P.vel[0][0] += 1.0;
    P.rho[0] = 2.0;
    check_small("changed velocity: one per image of the particle, less the images",
                (double)domain_changed_fixed_fields(&D, &P, &f, &id) - (double)images, 0.0);
    check_true("... naming the particle", id == 1 && f >= 0 && *P.field[f].array == (void *)P.vel);
    domain_refresh_ghosts(&D, &P, PARTICLES_REFRESHED);
    int rho_carried = 1;
    for (size_t g = P.n_local; g < P.n_local + P.n_ghost; g++)
        if (P.id[g] == 1) rho_carried &= P.rho[g] == 2.0 && P.vel[g][0] == 0.0;
    check_true("a refresh of the refreshed fields carries the density, not the velocity", rho_carried);
    check_small("... and the check still sees the velocity, less the images",
                (double)domain_changed_fixed_fields(&D, &P, &f, &id) - (double)images, 0.0);
    domain_refresh_ghosts(&D, &P, PARTICLES_ALL);
    check_small("changed fixed fields after a refresh of all", (double)domain_changed_fixed_fields(&D, &P, &f, &id), 0.0);
    P.rho[0] = 3.0;
    check_small("a changed refreshed field is not counted", (double)domain_changed_fixed_fields(&D, &P, &f, &id), 0.0);

    /* received order (no grid), then placed by the cells of a grid over the box and its images */
    domain_build_ghosts(&D, &P, 0.2, NULL);
    const size_t ng = P.n_ghost;
    double(*x)[3] = malloc(ng * sizeof *x);
    uint64_t *gid = malloc(ng * sizeof *gid);
    memcpy(x, P.pos + P.n_local, ng * sizeof *x);
    for (size_t k = 0; k < ng; k++) gid[k] = P.id[P.n_local + k];
    struct cell_grid G;
    memset(&G, 0, sizeof G);
    const double lo[3] = {-0.2, -0.2, DIM == 3 ? -0.2 : 0.0}, hi[3] = {1.2, 1.2, DIM == 3 ? 1.2 : 0.0};
    cells_setup(&G, lo, hi, 0.2, P.n_local);
    domain_build_ghosts(&D, &P, 0.2, &G);
    int same = P.n_ghost == ng, sorted = 1, stable = 1, starts = 1;
    for (size_t j = 0; same && j < ng; j++) {
        const size_t k = D.ghost_order[j], g = P.n_local + j;
        same &= k < ng && gid[k] == P.id[g] && memcmp(x[k], P.pos[g], sizeof x[k]) == 0;
        if (j > 0) {
            const size_t c0 = cells_index(&G, P.pos[g - 1]), c1 = cells_index(&G, P.pos[g]);
            sorted &= c0 <= c1;
            stable &= c0 < c1 || D.ghost_order[j - 1] < k;
        }
    }
    for (size_t c = 0; same && c < G.ncells; c++)
        for (size_t g = G.gstart[c]; g < G.gstart[c + 1]; g++) starts &= cells_index(&G, P.pos[g]) == c;
    starts &= G.gstart[0] == P.n_local && G.gstart[G.ncells] == P.n_local + ng;
    check_true("by cell: slot j holds received record ghost_order[j]", same);
    check_true("by cell: the ghosts' cells never decrease", sorted);
    check_true("by cell: a cell keeps received order", stable);
    check_true("by cell: gstart names each cell's ghost slots", starts);
    P.rho[0] = 4.0;
    domain_refresh_ghosts(&D, &P, PARTICLES_REFRESHED);
    size_t refreshed = 0;
    for (size_t g = P.n_local; g < P.n_local + P.n_ghost; g++) refreshed += P.id[g] == 1 && P.rho[g] == 4.0;
    check_true("by cell: a refresh reaches every image", refreshed == images);
    free(x);
    free(gid);
    cells_free(&G);
    domain_free(&D);
    particles_free(&P);
    MPI_Finalize();
    return check_status();
}
