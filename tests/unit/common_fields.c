/* The ghost refresh's fields (particles_copy_fields / _pack_fields / _unpack_fields with
 * PARTICLES_REFRESHED): they move every field a force computation may change and none of those
 * fixed from the ghosts' build to the force loop (position, velocities, acceleration, mass, ID,
 * phase), whose bytes are what the refresh saves; PARTICLES_ALL moves all, as particles_copy. Checked
 * field by field on values that name their slot. */
#include <mpi.h>
#include <stdio.h>
#include <string.h>
#include "check.h"
#include "common.h"
#include "particles.h"

/* Slot i's values: every byte of every field set from i. */
static void fill(struct particles *P, size_t i)
{
    for (int f = 0; f < P->nfields; f++) {
        const size_t s = P->field[f].elem_size;
        memset((char *)*P->field[f].array + i * s, (int)(1 + i * 16 + (size_t)f), s);
    }
}

/* Fields of slot `to` that hold slot `from`'s bytes; *moved_fixed counts the fixed ones among them. */
static int fields_from(const struct particles *P, size_t to, size_t from, int *moved_fixed)
{
    int n = 0;
    *moved_fixed = 0;
    for (int f = 0; f < P->nfields; f++) {
        const size_t s = P->field[f].elem_size;
        const int same = memcmp((const char *)*P->field[f].array + to * s,
                                (const char *)*P->field[f].array + from * s, s) == 0;
        n += same;
        *moved_fixed += same && !P->field[f].refreshed;
    }
    return n;
}

int main(int argc, char **argv)
{
    MPI_Init(&argc, &argv);
    struct particles P;
    particles_init(&P, 5 * sizeof(double), 7 * sizeof(double));
    particles_reserve(&P, 4);
    for (size_t i = 0; i < 4; i++) fill(&P, i);
    int nref = 0;
    size_t fixed_bytes = 0;
    for (int f = 0; f < P.nfields; f++) {
        nref += P.field[f].refreshed;
        if (!P.field[f].refreshed) fixed_bytes += P.field[f].elem_size;
    }
    /* the seven fixed fields: pos, vel, vel_pred, acc (3 doubles each), mass, id (8 bytes), phase (an int) */
    check_small("bytes a refresh leaves out, less those of pos, vel, vel_pred, acc, mass, id, phase",
                (double)fixed_bytes - (double)(4 * 3 * sizeof(double) + sizeof(double) + sizeof(uint64_t) + sizeof(int)),
                0.0);
    check_small("refresh_size + the bytes left out - record_size", (double)(P.refresh_size + fixed_bytes) -
                (double)P.record_size, 0.0);
    int fixed_moved;
    particles_copy_fields(&P, 1, 0, PARTICLES_REFRESHED);
    check_true("copy of the refreshed fields: each of them, no fixed one",
               fields_from(&P, 1, 0, &fixed_moved) == nref && fixed_moved == 0);
    char buf[4096];
    particles_pack_fields(&P, 2, buf, PARTICLES_REFRESHED);
    particles_unpack_fields(&P, 3, buf, PARTICLES_REFRESHED);
    check_true("pack and unpack of the refreshed fields: each of them, no fixed one",
               fields_from(&P, 3, 2, &fixed_moved) == nref && fixed_moved == 0);
    particles_pack_fields(&P, 0, buf, PARTICLES_ALL);
    particles_unpack_fields(&P, 3, buf, PARTICLES_ALL);
    check_true("pack and unpack of all fields", fields_from(&P, 3, 0, &fixed_moved) == P.nfields);
    fill(&P, 1);
    particles_copy(&P, 1, 2);
    check_true("particles_copy moves all fields", fields_from(&P, 1, 2, &fixed_moved) == P.nfields);
    particles_free(&P);
    MPI_Finalize();
    return check_status();
}
