/* The set-up of a run: the parameter file (the engine's tags and every module's), OutputDir
 * and its lock, and the particles, from the IC (with the checks that need all of them) or,
 * for a resumed run, from the restart files. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "common.h"
#include "hydro/hydro.h"
#include "kernel.h"
#include "mpiutil.h"
#include "outdir.h"
#include "params.h"
#include "sim.h"
#include "surface_tension/surface_tension.h"

/* Parse the parameter file (rank 0 reads, all parse the same text). */
static int read_parameters(struct sim *S, const char *paramfile, char *err)
{
    struct param_def defs[64];
    int n = runparams_defs(&S->rp, defs);
    for (int m = 0; m < MODULE_COUNT; m++)
        if (modules[m]->param_defs) n += modules[m]->param_defs(S->mparams[m], defs + n);
    int nforeign;
    const struct param_foreign *foreign = runparams_foreign(&nforeign);
    char *text = NULL;
    long len = 0;
    if (S->rank == 0) {
        text = params_read_file(paramfile, err, ERRLEN);
        len = text ? (long)strlen(text) : -1;
    }
    MPI_Bcast(&len, 1, MPI_LONG, 0, S->comm);
    if (len < 0) {
        MPI_Bcast(err, ERRLEN, MPI_CHAR, 0, S->comm);
        return -1;
    }
    if (S->rank != 0) text = malloc((size_t)len + 1);
    MPI_Bcast(text, (int)len + 1, MPI_CHAR, 0, S->comm);
    int status = params_parse(text, paramfile, defs, n, foreign, nforeign, err, ERRLEN);
    free(text);
    if (status == 0) status = runparams_finish(&S->rp, paramfile, err, ERRLEN);
    for (int m = 0; m < MODULE_COUNT && status == 0; m++)
        if (modules[m]->param_finish) status = modules[m]->param_finish(S->mparams[m], &S->rp, paramfile, err, ERRLEN);
    if (status == 0) restart_identity_params(&S->ident, defs, n, &S->rp);
    if (status == 0 && S->rank == 0) {
        printf("mfmsph %s: %s, %dD, kernel %d, %d rank(s)\ncompiled with Config.sh flags:\n", MFMSPH_VERSION,
               HYDRO_NAME, DIM, KERNEL_FUNCTION, S->nranks);
        for (const char *s = MFMSPH_CONFIG_LINES; *s;) {
            const char *e = strchr(s, '\n');
            printf("  %.*s\n", (int)(e - s), s);
            s = e + 1;
        }
        printf("parameters in force (%s):\n", paramfile);
        params_print(stdout, defs, n);
        fflush(stdout);
    }
    return status;
}

/* mkdir -p for the output folder. */
static int make_dir(const char *path)
{
    char tmp[PARAM_STRLEN];
    snprintf(tmp, sizeof tmp, "%s", path);
    for (char *p = tmp + 1; *p; p++)
        if (*p == '/') {
            *p = '\0';
            mkdir(tmp, 0755);
            *p = '/';
        }
    if (mkdir(tmp, 0755) != 0 && errno != EEXIST) return -1;
    return 0;
}


/* Lexicographic order of positions, for the duplicate check. */
static const double (*sort_pos)[3];
static int cmp_pos(const void *a, const void *b)
{
    const double *x = sort_pos[*(const size_t *)a], *y = sort_pos[*(const size_t *)b];
    for (int k = 0; k < 3; k++)
        if (x[k] != y[k]) return x[k] < y[k] ? -1 : 1;
    return 0;
}

/* IC checks that need all particles: no two at one position (after migration equal
 * positions share a rank), and a 3D build is not handed a flat 2D IC. */
