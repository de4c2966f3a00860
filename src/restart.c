/* Restart files; see restart.h.
 *
 * Layout of restart.<rank>: struct restart_header, the ORB tree (nnodes struct orb_node),
 * n_local packed particles, where the header's state.work_valid is 1 n_local doubles (the
 * particles' decomposition weights), and a 64-bit FNV-1a checksum of everything before it. */
#include "restart.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include "common.h"
#include "mpiutil.h"
#include "timeline.h"

/* Format 3: checksum, run identity, range checks; 4: MFM's block is 40 B (3D) shorter, its
 * limiter factors sharing their bytes with the gradient loop's scratch; 5: the decomposition
 * weights; 6: SPH's block is 8 B shorter (no velocity-divergence diagnostic). */
#define RESTART_MAGIC "MFMSPH-RESTART-6"
enum { FORMAT_AT = sizeof RESTART_MAGIC - 2 }; /* index of the format digit, the magic's last character */
#define PATHLEN 4200
#define FNV_OFFSET 1469598103934665603ull
#define FNV_PRIME 1099511628211ull

/* Fixed-size header at the start of every restart file. */
struct restart_header {
    char magic[16];            /* RESTART_MAGIC without its NUL */
    int nranks;                /* ranks that wrote the set */
    int rank;                  /* this file's rank */
    size_t record_size;        /* bytes of one packed particle */
    size_t n_local;            /* particles in this file */
    int nnodes;                /* ORB tree nodes */
    char config[1024];         /* Config.sh flags of the build that wrote it */
    struct restart_state state;
    struct restart_identity id;
};

/* Zeroed memory, or a stop with a message (restart files are read and written by every rank). */
static void *restart_alloc(size_t n)
{
    void *p = calloc(1, n ? n : 1);
    if (!p) {
        fprintf(stderr, "error: out of memory (%zu bytes) for the restart files\n", n);
        MPI_Abort(MPI_COMM_WORLD, 1);
    }
    return p;
}

/* FNV-1a over n bytes, continuing from h. */
static uint64_t checksum_add(uint64_t h, const void *p, size_t n)
{
    const unsigned char *b = p;
    for (size_t k = 0; k < n; k++) h = (h ^ b[k]) * FNV_PRIME;
    return h;
}

/* Tags a resumed run may change. */
static int may_change(const char *tag)
{
    static const char *const free_tags[] = {"InitCondFile", "OutputDir", "TimeMax", "TimeLimitCPU",
                                            "CpuTimeBetRestartFile", "MinSizeTimestep"};
    for (size_t k = 0; k < sizeof free_tags / sizeof free_tags[0]; k++)
        if (strcmp(tag, free_tags[k]) == 0) return 1;
    return 0;
}

void restart_identity_params(struct restart_identity *id, const struct param_def *defs, int ndefs,
                             const struct run_params *rp)
{
    memset(id->fixed, 0, sizeof id->fixed);
    id->nfixed = 0;
    id->box = rp->BoxSize;
    id->nphases = rp->nphases;
    for (int k = 0; k < ndefs && id->nfixed < RESTART_MAX_FIXED; k++) {
        const struct param_def *d = &defs[k];
        if (may_change(d->tag) || d->type == PARAM_STRING) continue;
        struct restart_fixed *f = &id->fixed[id->nfixed++];
        snprintf(f->tag, sizeof f->tag, "%s", d->tag);
        if (d->type == PARAM_DOUBLE) snprintf(f->value, sizeof f->value, "%.17g", *(const double *)d->dest);
        else if (d->type == PARAM_INT) snprintf(f->value, sizeof f->value, "%d", *(const int *)d->dest);
        else {
            const struct param_list *l = d->dest;
            for (int i = 0; i < l->n; i++) {
                const size_t used = strlen(f->value);
                snprintf(f->value + used, sizeof f->value - used, "%s%.17g", i ? "," : "", l->v[i]);
            }
        }
    }
}

