/* Domain decomposition, migration and ghosts; see domain.h. */
#include "domain.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "cells.h"
#include "common.h"

/* Bisection steps per ORB cut: the cut is placed to 2^-48 of the region. */
#define ORB_BISECTION_STEPS 48

static void *xrealloc(void *p, size_t n)
{
    void *q = realloc(p, n ? n : 1);
    if (!q) {
        fprintf(stderr, "domain: out of memory (%zu bytes)\n", n);
        MPI_Abort(MPI_COMM_WORLD, 1);
    }
    return q;
}

/* Zeroed array of n elements of `size` bytes, or a stop with a message. */
static void *xcalloc(size_t n, size_t size)
{
    void *q = calloc(n ? n : 1, size);
    if (!q) {
        fprintf(stderr, "domain: out of memory (%zu bytes)\n", n * size);
        MPI_Abort(MPI_COMM_WORLD, 1);
    }
    return q;
}

void domain_init(struct domain *D, MPI_Comm comm, int periodic, double box, const struct particles *P)
{
    memset(D, 0, sizeof *D);
    D->comm = comm;
    MPI_Comm_rank(comm, &D->rank);
    MPI_Comm_size(comm, &D->nranks);
    D->periodic = periodic;
    D->box = box;
    D->node = xrealloc(NULL, (size_t)(2 * D->nranks) * sizeof *D->node);
    D->leaf = xrealloc(NULL, (size_t)D->nranks * sizeof *D->leaf);
    D->send_count = xcalloc((size_t)D->nranks, sizeof(int));
    D->recv_count = xcalloc((size_t)D->nranks, sizeof(int));
    D->record_size = P->record_size;
    MPI_Type_contiguous((int)P->record_size, MPI_BYTE, &D->record);
    MPI_Type_commit(&D->record);
    D->refresh_size = P->refresh_size;
    MPI_Type_contiguous((int)P->refresh_size, MPI_BYTE, &D->refresh);
    MPI_Type_commit(&D->refresh);
    D->built_size = P->built_size;
    MPI_Type_contiguous((int)P->built_size, MPI_BYTE, &D->built);
    MPI_Type_commit(&D->built);
    const char *check = getenv("MFMSPH_CHECK_GHOST_FIELDS");
    D->check_fixed = check && strcmp(check, "1") == 0;
}

void domain_free(struct domain *D)
{
    MPI_Type_free(&D->record);
    MPI_Type_free(&D->refresh);
    MPI_Type_free(&D->built);
    free(D->node);
    free(D->leaf);
    free(D->send_count);
    free(D->recv_count);
    free(D->send_idx);
    free(D->send_image);
    free(D->ghost_order);
    free(D->sendbuf);
    free(D->recvbuf);
    memset(D, 0, sizeof *D);
}

/* Global bounding box of the local particles of all ranks. */
static void global_bbox(const struct domain *D, const struct particles *P, double lo[3], double hi[3])
{
    double l[3] = {DBL_MAX, DBL_MAX, DBL_MAX}, h[3] = {-DBL_MAX, -DBL_MAX, -DBL_MAX};
    for (size_t i = 0; i < P->n_local; i++)
        for (int k = 0; k < 3; k++) {
            if (P->pos[i][k] < l[k]) l[k] = P->pos[i][k];
            if (P->pos[i][k] > h[k]) h[k] = P->pos[i][k];
        }
    MPI_Allreduce(l, lo, 3, MPI_DOUBLE, MPI_MIN, D->comm);
    MPI_Allreduce(h, hi, 3, MPI_DOUBLE, MPI_MAX, D->comm);
}

