/* Particle storage; see particles.h. */
#include "particles.h"
#include "common.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void add_field(struct particles *P, void **array, size_t elem_size)
{
    if (elem_size == 0) return;
    if (P->nfields == PARTICLES_MAX_FIELDS) {
        fprintf(stderr, "particles: more than %d fields\n", PARTICLES_MAX_FIELDS);
        exit(1);
    }
    P->field[P->nfields++] = (struct particle_field){array, elem_size};
    P->record_size += elem_size;
}

void particles_init(struct particles *P, size_t hydro_size, size_t surften_size)
{
    memset(P, 0, sizeof *P);
    add_field(P, (void **)&P->pos, sizeof *P->pos);
    add_field(P, (void **)&P->vel, sizeof *P->vel);
    add_field(P, (void **)&P->vel_pred, sizeof *P->vel_pred);
    add_field(P, (void **)&P->acc, sizeof *P->acc);
    add_field(P, (void **)&P->mass, sizeof *P->mass);
    add_field(P, (void **)&P->H, sizeof *P->H);
    add_field(P, (void **)&P->wsum, sizeof *P->wsum);
    add_field(P, (void **)&P->dwsum_dH, sizeof *P->dwsum_dH);
    add_field(P, (void **)&P->rho, sizeof *P->rho);
    add_field(P, (void **)&P->pressure, sizeof *P->pressure);
    add_field(P, (void **)&P->csound, sizeof *P->csound);
    add_field(P, (void **)&P->id, sizeof *P->id);
    add_field(P, (void **)&P->phase, sizeof *P->phase);
#ifdef BOX_BND_PARTICLES
    add_field(P, (void **)&P->wall, sizeof *P->wall);
#endif
    add_field(P, &P->hydro, hydro_size);
    add_field(P, &P->surften, surften_size);
}

void particles_reserve(struct particles *P, size_t n)
{
    if (n <= P->capacity) return;
    size_t cap = P->capacity ? P->capacity : 64;
    while (cap < n) cap += cap / 2;
    for (int f = 0; f < P->nfields; f++) {
        void *p = realloc(*P->field[f].array, cap * P->field[f].elem_size);
        if (!p) {
            fprintf(stderr, "particles: out of memory for %zu particles\n", cap);
            exit(1);
        }
        /* new slots are zeroed so that fields a loop does not set read as 0 */
        memset((char *)p + P->capacity * P->field[f].elem_size, 0, (cap - P->capacity) * P->field[f].elem_size);
        *P->field[f].array = p;
    }
    P->capacity = cap;
}

void particles_free(struct particles *P)
{
    for (int f = 0; f < P->nfields; f++) {
        free(*P->field[f].array);
        *P->field[f].array = NULL;
    }
    P->capacity = P->n_local = P->n_ghost = 0;
}

void particles_copy(struct particles *P, size_t to, size_t from)
{
    for (int f = 0; f < P->nfields; f++) {
        const size_t s = P->field[f].elem_size;
        char *a = *P->field[f].array;
        memcpy(a + to * s, a + from * s, s);
    }
}

void particles_pack(const struct particles *P, size_t i, char *buf)
{
    for (int f = 0; f < P->nfields; f++) {
        const size_t s = P->field[f].elem_size;
        memcpy(buf, (const char *)*P->field[f].array + i * s, s);
        buf += s;
    }
}

void particles_unpack(struct particles *P, size_t i, const char *buf)
{
    for (int f = 0; f < P->nfields; f++) {
        const size_t s = P->field[f].elem_size;
        memcpy((char *)*P->field[f].array + i * s, buf, s);
        buf += s;
    }
}

void particles_permute(struct particles *P, size_t first, size_t n, const size_t *order)
{
    /* Only the stretch between the first and the last slot that moves: a step moves few
     * particles across cells, and the stable sort leaves the rest where they are (a
     * permutation that fixes every slot outside [lo, hi] maps [lo, hi] onto itself). */
    size_t lo = 0, hi = n;
    while (lo < n && order[lo] == lo) lo++;
    if (lo == n) return;
    while (hi > lo && order[hi - 1] == hi - 1) hi--;
    const size_t m = hi - lo;
    size_t maxs = 0;
    for (int f = 0; f < P->nfields; f++)
        if (P->field[f].elem_size > maxs) maxs = P->field[f].elem_size;
    char *tmp = malloc(m * maxs + 1);
    for (int f = 0; f < P->nfields; f++) {
        const size_t s = P->field[f].elem_size;
        char *a = (char *)*P->field[f].array + first * s;
PARALLEL_FOR
        for (size_t k = lo; k < hi; k++) memcpy(tmp + (k - lo) * s, a + order[k] * s, s);
        memcpy(a + lo * s, tmp, m * s);
    }
    free(tmp);
}