static void file_name(char *buf, size_t len, const char *outdir, int rank)
{
    snprintf(buf, len, "%s/restartfiles/restart.%d", outdir, rank);
}

/* fwrite that adds what it writes to the checksum; returns 0 or -1. */
static int write_sum(FILE *f, const void *p, size_t n, uint64_t *sum)
{
    *sum = checksum_add(*sum, p, n);
    return n == 0 || fwrite(p, n, 1, f) == 1 ? 0 : -1;
}

int restart_write(const char *outdir, MPI_Comm comm, const struct restart_identity *id,
                  const struct restart_state *rs, const struct domain *D, const struct particles *P,
                  const double *work, char *err, size_t errlen)
{
    char dir[PATHLEN], path[PATHLEN], tmp[PATHLEN + 8];
    snprintf(dir, sizeof dir, "%s/restartfiles", outdir);
    if (D->rank == 0) mkdir(dir, 0755);
    MPI_Barrier(comm);
    file_name(path, sizeof path, outdir, D->rank);
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    struct restart_header *h = restart_alloc(sizeof *h);
    memcpy(h->magic, RESTART_MAGIC, sizeof h->magic);
    h->nranks = D->nranks;
    h->rank = D->rank;
    h->record_size = P->record_size;
    h->n_local = P->n_local;
    h->nnodes = D->nnodes;
    snprintf(h->config, sizeof h->config, "%s", MFMSPH_CONFIG_LINES);
    h->state = *rs;
    h->id = *id;
    int failed = 0;
    FILE *f = fopen(tmp, "wb");
    if (!f) {
        snprintf(err, errlen, "cannot create restart file '%s': %s", tmp, strerror(errno));
        failed = 1;
    } else {
        uint64_t sum = FNV_OFFSET;
        char *rec = restart_alloc(P->record_size);
        failed |= write_sum(f, h, sizeof *h, &sum) != 0;
        failed |= write_sum(f, D->node, sizeof *D->node * (size_t)D->nnodes, &sum) != 0;
        for (size_t i = 0; i < P->n_local && !failed; i++) {
            particles_pack(P, i, rec);
            failed |= write_sum(f, rec, P->record_size, &sum) != 0;
        }
        free(rec);
        if (rs->work_valid && !failed) failed |= write_sum(f, work, sizeof *work * P->n_local, &sum) != 0;
        failed |= fwrite(&sum, sizeof sum, 1, f) != 1;
        failed |= fclose(f) != 0;
        if (failed) {
            snprintf(err, errlen, "writing restart file '%s' failed (disk full?); the earlier restart files are kept",
                     tmp);
            remove(tmp);
        }
    }
    free(h);
    /* rename only once every rank has its complete file */
    if (mpi_agree_on_error(comm, failed, err, errlen)) {
        remove(tmp);
        return -1;
    }
    if (rename(tmp, path) != 0) {
        snprintf(err, errlen, "cannot rename '%s' to '%s': %s", tmp, path, strerror(errno));
        failed = 1;
    }
    return mpi_agree_on_error(comm, failed, err, errlen);
}

/* ---------------------------------------------------------------- reading */

/* The ORB tree of nranks leaves: node 0 covers all ranks, inner nodes split their rank
 * range between two later nodes, leaves hold one rank each, every rank has one leaf.
 * Returns NULL, or what is wrong. */