static int check_ic_geometry(struct sim *S)
{
    const struct particles *P = &S->P;
    char msg[ERRLEN] = "";
    int bad = 0;
    size_t *order = malloc((P->n_local + 1) * sizeof *order);
    for (size_t i = 0; i < P->n_local; i++) order[i] = i;
    sort_pos = P->pos;
    qsort(order, P->n_local, sizeof *order, cmp_pos);
    for (size_t k = 1; k < P->n_local && !bad; k++)
        if (cmp_pos(&order[k - 1], &order[k]) == 0) {
            const size_t a = order[k - 1], b = order[k];
            snprintf(msg, sizeof msg, "IC file '%s': dataset PartType0/Coordinates: particles ID %llu and ID %llu "
                     "share the position (%g, %g, %g)", S->rp.InitCondFile, (unsigned long long)P->id[a],
                     (unsigned long long)P->id[b], P->pos[a][0], P->pos[a][1], P->pos[a][2]);
            bad = 1;
        }
    free(order);
    if (mpi_agree_on_error(S->comm, bad, msg, sizeof msg)) {
        if (S->rank == 0) fprintf(stderr, "error: %s\n", msg);
        return 1;
    }
    if (DIM == 3 && S->ntot > 1) {
        double zmin = INFINITY, zmax = -INFINITY, g[2];
        for (size_t i = 0; i < P->n_local; i++) {
            zmin = fmin(zmin, P->pos[i][2]);
            zmax = fmax(zmax, P->pos[i][2]);
        }
        const double loc[2] = {zmin, -zmax};
        MPI_Allreduce(loc, g, 2, MPI_DOUBLE, MPI_MIN, S->comm);
        if (g[0] == -g[1]) {
            if (S->rank == 0)
                fprintf(stderr, "error: IC file '%s': all particles have z = %g in PartType0/Coordinates: a 2D IC "
                        "in a 3D build; build with BOX_SPATIAL_DIMENSION=2\n", S->rp.InitCondFile, g[0]);
            return 1;
        }
    }
    return 0;
}

/* Set-up of a resumed run: the state from the restart files instead of the IC. */
static int resume_setup(struct sim *S, int periodic)
{
    char err[ERRLEN];
    domain_init(&S->D, S->comm, periodic, S->rp.BoxSize, &S->P);
    struct restart_state rs;
    if (restart_read(S->rp.OutputDir, S->comm, &S->ident, &S->rp, &rs, &S->D, &S->P, &S->work, &S->work_cap, err,
                     sizeof err)) {
        if (S->rank == 0) fprintf(stderr, "error: %s\n", err);
        return 1;
    }
    S->step = rs.step;
    S->t = rs.t;
    S->next_out = rs.next_out;
    S->snap = rs.snap;
    S->width = rs.width;
    S->work_valid = rs.work_valid; /* the next decomposition weighs as the uninterrupted run's would */
    long long n = (long long)S->P.n_local;
    MPI_Allreduce(&n, &S->ntot, 1, MPI_LONG_LONG, MPI_SUM, S->comm);
    S->ident.ntot = S->ntot;
    if (log_open(&S->L, S->rp.OutputDir, S->rank, S->step)) {
        fprintf(stderr, "error: cannot reopen the logs in OutputDir '%s'\n", S->rp.OutputDir);
        return 1;
    }
    S->L.cpu_before = rs.cpu_seconds;
    S->L.wall_before = rs.wall_seconds;
    S->L.step_start = rs.step;
    S->updates = rs.updates;
#ifdef INDIVIDUAL_TIMESTEPS
    S->tb_kcap = rs.bins_depth;
#endif
    S->L.t_start = rs.t;
    memcpy(S->L.t_total, rs.phase_seconds, sizeof S->L.t_total);
    S->last_restart = MPI_Wtime();
    if (S->rank == 0)
        printf("resumed %lld particles at step %ld, t = %.9g, from %s/restartfiles\n", S->ntot, S->step, S->t,
               S->rp.OutputDir);
    return 0;
}

