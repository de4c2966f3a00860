/* libFuzzer harness for the restart reader. A valid one-rank restart file of 8 particles and
 * their decomposition weights is written once with restart_write; each input then spoils a
 * copy of it: byte edits (with or without the checksum recomputed, so that the range checks
 * behind the checksum are reached), a truncation, or the input itself as the file. Every file must be read or refused with a
 * message (never a crash, an overrun or a hang), and a file that is read holds sane values. */
#include <math.h>
#include <mpi.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include "restart.h"

static char dir[128], path[256];
static unsigned char *tmpl;
static size_t tmpl_len;
static struct run_params rp;
static struct restart_identity id;

/* The run the template belongs to: BoxSize 1, two phases, t from 0 to 1, snapshots every 0.1. */
static void make_template(void)
{
    MPI_Init(NULL, NULL);
    snprintf(dir, sizeof dir, "/tmp/mfmsph_fuzz_restart_%d", (int)getpid());
    mkdir(dir, 0755);
    snprintf(path, sizeof path, "%s/restartfiles/restart.0", dir);
    memset(&rp, 0, sizeof rp);
    rp.BoxSize = 1.0;
    rp.TimeMax = 1.0;
    rp.TimeBetSnapshot = 0.1;
    rp.nphases = 2;
    rp.PhaseReferenceDensity = (struct param_list){2, {1.0, 0.001}};
    char err[1024];
    timeline_init(&rp.timeline, 0.0, 1.0, 0.1, err, sizeof err);
    struct param_def defs[64];
    const int n = runparams_defs(&rp, defs);
    restart_identity_params(&id, defs, n, &rp);
    id.run_id = 0x1234abcdull;
    id.ntot = 8;
    struct particles P;
    particles_init(&P, 8, 0);
    particles_reserve(&P, 8);
    P.n_local = 8;
    for (size_t i = 0; i < 8; i++) {
        P.pos[i][0] = (double)i / 8.0;
        P.pos[i][1] = 0.5;
        P.mass[i] = 0.125;
        P.H[i] = 0.2;
        P.phase[i] = (int)(i % 2);
        P.id[i] = i + 1;
    }
    struct domain D;
    domain_init(&D, MPI_COMM_WORLD, 1, 1.0, &P);
    D.nnodes = 1;
    D.node[0] = (struct orb_node){{0, 0, 0}, {1, 1, 1}, 0, 1, 0, 0.0, -1, -1};
    struct restart_state rs = {5, 0.25, 0.3, 3, 0.25, 1.0, 1.0, {0}};
    rs.work_valid = 1;
    const double work[8] = {3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0};
    if (restart_write(dir, MPI_COMM_WORLD, &id, &rs, &D, &P, work, err, sizeof err)) {
        fprintf(stderr, "fuzz_restart: cannot write the template: %s\n", err);
        abort();
    }
    domain_free(&D);
    particles_free(&P);
    FILE *f = fopen(path, "rb");
    fseek(f, 0, SEEK_END);
    tmpl_len = (size_t)ftell(f);
    fseek(f, 0, SEEK_SET);
    tmpl = malloc(tmpl_len);
    if (fread(tmpl, 1, tmpl_len, f) != tmpl_len) abort();
    fclose(f);
}

/* FNV-1a, as the restart files' checksum. */
static uint64_t fnv(const unsigned char *p, size_t n)
{
    uint64_t h = 1469598103934665603ull;
    for (size_t k = 0; k < n; k++) h = (h ^ p[k]) * 1099511628211ull;
    return h;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (!tmpl) make_template();
    const unsigned mode = size ? data[0] % 4 : 0;
    unsigned char *buf = malloc(tmpl_len + size + 1);
    size_t len = tmpl_len;
    memcpy(buf, tmpl, tmpl_len);
    if (mode == 2) { /* the input is the file */
        len = size ? size - 1 : 0;
        memcpy(buf, data + (size ? 1 : 0), len);
    } else if (mode == 1) { /* truncated */
        len = size >= 3 ? ((size_t)data[1] << 8 | data[2]) % (tmpl_len + 1) : 0;
    } else { /* edits: (offset high, offset low, value) triples; mode 3 fixes the checksum */
        for (size_t k = 1; k + 2 < size; k += 3) {
            const size_t at = ((size_t)data[k] << 8 | data[k + 1]) % tmpl_len;
            buf[at] = data[k + 2];
        }
        if (mode == 3) {
            const uint64_t sum = fnv(buf, tmpl_len - 8);
            memcpy(buf + tmpl_len - 8, &sum, 8);
        }
    }
    FILE *f = fopen(path, "wb");
    if (len) fwrite(buf, 1, len, f);
    fclose(f);
    free(buf);
    struct particles P;
    particles_init(&P, 8, 0);
    struct domain D;
    domain_init(&D, MPI_COMM_WORLD, 1, 1.0, &P);
    struct restart_state rs;
    char err[2048] = "";
    double *work = NULL;
    size_t work_cap = 0;
    if (restart_read(dir, MPI_COMM_WORLD, &id, &rp, &rs, &D, &P, &work, &work_cap, err, sizeof err) == 0) {
        /* accepted: what the checks promise holds */
        if (P.n_local != 8 || !isfinite(rs.t) || rs.snap < 1 || D.nnodes != 1) abort();
        if (rs.work_valid != 0 && rs.work_valid != 1) abort();
        for (size_t i = 0; i < P.n_local; i++)
            if (!(P.mass[i] > 0.0) || !(P.H[i] > 0.0) || P.phase[i] < 0 || P.phase[i] >= rp.nphases ||
                (rs.work_valid && !(work[i] > 0.0 && isfinite(work[i]))))
                abort();
    } else if (err[0] == '\0') {
        abort(); /* every refusal says why */
    }
    if (getenv("FUZZ_RESTART_VERBOSE")) printf("%s\n", err[0] ? err : "accepted");
    free(work);
    domain_free(&D);
    particles_free(&P);
    return 0;
}