static const char *check_tree(const struct orb_node *node, int nnodes, int nranks)
{
    if (nnodes != 2 * nranks - 1) return "the domain tree has the wrong number of nodes";
    if (node[0].r0 != 0 || node[0].r1 != nranks) return "the domain tree's root does not cover all ranks";
    int leaves = 0;
    for (int n = 0; n < nnodes; n++) {
        const struct orb_node *nd = &node[n];
        if (!(nd->r0 >= 0 && nd->r1 <= nranks && nd->r0 < nd->r1)) return "a domain tree node has a bad rank range";
        for (int k = 0; k < 3; k++)
            if (isnan(nd->lo[k]) || isnan(nd->hi[k])) return "a domain tree node has a NaN bound";
        if (nd->left < 0) {
            if (nd->right >= 0 || nd->r1 != nd->r0 + 1) return "a domain tree leaf is malformed";
            leaves++;
            continue;
        }
        if (nd->left <= n || nd->right <= n || nd->left >= nnodes || nd->right >= nnodes || nd->left == nd->right)
            return "a domain tree node has a bad child index";
        if (nd->axis < 0 || nd->axis >= DIM || !isfinite(nd->cut)) return "a domain tree node has a bad cut";
        const struct orb_node *L = &node[nd->left], *R = &node[nd->right];
        if (L->r0 != nd->r0 || L->r1 != R->r0 || R->r1 != nd->r1) return "a domain tree node's children split its "
                                                                            "ranks wrongly";
    }
    return leaves == nranks ? NULL : "the domain tree does not have one leaf per rank";
}

/* Range checks of the scalar state against the run's parameters; NULL or what is wrong. */
static const char *check_state(const struct restart_state *s, const struct run_params *rp)
{
    const struct timeline *T = &rp->timeline;
    if (s->step < 0) return "the step number is negative";
    if (!isfinite(s->t) || s->t < T->t0 - T->eps) return "the time is not finite or before TimeBegin";
    if (s->snap < 1 || s->snap >= T->nsnap) return "the snapshot number is out of range";
    if (timeline_snapshot_time(T, s->snap - 1) > s->t + T->eps || timeline_snapshot_time(T, s->snap) < s->t - T->eps)
        return "the snapshot number does not match the time";
    if (!(s->width > 0.0) || !isfinite(s->width)) return "the ghost-layer width is not positive and finite";
    if (!(s->cpu_seconds >= 0.0) || !isfinite(s->cpu_seconds) || !(s->wall_seconds >= 0.0) ||
        !isfinite(s->wall_seconds))
        return "the run's cost so far is negative or not finite";
    for (int p = 0; p < T_NPHASES; p++)
        if (!(s->phase_seconds[p] >= 0.0) || !isfinite(s->phase_seconds[p])) return "a phase time is bad";
    if (s->updates < 0) return "the particle-update count is negative";
    if (s->bins_depth < 0 || s->bins_depth > 16) return "the time-bin depth is out of range";
    if (s->work_valid != 0 && s->work_valid != 1) return "the decomposition-weights flag is neither 0 nor 1";
    return NULL;
}

/* The identity against the run's; 0, or -1 with msg naming what differs. */
static int check_identity(const struct restart_identity *have, const struct restart_identity *want,
                          const char *path, char *msg, size_t len)
{
    if (have->run_id != want->run_id) {
        snprintf(msg, len, "restart file '%s' belongs to another run (run id %016llx) than the one whose output "
                 "OutputDir holds (run id %016llx in OutputDir/run_id): it was copied in or left by an earlier run",
                 path, (unsigned long long)have->run_id, (unsigned long long)want->run_id);
        return -1;
    }
    if (have->nfixed < 0 || have->nfixed > RESTART_MAX_FIXED || have->ntot <= 0 || !(have->box > 0.0) ||
        have->nphases < 1 || have->nphases > MAX_PHASES) {
        snprintf(msg, len, "restart file '%s' is damaged (its run identity is out of range)", path);
        return -1;
    }
    if (want->ntot > 0 && have->ntot != want->ntot) {
        snprintf(msg, len, "restart file '%s' is of a run of %lld particles, not %lld", path, have->ntot, want->ntot);
        return -1;
    }
    for (int k = 0; k < want->nfixed; k++) {
        const struct restart_fixed *w = &want->fixed[k];
        int j = 0;
        while (j < have->nfixed && strncmp(have->fixed[j].tag, w->tag, sizeof w->tag) != 0) j++;
        if (j == have->nfixed) {
            snprintf(msg, len, "restart file '%s' was written without parameter '%s'; resume it with the parameters "
                     "it was written with", path, w->tag);
            return -1;
        }
        if (strncmp(have->fixed[j].value, w->value, sizeof w->value) != 0) {
            snprintf(msg, len, "parameter '%s' is %s in the parameter file but was %.*s when the restart files were "
                     "written; a resumed run must keep it (start the run afresh to change it)", w->tag, w->value,
                     (int)sizeof have->fixed[j].value, have->fixed[j].value);
            return -1;
        }
    }
    if (have->box != want->box || have->nphases != want->nphases) {
        snprintf(msg, len, "restart file '%s' is of a run with BoxSize %g and %d phases, the parameter file has "
                 "BoxSize %g and %d phases", path, have->box, have->nphases, want->box, want->nphases);
        return -1;
    }
    return 0;
}