void domain_decompose(struct domain *D, const struct particles *P, const double *weight)
{
    D->decompositions++;
    /* Root region: the periodic box, or all of space for an open box. The cuts are
     * searched inside the particles' bounding box. */
    double blo[3], bhi[3];
    global_bbox(D, P, blo, bhi);
    struct orb_node *root = &D->node[0];
    for (int k = 0; k < 3; k++) {
        root->lo[k] = D->periodic ? 0.0 : -DBL_MAX;
        root->hi[k] = D->periodic ? D->box : DBL_MAX;
    }
    root->r0 = 0;
    root->r1 = D->nranks;
    root->left = root->right = -1;
    D->nnodes = 1;

    int *pnode = xcalloc(P->n_local + 1, sizeof(int)); /* node each local particle is in */
    int *active = xrealloc(NULL, (size_t)D->nranks * sizeof(int));
    int *slot = xrealloc(NULL, (size_t)(2 * D->nranks) * sizeof(int));
    double *cl = xrealloc(NULL, (size_t)D->nranks * sizeof(double)), *ch = xrealloc(NULL, (size_t)D->nranks * sizeof(double));
    double *target = xrealloc(NULL, (size_t)D->nranks * sizeof(double));
    /* weights below 2^53 in all, whole numbers in practice: their sums are exact, in any order */
    double *cnt = xrealloc(NULL, (size_t)D->nranks * sizeof(double));
    double *tot = xrealloc(NULL, (size_t)D->nranks * sizeof(double));
    int nactive = D->nranks > 1 ? 1 : 0;
    active[0] = 0;

    while (nactive > 0) {
        for (int n = 0; n < D->nnodes; n++) slot[n] = -1;
        for (int a = 0; a < nactive; a++) {
            struct orb_node *nd = &D->node[active[a]];
            slot[active[a]] = a;
            /* cut the longest extent of the region's occupied part */
            double best = -1.0;
            for (int k = 0; k < DIM; k++) {
                const double l = fmax(nd->lo[k], blo[k]), h = fmin(nd->hi[k], bhi[k]);
                if (h - l > best) {
                    best = h - l;
                    nd->axis = k;
                    cl[a] = l;
                    ch[a] = h;
                }
            }
            cnt[a] = 0;
        }
        for (size_t i = 0; i < P->n_local; i++)
            if (slot[pnode[i]] >= 0) cnt[slot[pnode[i]]] += weight ? weight[i] : 1.0;
        MPI_Allreduce(cnt, tot, nactive, MPI_DOUBLE, MPI_SUM, D->comm);
        for (int a = 0; a < nactive; a++) {
            const struct orb_node *nd = &D->node[active[a]];
            const int nleft = (nd->r1 - nd->r0) / 2;
            target[a] = tot[a] * nleft / (nd->r1 - nd->r0);
        }
        for (int it = 0; it < ORB_BISECTION_STEPS; it++) {
            for (int a = 0; a < nactive; a++) cnt[a] = 0;
            for (size_t i = 0; i < P->n_local; i++) {
                const int a = slot[pnode[i]];
                if (a < 0) continue;
                const int ax = D->node[pnode[i]].axis;
                if (P->pos[i][ax] < 0.5 * (cl[a] + ch[a])) cnt[a] += weight ? weight[i] : 1.0;
            }
            MPI_Allreduce(cnt, tot, nactive, MPI_DOUBLE, MPI_SUM, D->comm);
            for (int a = 0; a < nactive; a++) {
                const double mid = 0.5 * (cl[a] + ch[a]);
                if (tot[a] < target[a])
                    cl[a] = mid;
                else
                    ch[a] = mid;
            }
        }
        int nnext = 0;
        for (int a = 0; a < nactive; a++) {
            const int id = active[a];
            struct orb_node *nd = &D->node[id];
            nd->cut = 0.5 * (cl[a] + ch[a]);
            const int rm = nd->r0 + (nd->r1 - nd->r0) / 2;
            const int L = D->nnodes++, R = D->nnodes++;
            D->node[L] = *nd;
            D->node[R] = *nd;
            D->node[L].hi[nd->axis] = nd->cut;
            D->node[L].r1 = rm;
            D->node[R].lo[nd->axis] = nd->cut;
            D->node[R].r0 = rm;
            D->node[L].left = D->node[L].right = D->node[R].left = D->node[R].right = -1;
            nd->left = L;
            nd->right = R;
            if (rm - nd->r0 > 1) active[nnext++] = L;
            if (nd->r1 - rm > 1) active[nnext++] = R;
        }
        for (size_t i = 0; i < P->n_local; i++) {
            const struct orb_node *nd = &D->node[pnode[i]];
            if (nd->left >= 0) pnode[i] = P->pos[i][nd->axis] < nd->cut ? nd->left : nd->right;
        }
        nactive = nnext;
    }
    for (int n = 0; n < D->nnodes; n++)
        if (D->node[n].left < 0) D->leaf[D->node[n].r0] = n;
    free(pnode);
    free(active);
    free(slot);
    free(cl);
    free(ch);
    free(target);
    free(cnt);
    free(tot);
}

