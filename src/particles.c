/* Particle storage; see particles.h. */
#include "particles.h"
#include "common.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* add_field's last argument: a field fixed from the ghosts' build to the force loop, one a refresh
 * sends, or one a refresh sends that a ghost's build sends too (struct particle_field). */
enum field_kind { FIXED, REFRESHED, REFRESHED_BUILT };

/* Register a field of that kind. */
static void add_field(struct particles *P, void **array, size_t elem_size, enum field_kind kind)
{
    const int refreshed = kind != FIXED, built = kind != REFRESHED;
    if (elem_size == 0) return;
    if (P->nfields == PARTICLES_MAX_FIELDS) {
        fprintf(stderr, "particles: more than %d fields\n", PARTICLES_MAX_FIELDS);
        exit(1);
    }
    P->field[P->nfields++] = (struct particle_field){array, elem_size, refreshed, built};
    P->record_size += elem_size;
    if (refreshed) P->refresh_size += elem_size;
    if (built) P->built_size += elem_size;
}

void particles_init(struct particles *P, size_t hydro_size, size_t surften_size)
{
    memset(P, 0, sizeof *P);
    add_field(P, (void **)&P->pos, sizeof *P->pos, FIXED);
    add_field(P, (void **)&P->vel, sizeof *P->vel, FIXED);
    add_field(P, (void **)&P->vel_pred, sizeof *P->vel_pred, FIXED);
    add_field(P, (void **)&P->acc, sizeof *P->acc, FIXED);
    add_field(P, (void **)&P->mass, sizeof *P->mass, FIXED);
    add_field(P, (void **)&P->H, sizeof *P->H, REFRESHED_BUILT); /* the density pass's pair test */
    add_field(P, (void **)&P->wsum, sizeof *P->wsum, REFRESHED);
    add_field(P, (void **)&P->dwsum_dH, sizeof *P->dwsum_dH, REFRESHED);
    add_field(P, (void **)&P->rho, sizeof *P->rho, REFRESHED);
    add_field(P, (void **)&P->pressure, sizeof *P->pressure, REFRESHED);
    add_field(P, (void **)&P->csound, sizeof *P->csound, REFRESHED);
    add_field(P, (void **)&P->id, sizeof *P->id, FIXED);
    add_field(P, (void **)&P->phase, sizeof *P->phase, FIXED);
#ifdef BOX_BND_PARTICLES
    add_field(P, (void **)&P->wall, sizeof *P->wall, REFRESHED);
    add_field(P, (void **)&P->wall_normal, sizeof *P->wall_normal, REFRESHED);
    add_field(P, (void **)&P->wall_gap, sizeof *P->wall_gap, REFRESHED);
#endif
#ifdef INDIVIDUAL_TIMESTEPS
    add_field(P, (void **)&P->bin, sizeof *P->bin, REFRESHED);
    add_field(P, (void **)&P->active, sizeof *P->active, REFRESHED);
    add_field(P, (void **)&P->need, sizeof *P->need, REFRESHED);
    add_field(P, (void **)&P->acc_fast, sizeof *P->acc_fast, REFRESHED);
#endif
    add_field(P, &P->hydro, hydro_size, REFRESHED);
    add_field(P, &P->surften, surften_size, REFRESHED);
}

void particles_reserve(struct particles *P, size_t n)
{
    if (n <= P->capacity) return;
    /* n and a spare of 1/PARTICLES_SPARE: a slot costs every field's bytes, so growing by 1.5
     * would leave up to a third of the largest allocation unused (and touched: new slots are
     * zeroed); the ghost count changes by far less than the spare from one step to the next */
    const size_t cap = n + n / PARTICLES_SPARE + 64;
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

/* Copy one element of a field of s bytes. The sizes the engine's own fields have get copies of
 * a fixed size, which compile to moves: a library call per field and particle was 4-9 % of a
 * run (every ghost refresh copies every field of every ghost, the cell sort every moved one). */
static inline void copy_elem(char *restrict dst, const char *restrict src, size_t s)
{
    switch (s) {
    case 4: memcpy(dst, src, 4); return;
    case 8: memcpy(dst, src, 8); return;
    case 24: memcpy(dst, src, 24); return;
    default: memcpy(dst, src, s); return;
    }
}

/* Whether a transfer of the fields `which` moves field f. */
static inline int moves(const struct particle_field *f, enum particle_fields which)
{
    return which == PARTICLES_ALL || (which == PARTICLES_REFRESHED ? f->refreshed : f->built);
}

void particles_copy_fields(struct particles *P, size_t to, size_t from, enum particle_fields which)
{
    for (int f = 0; f < P->nfields; f++) {
        if (!moves(&P->field[f], which)) continue;
        const size_t s = P->field[f].elem_size;
        char *a = *P->field[f].array;
        copy_elem(a + to * s, a + from * s, s);
    }
}

void particles_pack_fields(const struct particles *P, size_t i, char *buf, enum particle_fields which)
{
    for (int f = 0; f < P->nfields; f++) {
        if (!moves(&P->field[f], which)) continue;
        const size_t s = P->field[f].elem_size;
        copy_elem(buf, (const char *)*P->field[f].array + i * s, s);
        buf += s;
    }
}

void particles_unpack_fields(struct particles *P, size_t i, const char *buf, enum particle_fields which)
{
    for (int f = 0; f < P->nfields; f++) {
        if (!moves(&P->field[f], which)) continue;
        const size_t s = P->field[f].elem_size;
        copy_elem((char *)*P->field[f].array + i * s, buf, s);
        buf += s;
    }
}

void particles_copy(struct particles *P, size_t to, size_t from) { particles_copy_fields(P, to, from, PARTICLES_ALL); }

void particles_pack(const struct particles *P, size_t i, char *buf) { particles_pack_fields(P, i, buf, PARTICLES_ALL); }

void particles_unpack(struct particles *P, size_t i, const char *buf)
{
    particles_unpack_fields(P, i, buf, PARTICLES_ALL);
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
    /* In place, one cycle of the permutation at a time, so that the scratch is one element of
     * a field, not a copy of the stretch (the ghosts' stretch is all of them, and the method's
     * block the largest field). The cycles are found once: their first slots, lead[]. */
    const size_t m = hi - lo;
    unsigned char *seen = calloc(m, 1);
    size_t *lead = malloc((m / 2 + 1) * sizeof *lead), nlead = 0;
    if (!seen || !lead) {
        fprintf(stderr, "particles: out of memory for a permutation of %zu slots\n", m);
        exit(1);
    }
    for (size_t k = lo; k < hi; k++) {
        if (seen[k - lo] || order[k] == k) continue;
        lead[nlead++] = k;
        for (size_t j = k; !seen[j - lo]; j = order[j]) seen[j - lo] = 1;
    }
    free(seen);
PARALLEL_FOR
    for (int f = 0; f < P->nfields; f++) {
        const size_t s = P->field[f].elem_size;
        char *a = (char *)*P->field[f].array + first * s;
        char *tmp = malloc(s);
        if (!tmp) {
            fprintf(stderr, "particles: out of memory for a permutation\n");
            exit(1);
        }
        /* slot j receives old slot order[j]: walk the cycle from its first slot, whose old
         * content (in tmp) goes to the slot that names it */
        for (size_t c = 0; c < nlead; c++) {
            const size_t k = lead[c];
            copy_elem(tmp, a + k * s, s);
            size_t j = k;
            for (size_t from = order[j]; from != k; j = from, from = order[j]) copy_elem(a + j * s, a + from * s, s);
            copy_elem(a + j * s, tmp, s);
        }
        free(tmp);
    }
    free(lead);
}