/* Every local particle finite and in range; NULL or what is wrong (the row in row). */
static const char *check_particles(const struct particles *P, const struct run_params *rp, int periodic, size_t *row)
{
    for (size_t i = 0; i < P->n_local; i++) {
        *row = i;
        for (int k = 0; k < 3; k++)
            if (!isfinite(P->pos[i][k]) || !isfinite(P->vel[i][k]) || !isfinite(P->vel_pred[i][k]))
                return "a position or velocity is not finite";
        if (periodic)
            for (int k = 0; k < DIM; k++)
                if (P->pos[i][k] < -rp->BoxSize || P->pos[i][k] > 2.0 * rp->BoxSize) return "a position is far outside "
                                                                                            "the box";
        if (!(P->mass[i] > 0.0) || !isfinite(P->mass[i])) return "a mass is not positive and finite";
        if (!(P->H[i] > 0.0) || !isfinite(P->H[i])) return "a smoothing length is not positive and finite";
        if (P->phase[i] < 0 || P->phase[i] >= rp->nphases) return "a phase is not one of the parameter file's";
    }
    return NULL;
}

/* Read, check and unpack this rank's file; 0 or -1 with err (this rank's view only). */
static int read_local(const char *path, const struct domain *D, const struct restart_identity *id,
                      const struct run_params *rp, struct restart_header *h, struct orb_node *nodes,
                      struct particles *P, double **work, size_t *work_cap, char *err, size_t errlen)
{
    FILE *f = fopen(path, "rb");
    if (!f) {
        snprintf(err, errlen, "cannot open restart file '%s': %s (was the run started with this OutputDir and %d "
                 "ranks?)", path, strerror(errno), D->nranks);
        return -1;
    }
    struct stat st;
    const long long size = fstat(fileno(f), &st) == 0 ? (long long)st.st_size : -1;
    const size_t nread = fread(h, 1, sizeof *h, f);
    int failed = 1;
    const long long fixed_part = (long long)sizeof *h + (long long)sizeof(uint64_t);
    /* bytes of each particle: its record, and its weight where the file has them */
    const long long per_particle = nread == sizeof *h ? (long long)h->record_size +
                                                            (h->state.work_valid == 1 ? (long long)sizeof **work : 0)
                                                      : 1;
    if (nread >= sizeof h->magic && memcmp(h->magic, RESTART_MAGIC, FORMAT_AT) == 0 &&
        h->magic[FORMAT_AT] != RESTART_MAGIC[FORMAT_AT]) {
        snprintf(err, errlen, "restart file '%s' has format %c, this build reads format %c: resume it with the build "
                 "that wrote it, or start the run again", path, h->magic[FORMAT_AT], RESTART_MAGIC[FORMAT_AT]);
    } else if (nread != sizeof *h || memcmp(h->magic, RESTART_MAGIC, sizeof h->magic) != 0) {
        snprintf(err, errlen, "restart file '%s' is not an mfmsph restart file (or is truncated)", path);
    } else if (h->nranks != D->nranks || h->rank != D->rank) {
        snprintf(err, errlen, "restart file '%s' was written by %d ranks (as rank %d); resume with mpirun -np %d", path,
                 h->nranks, h->rank, h->nranks);
    } else if (strncmp(h->config, MFMSPH_CONFIG_LINES, sizeof h->config) != 0 || h->record_size != P->record_size) {
        snprintf(err, errlen, "restart file '%s' was written by a build with other Config.sh flags:\n%.1024s", path,
                 h->config);
    } else if (h->nnodes != 2 * D->nranks - 1) {
        snprintf(err, errlen, "restart file '%s' is damaged (domain tree of %d nodes, %d ranks)", path, h->nnodes,
                 D->nranks);
    } else if (size < fixed_part || h->n_local > (size_t)((size - fixed_part) / per_particle) ||
               (long long)h->n_local * per_particle + (long long)sizeof *nodes * h->nnodes + fixed_part != size) {
        snprintf(err, errlen, "restart file '%s' is damaged or truncated: %lld bytes, but its header says %zu "
                 "particles of %zu bytes", path, size, h->n_local, h->record_size);
    } else {
        failed = 0;
    }
    if (failed) {
        fclose(f);
        return -1;
    }
    uint64_t sum = checksum_add(FNV_OFFSET, h, sizeof *h), stored = 0;
    failed = fread(nodes, sizeof *nodes, (size_t)h->nnodes, f) != (size_t)h->nnodes;
    sum = checksum_add(sum, nodes, sizeof *nodes * (size_t)h->nnodes);
    particles_reserve(P, h->n_local + 1);
    char *rec = restart_alloc(P->record_size);
    for (size_t i = 0; i < h->n_local && !failed; i++) {
        failed |= fread(rec, P->record_size, 1, f) != 1;
        if (!failed) {
            sum = checksum_add(sum, rec, P->record_size);
            particles_unpack(P, i, rec);
        }
    }
    free(rec);
    if (h->state.work_valid == 1 && !failed) {
        const size_t bytes = sizeof **work * h->n_local;
        *work = mpi_scratch_grow(*work, work_cap, bytes + sizeof **work, "the particles' work");
        failed |= h->n_local > 0 && fread(*work, bytes, 1, f) != 1;
        if (!failed) sum = checksum_add(sum, *work, bytes);
    }
    failed |= fread(&stored, sizeof stored, 1, f) != 1;
    fclose(f);
    P->n_local = failed ? 0 : h->n_local;
    P->n_ghost = 0;
    const char *what;
    size_t row = 0;
    if (failed) {
        snprintf(err, errlen, "restart file '%s' is truncated", path);
    } else if (stored != sum) {
        snprintf(err, errlen, "restart file '%s' is damaged: its checksum is %016llx, its contents sum to %016llx",
                 path, (unsigned long long)stored, (unsigned long long)sum);
        failed = 1;
    } else if (check_identity(&h->id, id, path, err, errlen)) {
        failed = 1;
    } else if (isfinite(h->state.t) && !(h->state.t < rp->TimeMax - rp->timeline.eps)) {
        snprintf(err, errlen, "TimeMax %.9g in the parameter file is not beyond the restart time t = %.9g: nothing is "
                 "left to run; raise TimeMax to continue the run", rp->TimeMax, h->state.t);
        failed = 1;
    } else if ((what = check_state(&h->state, rp))) {
        snprintf(err, errlen, "restart file '%s' is damaged: %s (step %ld, t = %g, snapshot %d)", path, what,
                 h->state.step, h->state.t, h->state.snap);
        failed = 1;
    } else if ((what = check_tree(nodes, h->nnodes, D->nranks))) {
        snprintf(err, errlen, "restart file '%s' is damaged: %s", path, what);
        failed = 1;
    } else if ((what = check_particles(P, rp, D->periodic, &row))) {
        snprintf(err, errlen, "restart file '%s' is damaged: %s (particle %zu of the file, ID %llu)", path, what, row,
                 (unsigned long long)P->id[row]);
        failed = 1;
    } else if (h->state.work_valid == 1) {
        for (size_t i = 0; i < h->n_local && !failed; i++)
            if (!(isfinite((*work)[i]) && (*work)[i] > 0.0)) {
                snprintf(err, errlen, "restart file '%s' is damaged: the decomposition weight of particle %zu of the "
                         "file (ID %llu) is %g, not positive and finite", path, i, (unsigned long long)P->id[i],
                         (*work)[i]);
                failed = 1;
            }
    }
    return failed ? -1 : 0;
}