int domain_owner(const struct domain *D, const double x[3])
{
    int n = 0;
    while (D->node[n].left >= 0) n = x[D->node[n].axis] < D->node[n].cut ? D->node[n].left : D->node[n].right;
    return D->node[n].r0;
}

void domain_region(const struct domain *D, double lo[3], double hi[3])
{
    const struct orb_node *nd = &D->node[D->leaf[D->rank]];
    memcpy(lo, nd->lo, sizeof nd->lo);
    memcpy(hi, nd->hi, sizeof nd->hi);
}

void domain_wrap(const struct domain *D, struct particles *P)
{
    if (!D->periodic) return;
    const double L = D->box;
    for (size_t i = 0; i < P->n_local; i++)
        for (int k = 0; k < DIM; k++) {
            double x = P->pos[i][k];
            if (x < 0.0 || x >= L) {
                x -= L * floor(x / L);
                if (x >= L) x -= L; /* round-off of the line above */
                P->pos[i][k] = x;
            }
        }
}

/* Bytes of one record of the fields `which`. */
static size_t record_bytes(const struct domain *D, enum particle_fields which)
{
    return which == PARTICLES_ALL ? D->record_size : which == PARTICLES_REFRESHED ? D->refresh_size : D->built_size;
}

/* Exchange D->sendbuf (records of `which` fields grouped by destination, D->send_count each) for
 * D->recvbuf; returns the number of records received. With counts_known the ranks' counts are
 * those of the last exchange (a refresh of the ghosts it built), D->recv_count as it left them. */
static size_t exchange(struct domain *D, enum particle_fields which, int counts_known)
{
    const size_t size = record_bytes(D, which);
    const MPI_Datatype type = which == PARTICLES_ALL ? D->record : which == PARTICLES_REFRESHED ? D->refresh : D->built;
    if (!counts_known) MPI_Alltoall(D->send_count, 1, MPI_INT, D->recv_count, 1, MPI_INT, D->comm);
    int *sdispl = xrealloc(NULL, sizeof(int) * (size_t)D->nranks), *rdispl = xrealloc(NULL, sizeof(int) * (size_t)D->nranks);
    size_t nrecv = 0, nsent = 0;
    for (int r = 0; r < D->nranks; r++) {
        sdispl[r] = (int)nsent;
        rdispl[r] = (int)nrecv;
        nsent += (size_t)D->send_count[r];
        nrecv += (size_t)D->recv_count[r];
        if (r != D->rank && D->send_count[r] > 0) {
            D->messages_sent += 1.0;
            D->bytes_sent += (double)D->send_count[r] * (double)size;
        }
    }
    if (nrecv * size > D->recvcap) {
        D->recvcap = nrecv * size;
        D->recvbuf = xrealloc(D->recvbuf, D->recvcap);
    }
    MPI_Alltoallv(D->sendbuf, D->send_count, sdispl, type, D->recvbuf, D->recv_count, rdispl, type,
                  D->comm);
    free(sdispl);
    free(rdispl);
    return nrecv;
}

/* Room for `bytes` in the send buffer. */
static void reserve_send(struct domain *D, size_t bytes)
{
    if (bytes > D->sendcap) {
        D->sendcap = bytes;
        D->sendbuf = xrealloc(D->sendbuf, D->sendcap);
    }
}

