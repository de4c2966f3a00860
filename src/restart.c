/* Restart files; see restart.h. */
#include "restart.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include "common.h"
#include "mpiutil.h"

#define RESTART_MAGIC "MFMSPH-RESTART-2" /* 2: the state carries the cost so far */
enum { FORMAT_AT = sizeof RESTART_MAGIC - 2 }; /* index of the format digit, the magic's last character */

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
};


static void file_name(char *buf, size_t len, const char *outdir, int rank)
{
    snprintf(buf, len, "%s/restartfiles/restart.%d", outdir, rank);
}

int restart_write(const char *outdir, MPI_Comm comm, const struct restart_state *rs, const struct domain *D,
                  const struct particles *P, char *err, size_t errlen)
{
    char dir[4200], path[4200], tmp[4300];
    snprintf(dir, sizeof dir, "%s/restartfiles", outdir);
    if (D->rank == 0) mkdir(dir, 0755);
    MPI_Barrier(comm);
    file_name(path, sizeof path, outdir, D->rank);
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    struct restart_header h;
    memset(&h, 0, sizeof h);
    memcpy(h.magic, RESTART_MAGIC, sizeof h.magic);
    h.nranks = D->nranks;
    h.rank = D->rank;
    h.record_size = P->record_size;
    h.n_local = P->n_local;
    h.nnodes = D->nnodes;
    snprintf(h.config, sizeof h.config, "%s", MFMSPH_CONFIG_LINES);
    h.state = *rs;
    int failed = 0;
    FILE *f = fopen(tmp, "wb");
    if (!f) {
        snprintf(err, errlen, "cannot create restart file '%s': %s", tmp, strerror(errno));
        failed = 1;
    } else {
        char *rec = malloc(P->record_size);
        failed |= fwrite(&h, sizeof h, 1, f) != 1;
        failed |= fwrite(D->node, sizeof *D->node, (size_t)D->nnodes, f) != (size_t)D->nnodes;
        for (size_t i = 0; i < P->n_local && !failed; i++) {
            particles_pack(P, i, rec);
            failed |= fwrite(rec, P->record_size, 1, f) != 1;
        }
        free(rec);
        failed |= fclose(f) != 0;
        if (failed) snprintf(err, errlen, "writing restart file '%s' failed (disk full?)", tmp);
    }
    /* rename only once every rank has its complete file */
    if (mpi_agree_on_error(comm, failed, err, errlen)) return -1;
    if (rename(tmp, path) != 0) {
        snprintf(err, errlen, "cannot rename '%s' to '%s': %s", tmp, path, strerror(errno));
        failed = 1;
    }
    return mpi_agree_on_error(comm, failed, err, errlen);
}

int restart_read(const char *outdir, MPI_Comm comm, struct restart_state *rs, struct domain *D, struct particles *P,
                 char *err, size_t errlen)
{
    char path[4200];
    file_name(path, sizeof path, outdir, D->rank);
    struct restart_header h;
    int failed = 0;
    FILE *f = fopen(path, "rb");
    if (!f) {
        snprintf(err, errlen, "cannot open restart file '%s': %s (was the run started with this OutputDir and %d "
                              "ranks?)", path, strerror(errno), D->nranks);
        return mpi_agree_on_error(comm, 1, err, errlen);
    }
    const size_t nread = fread(&h, 1, sizeof h, f);
    if (nread >= sizeof h.magic && memcmp(h.magic, RESTART_MAGIC, FORMAT_AT) == 0 &&
        h.magic[FORMAT_AT] != RESTART_MAGIC[FORMAT_AT]) {
        snprintf(err, errlen, "restart file '%s' has format %c, this build reads format %c: resume it with the build "
                              "that wrote it, or start the run again", path, h.magic[FORMAT_AT], RESTART_MAGIC[FORMAT_AT]);
        failed = 1;
    } else if (nread != sizeof h || memcmp(h.magic, RESTART_MAGIC, sizeof h.magic) != 0) {
        snprintf(err, errlen, "restart file '%s' is not an mfmsph restart file (or is truncated)", path);
        failed = 1;
    } else if (h.nranks != D->nranks || h.rank != D->rank) {
        snprintf(err, errlen, "restart file '%s' was written by %d ranks; resume with mpirun -np %d", path, h.nranks,
                 h.nranks);
        failed = 1;
    } else if (strncmp(h.config, MFMSPH_CONFIG_LINES, sizeof h.config) != 0 || h.record_size != P->record_size) {
        snprintf(err, errlen, "restart file '%s' was written by a build with other Config.sh flags:\n%s", path,
                 h.config);
        failed = 1;
    } else if (h.nnodes < 1 || h.nnodes > 2 * D->nranks) {
        snprintf(err, errlen, "restart file '%s' is damaged (domain tree of %d nodes)", path, h.nnodes);
        failed = 1;
    } else {
        particles_reserve(P, h.n_local + 1);
        char *rec = malloc(P->record_size);
        failed |= fread(D->node, sizeof *D->node, (size_t)h.nnodes, f) != (size_t)h.nnodes;
        for (size_t i = 0; i < h.n_local && !failed; i++) {
            failed |= fread(rec, P->record_size, 1, f) != 1;
            if (!failed) particles_unpack(P, i, rec);
        }
        free(rec);
        if (failed) snprintf(err, errlen, "restart file '%s' is truncated", path);
        P->n_local = h.n_local;
        P->n_ghost = 0;
        D->nnodes = h.nnodes;
        for (int n = 0; n < D->nnodes; n++)
            if (D->node[n].left < 0) D->leaf[D->node[n].r0] = n;
        *rs = h.state;
    }
    fclose(f);
    return mpi_agree_on_error(comm, failed, err, errlen);
}