/* The parameters, OutputDir and the particles (from the IC or the restart files); 0 or 1. */
static int setup_run(struct sim *S, const char *paramfile)
{
    char err[ERRLEN] = "";
    if (read_parameters(S, paramfile, err)) {
        if (S->rank == 0) fprintf(stderr, "error: %s\n", err);
        return 1;
    }
    int ok = S->rank == 0 && !S->dry_run ? make_dir(S->rp.OutputDir) == 0 : 1;
    MPI_Bcast(&ok, 1, MPI_INT, 0, S->comm);
    if (!ok) {
        if (S->rank == 0) fprintf(stderr, "error: cannot create OutputDir '%s': %s\n", S->rp.OutputDir, strerror(errno));
        return 1;
    }
    if (!S->dry_run && outdir_open(S->rp.OutputDir, S->comm, S->resumed, &S->ident.run_id, err, sizeof err)) {
        if (S->rank == 0) fprintf(stderr, "error: %s\n", err);
        return 1;
    }
    S->locked = !S->dry_run;
    particles_init(&S->P, sizeof(struct hydro_part), SURFTEN_PART_SIZE);
#ifdef BOX_PERIODIC
    const int periodic = 1;
#else
    const int periodic = 0;
#endif
    io_read_units(S->rp.InitCondFile, S->comm, &S->units); /* a resumed run states them too */
    if (S->rank == 0) printf("units (from the IC header): %s\n", S->units.system);
    if (S->resumed) return resume_setup(S, periodic);
    const struct ic_spec spec = {S->rp.nphases, S->rp.DesNumNgb == 0.0, periodic, S->rp.BoxSize};
    double ic_time;
    if (io_read_ic(S->rp.InitCondFile, S->comm, &spec, &S->P, &ic_time, err, sizeof err)) {
        if (S->rank == 0) fprintf(stderr, "error: %s\n", err);
        return 1;
    }
    if (S->rp.DesNumNgb > 0.0) { /* an IC without smoothing lengths starts from the lattice guess */
        for (size_t i = 0; i < S->P.n_local; i++)
            if (!(S->P.H[i] > 0.0)) {
                const double dx = pow(S->P.mass[i] / S->rp.eos[S->P.phase[i]].rho0, 1.0 / DIM);
                S->P.H[i] = pow(S->rp.DesNumNgb / kernel_support_volume_factor(), 1.0 / DIM) * dx;
            }
    }
    long long n = (long long)S->P.n_local;
    MPI_Allreduce(&n, &S->ntot, 1, MPI_LONG_LONG, MPI_SUM, S->comm);
    domain_init(&S->D, S->comm, periodic, S->rp.BoxSize, &S->P);
    domain_wrap(&S->D, &S->P);
    domain_decompose(&S->D, &S->P, NULL);
    domain_migrate(&S->D, &S->P);
    if (check_ic_geometry(S)) return 1;
    S->ident.ntot = S->ntot;
    if (S->dry_run) { /* nothing is written: no OutputDir, lock or logs */
        S->t = S->rp.TimeBegin;
        const double hmax = sim_global_max_H(S);
        S->width = S->rp.DesNumNgb > 0.0 ? GHOST_MARGIN_ADAPTIVE * hmax : hmax * (1.0 + 1e-9);
        return 0;
    }
    if (outdir_start_fresh(S->rp.OutputDir, S->comm, S->set_aside, S->ident.run_id, err, sizeof err)) {
        if (S->rank == 0) fprintf(stderr, "error: %s\n", err);
        return 1;
    }
    if (log_open(&S->L, S->rp.OutputDir, S->rank, -1)) {
        fprintf(stderr, "error: cannot write the logs in OutputDir '%s'\n", S->rp.OutputDir);
        return 1;
    }
    S->t = S->rp.TimeBegin;
    S->L.t_start = S->t;
    S->step = 0;
    S->last_restart = MPI_Wtime();
    const double hmax = sim_global_max_H(S);
    S->width = S->rp.DesNumNgb > 0.0 ? GHOST_MARGIN_ADAPTIVE * hmax : hmax * (1.0 + 1e-9);
    if (S->rank == 0)
        printf("read %lld particles from %s (IC time %g); run from t = %g to %g\n", S->ntot, S->rp.InitCondFile,
               ic_time, S->rp.TimeBegin, S->rp.TimeMax);
    return 0;
}

/* Every module's init, once the particles are in place; 0 or 1 (the lowest failing rank's message). */
static int init_modules(struct sim *S)
{
    char err[ERRLEN] = "";
    int bad = 0;
    for (int m = 0; m < MODULE_COUNT && !bad; m++)
        if (modules[m]->init) bad = modules[m]->init(S->mparams[m], &S->P, &S->rp, err, sizeof err) != 0;
    if (mpi_agree_on_error(S->comm, bad, err, sizeof err)) {
        if (S->rank == 0) fprintf(stderr, "error: %s\n", err);
        return 1;
    }
    return 0;
}

int sim_setup(struct sim *S, const char *paramfile)
{
    const int status = setup_run(S, paramfile);
    return status ? status : init_modules(S);
}