void domain_migrate(struct domain *D, struct particles *P)
{
    P->n_ghost = 0;
    D->nsend = D->nself = 0;
    int *dest = xrealloc(NULL, sizeof(int) * (P->n_local + 1));
    memset(D->send_count, 0, sizeof(int) * (size_t)D->nranks);
    size_t nleave = 0;
    for (size_t i = 0; i < P->n_local; i++) {
        dest[i] = domain_owner(D, P->pos[i]);
        if (dest[i] != D->rank) {
            D->send_count[dest[i]]++;
            nleave++;
        }
    }
    reserve_send(D, nleave * D->record_size);
    size_t *offset = xrealloc(NULL, sizeof(size_t) * (size_t)D->nranks);
    size_t o = 0;
    for (int r = 0; r < D->nranks; r++) {
        offset[r] = o;
        o += (size_t)D->send_count[r];
    }
    size_t keep = 0;
    for (size_t i = 0; i < P->n_local; i++) {
        if (dest[i] != D->rank) {
            particles_pack(P, i, D->sendbuf + (offset[dest[i]]++) * D->record_size);
        } else {
            if (keep != i) particles_copy(P, keep, i);
            keep++;
        }
    }
    const size_t nrecv = exchange(D, PARTICLES_ALL, 0);
    particles_reserve(P, keep + nrecv);
    for (size_t k = 0; k < nrecv; k++) particles_unpack(P, keep + k, D->recvbuf + k * D->record_size);
    P->n_local = keep + nrecv;
    free(dest);
    free(offset);
}

double domain_imbalance(const struct domain *D, double work)
{
    double *all = xrealloc(NULL, (size_t)D->nranks * sizeof *all), max = 0.0, sum = 0.0;
    MPI_Allgather(&work, 1, MPI_DOUBLE, all, 1, MPI_DOUBLE, D->comm); /* one collective, not a max and a sum */
    for (int r = 0; r < D->nranks; r++) {
        max = fmax(max, all[r]);
        sum += all[r];
    }
    free(all);
    return sum > 0.0 ? max * D->nranks / sum : 1.0;
}

/* The periodic shift of image n (-1, 0 or 1 box sides) along one axis [length]. */
static inline double image_shift(const struct domain *D, int n) { return n * D->box; }

/* Squared distance from point y to the box [lo, hi]. */
static double box_dist2(const double y[3], const double lo[3], const double hi[3])
{
    double d2 = 0.0;
    for (int k = 0; k < DIM; k++) {
        const double d = y[k] < lo[k] ? lo[k] - y[k] : (y[k] > hi[k] ? y[k] - hi[k] : 0.0);
        d2 += d * d;
    }
    return d2;
}

/* One pending ghost: local slot, destination rank and periodic image (box sides per axis). */
struct ghost_req {
    size_t idx;
    int rank;
    signed char image[3];
};

struct ghost_list {
    struct ghost_req *v;
    size_t n, cap;
};

/* Append every rank whose region lies within sqrt(w2) of y (except `skip`) to the list. */
static void query_ranks(const struct domain *D, int n, const double y[3], double w2, int skip, size_t idx,
                        const signed char image[3], struct ghost_list *gl)
{
    const struct orb_node *nd = &D->node[n];
    if (box_dist2(y, nd->lo, nd->hi) >= w2) return;
    if (nd->left >= 0) {
        query_ranks(D, nd->left, y, w2, skip, idx, image, gl);
        query_ranks(D, nd->right, y, w2, skip, idx, image, gl);
        return;
    }
    if (nd->r0 == skip) return;
    if (gl->n == gl->cap) {
        gl->cap = gl->cap ? 2 * gl->cap : 1024;
        gl->v = xrealloc(gl->v, gl->cap * sizeof *gl->v);
    }
    gl->v[gl->n++] = (struct ghost_req){idx, nd->r0, {image[0], image[1], image[2]}};
}