/* The ranks' files agree: one run, one step, one domain tree, the particle total. 0 or -1
 * with err (on all ranks). */
static int check_across_ranks(MPI_Comm comm, const char *outdir, const struct restart_header *h,
                              const struct orb_node *nodes, char *err, size_t errlen)
{
    const uint64_t tree = checksum_add(FNV_OFFSET, nodes, sizeof *nodes * (size_t)h->nnodes);
    long long n = (long long)h->n_local, ntot = 0;
    MPI_Allreduce(&n, &ntot, 1, MPI_LONG_LONG, MPI_SUM, comm);
    /* the quantities every file must share, as integers: min and max must agree */
    long long mine[5], lo[5], hi[5];
    memcpy(&mine[0], &h->state.t, sizeof(double));
    mine[1] = h->state.step;
    mine[2] = h->state.snap;
    mine[3] = (long long)(tree >> 1);
    mine[4] = (long long)(h->id.run_id >> 1);
    MPI_Allreduce(mine, lo, 5, MPI_LONG_LONG, MPI_MIN, comm);
    MPI_Allreduce(mine, hi, 5, MPI_LONG_LONG, MPI_MAX, comm);
    int nranks, rank;
    MPI_Comm_size(comm, &nranks);
    MPI_Comm_rank(comm, &rank);
    if (memcmp(lo, hi, sizeof lo) != 0) {
        long *steps = rank == 0 ? restart_alloc(sizeof(long) * (size_t)nranks) : NULL;
        long step = h->state.step;
        MPI_Gather(&step, 1, MPI_LONG, steps, 1, MPI_LONG, 0, comm);
        if (rank == 0) {
            int other = 1;
            while (other < nranks - 1 && steps[other] == steps[0]) other++;
            if (lo[1] != hi[1])
                snprintf(err, errlen, "the restart files in '%s/restartfiles' are from different steps (restart.0 at "
                         "step %ld, restart.%d at step %ld): a run stopped while it was writing them; start the run "
                         "again (or restore a consistent set)", outdir, steps[0], other, steps[other]);
            else
                snprintf(err, errlen, "the restart files in '%s/restartfiles' do not belong together (their times, "
                         "snapshot numbers, domain trees or run ids differ)", outdir);
            free(steps);
        }
        return mpi_agree_on_error(comm, 1, err, errlen);
    }
    if (ntot != h->id.ntot) {
        snprintf(err, errlen, "the restart files in '%s/restartfiles' hold %lld particles in all, but were written by "
                 "a run of %lld", outdir, ntot, h->id.ntot);
        return mpi_agree_on_error(comm, 1, err, errlen);
    }
    return 0;
}

int restart_read(const char *outdir, MPI_Comm comm, const struct restart_identity *id, const struct run_params *rp,
                 struct restart_state *rs, struct domain *D, struct particles *P, double **work, size_t *work_cap,
                 char *err, size_t errlen)
{
    char path[PATHLEN];
    file_name(path, sizeof path, outdir, D->rank);
    struct restart_header *h = restart_alloc(sizeof *h);
    struct orb_node *nodes = restart_alloc(sizeof *nodes * (size_t)(2 * D->nranks));
    int failed = read_local(path, D, id, rp, h, nodes, P, work, work_cap, err, errlen) != 0;
    int status = mpi_agree_on_error(comm, failed, err, errlen);
    if (status == 0) status = check_across_ranks(comm, outdir, h, nodes, err, errlen);
    if (status == 0) {
        memcpy(D->node, nodes, sizeof *nodes * (size_t)h->nnodes);
        D->nnodes = h->nnodes;
        for (int n = 0; n < D->nnodes; n++)
            if (D->node[n].left < 0) D->leaf[D->node[n].r0] = n;
        *rs = h->state;
    } else {
        P->n_local = 0;
    }
    free(nodes);
    free(h);
    return status;
}