/* 1 when send_idx entry s is one of this rank's records for itself. */
static int is_self_record(const struct domain *D, size_t s) { return s >= D->self_send && s - D->self_send < D->nself; }

/* Pack the fields `which` of the ghost records listed in D->send_idx for other ranks, with their
 * shifts applied where the position is among them (this rank's own are copied by fill_ghost
 * instead). */
static void pack_ghosts(struct domain *D, const struct particles *P, enum particle_fields which)
{
    const size_t size = record_bytes(D, which);
    reserve_send(D, (D->nsend - D->nself) * size);
    /* this rank's own records are one stretch [self_send, self_send + nself): record s goes to
     * buffer slot s, or s - nself after the stretch, and the records are packed independently */
PARALLEL_FOR
    for (size_t s = 0; s < D->nsend; s++) {
        if (is_self_record(D, s)) continue;
        char *rec = D->sendbuf + (s < D->self_send ? s : s - D->nself) * size;
        particles_pack_fields(P, D->send_idx[s], rec, which);
        if (which == PARTICLES_REFRESHED) continue; /* the position stays as the build shifted it */
        double x[3]; /* the position is the first field of a record */
        memcpy(x, rec, sizeof x);
        for (int k = 0; k < 3; k++) x[k] += image_shift(D, D->send_image[s][k]);
        memcpy(rec, x, sizeof x);
    }
}

/* Where record k in received order comes from: 1 for this rank's own (*at: its index in send_idx),
 * 0 for another rank's (*at: its index in the receive buffer). */
static int ghost_source(const struct domain *D, size_t k, size_t *at)
{
    if (k >= D->self_recv && k - D->self_recv < D->nself) {
        *at = D->self_send + (k - D->self_recv);
        return 1;
    }
    *at = k < D->self_recv ? k : k - D->nself;
    return 0;
}

/* Ghost slot `slot` from record k in received order (the lower ranks' records, this rank's
 * own, the higher ranks'): this rank's own straight from its local slot with the shift applied
 * (the same sum a packed record gets), the others' from the receive buffer. */
static void fill_ghost(const struct domain *D, struct particles *P, size_t slot, size_t k, enum particle_fields which)
{
    size_t at;
    if (ghost_source(D, k, &at)) {
        particles_copy_fields(P, slot, D->send_idx[at], which);
        if (which != PARTICLES_REFRESHED)
            for (int c = 0; c < 3; c++) P->pos[slot][c] += image_shift(D, D->send_image[at][c]);
    } else {
        const size_t size = record_bytes(D, which);
        particles_unpack_fields(P, slot, D->recvbuf + at * size, which);
    }
}

/* The position of record k in received order, as fill_ghost gives it to its slot. */
static void ghost_position(const struct domain *D, const struct particles *P, size_t k, double x[3])
{
    size_t at;
    if (ghost_source(D, k, &at))
        for (int c = 0; c < 3; c++) x[c] = P->pos[D->send_idx[at]][c] + image_shift(D, D->send_image[at][c]);
    else
        memcpy(x, D->recvbuf + at * record_bytes(D, PARTICLES_BUILT), 3 * sizeof(double)); /* the first field */
}

void domain_build_ghosts(struct domain *D, struct particles *P, double width, struct cell_grid *G)
{
    if (D->periodic && 2.0 * width > D->box) {
        if (D->rank == 0)
            fprintf(stderr, "error: the box (BoxSize %g) is smaller than two kernel supports (2 x %g); "
                            "use more particles or smaller smoothing lengths\n", D->box, width);
        MPI_Abort(D->comm, 1);
    }
    P->n_ghost = 0;
    double lo[3], hi[3];
    domain_region(D, lo, hi);
    const double w2 = width * width;
    struct ghost_list gl = {0};
    for (size_t i = 0; i < P->n_local; i++) {
        const double *x = P->pos[i];
        int interior = 1;
        for (int k = 0; k < DIM; k++)
            if (x[k] - lo[k] < width || hi[k] - x[k] < width) interior = 0;
        if (interior) continue;
        /* periodic images that can lie within `width` of the box */
        int smin[3] = {0, 0, 0}, smax[3] = {0, 0, 0};
        if (D->periodic)
            for (int k = 0; k < DIM; k++) {
                if (x[k] < width) smax[k] = 1;
                if (x[k] > D->box - width) smin[k] = -1;
            }
        for (int sx = smin[0]; sx <= smax[0]; sx++)
            for (int sy = smin[1]; sy <= smax[1]; sy++)
                for (int sz = smin[2]; sz <= smax[2]; sz++) {
                    const signed char image[3] = {(signed char)sx, (signed char)sy, (signed char)sz};
                    const double shift[3] = {image_shift(D, sx), image_shift(D, sy), image_shift(D, sz)};
                    const double y[3] = {x[0] + shift[0], x[1] + shift[1], x[2] + shift[2]};
                    const int self = (sx == 0 && sy == 0 && sz == 0) ? D->rank : -1;
                    query_ranks(D, 0, y, w2, self, i, image, &gl);
                }
    }
    /* group by destination rank, keeping the order within each */
    memset(D->send_count, 0, sizeof(int) * (size_t)D->nranks);
    for (size_t g = 0; g < gl.n; g++) D->send_count[gl.v[g].rank]++;
    size_t *offset = xrealloc(NULL, sizeof(size_t) * (size_t)D->nranks);
    size_t o = 0;
    for (int r = 0; r < D->nranks; r++) {
        offset[r] = o;
        o += (size_t)D->send_count[r];
    }
    D->nsend = gl.n;
    D->nself = (size_t)D->send_count[D->rank];
    D->self_send = offset[D->rank];
    D->send_count[D->rank] = 0; /* copied, not exchanged */
    D->send_idx = xrealloc(D->send_idx, (gl.n + 1) * sizeof *D->send_idx);
    D->send_image = xrealloc(D->send_image, (gl.n + 1) * sizeof *D->send_image);
    for (size_t g = 0; g < gl.n; g++) {
        const size_t s = offset[gl.v[g].rank]++;
        D->send_idx[s] = gl.v[g].idx;
        memcpy(D->send_image[s], gl.v[g].image, sizeof gl.v[g].image);
    }
    free(offset);
    free(gl.v);
    /* the fields the density pass reads (the refresh after it sends the others) */
    pack_ghosts(D, P, PARTICLES_BUILT);
    const size_t nrecv = exchange(D, PARTICLES_BUILT, 0) + D->nself;
    D->self_recv = 0;
    for (int r = 0; r < D->rank; r++) D->self_recv += (size_t)D->recv_count[r];
    particles_reserve(P, P->n_local + nrecv);
    D->ghost_order = xrealloc(D->ghost_order, (nrecv + 1) * sizeof *D->ghost_order);
    size_t *order = NULL;
    if (G) { /* the records sorted by the cells of their positions, and the slots filled in that order */
        double(*x)[3] = xrealloc(NULL, (nrecv + 1) * sizeof *x);
PARALLEL_FOR
        for (size_t k = 0; k < nrecv; k++) ghost_position(D, P, k, x[k]);
        order = cells_order(G, (const double(*)[3])x, nrecv, P->n_local, G->gstart);
        free(x);
    }
PARALLEL_FOR
    for (size_t j = 0; j < nrecv; j++) {
        D->ghost_order[j] = order ? order[j] : j;
        fill_ghost(D, P, P->n_local + j, D->ghost_order[j], PARTICLES_BUILT);
    }
    free(order);
    P->n_ghost = nrecv;
}

void domain_refresh_ghost_field(struct domain *D, struct particles *P, void *array, size_t elem)
{
    char *const a = array;
    const size_t nrem = D->nsend - D->nself;
    char *send = xrealloc(NULL, nrem * elem + 1);
    for (size_t s = 0; s < D->nsend; s++)
        if (!is_self_record(D, s))
            memcpy(send + (s < D->self_send ? s : s - D->nself) * elem, a + D->send_idx[s] * elem, elem);
    int *scount = xrealloc(NULL, 4 * sizeof(int) * (size_t)D->nranks), *rcount = scount + D->nranks,
        *sdispl = rcount + D->nranks, *rdispl = sdispl + D->nranks;
    size_t nrecv = 0, nsent = 0;
    for (int r = 0; r < D->nranks; r++) { /* the counts of the last ghost exchange, in bytes */
        scount[r] = D->send_count[r] * (int)elem;
        rcount[r] = D->recv_count[r] * (int)elem;
        sdispl[r] = (int)(nsent * elem);
        rdispl[r] = (int)(nrecv * elem);
        nsent += (size_t)D->send_count[r];
        nrecv += (size_t)D->recv_count[r];
    }
    char *recv = xrealloc(NULL, nrecv * elem + 1);
    MPI_Alltoallv(send, scount, sdispl, MPI_BYTE, recv, rcount, rdispl, MPI_BYTE, D->comm);
    if (nrecv + D->nself != P->n_ghost) {
        fprintf(stderr, "domain: ghost field refresh received %zu values for %zu ghosts\n", nrecv + D->nself,
                P->n_ghost);
        MPI_Abort(D->comm, 1);
    }
    for (size_t k = 0; k < P->n_ghost; k++) { /* as fill_ghost places the records */
        size_t at;
        const int self = ghost_source(D, D->ghost_order[k], &at);
        memcpy(a + (P->n_local + k) * elem, self ? a + D->send_idx[at] * elem : recv + at * elem, elem);
    }
    free(send);
    free(recv);
    free(scount);
}

size_t domain_changed_fixed_fields(const struct domain *D, const struct particles *P, int *field, uint64_t *id)
{
    size_t bad = 0;
    for (size_t k = 0; k < P->n_ghost; k++) {
        size_t at;
        if (!ghost_source(D, D->ghost_order[k], &at)) continue;
        const size_t g = P->n_local + k, o = D->send_idx[at];
        for (int f = 0; f < P->nfields; f++) {
            if (P->field[f].refreshed) continue;
            const size_t s = P->field[f].elem_size;
            const char *a = (const char *)*P->field[f].array;
            int same = 1;
            if ((void *)P->pos == *P->field[f].array) /* the image's position is its original's, shifted */
                for (int c = 0; c < 3; c++) same &= P->pos[g][c] == P->pos[o][c] + image_shift(D, D->send_image[at][c]);
            else
                same = memcmp(a + g * s, a + o * s, s) == 0;
            if (!same && bad++ == 0) {
                *field = f;
                *id = P->id[o];
            }
        }
    }
    return bad;
}

/* The check of D->check_fixed: stop where domain_changed_fixed_fields finds any. */
static void check_fixed_fields(const struct domain *D, const struct particles *P)
{
    int f = -1;
    uint64_t id = 0;
    const size_t bad = domain_changed_fixed_fields(D, P, &f, &id);
    if (bad == 0) return;
    fprintf(stderr, "domain: ghost refresh: field %d (%zu bytes) of particle ID %llu (and %zu more) changed since "
                    "the ghosts were built, but the refresh leaves it out\n",
            f, P->field[f].elem_size, (unsigned long long)id, bad - 1);
    MPI_Abort(D->comm, 1);
}

void domain_refresh_ghosts(struct domain *D, struct particles *P, enum particle_fields which)
{
    pack_ghosts(D, P, which);
    const size_t nrecv = exchange(D, which, 1) + D->nself;
    if (nrecv != P->n_ghost) {
        fprintf(stderr, "domain: ghost refresh received %zu records for %zu ghosts\n", nrecv, P->n_ghost);
        MPI_Abort(D->comm, 1);
    }
PARALLEL_FOR
    for (size_t k = 0; k < nrecv; k++) fill_ghost(D, P, P->n_local + k, D->ghost_order[k], which);
    if (D->check_fixed && which == PARTICLES_REFRESHED) check_fixed_fields(D, P);
}
