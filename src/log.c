/* Run logs; see log.h. */
#include "log.h"

#include <math.h>
#include <mpi.h>
#include <stdlib.h>
#include <string.h>
#include "common.h"

static const char *phase_name[T_NPHASES] = {"domain", "ghosts", "cells", "density", "gradient",
                                            "force", "timestep", "integrate", "io"};

/* Reopen a log for appending after a restart at step `keep`: comment lines and rows of
 * steps up to `keep` stay, later rows (written after the restart files) go. */
static FILE *reopen_truncated(const char *path, long keep)
{
    FILE *in = fopen(path, "r");
    if (!in) return NULL;
    char tmp[4300], line[8192];
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    FILE *out = fopen(tmp, "w");
    if (!out) {
        fclose(in);
        return NULL;
    }
    while (fgets(line, sizeof line, in))
        if (line[0] == '#' || atol(line) <= keep) fputs(line, out);
    fclose(in);
    fclose(out);
    if (rename(tmp, path) != 0) return NULL;
    return fopen(path, "a");
}

int log_open(struct runlog *L, const char *outdir, int rank, long resume_step)
{
    memset(L, 0, sizeof *L);
    L->wall_start = L->last_print = MPI_Wtime();
    L->last_step_printed = -1;
    if (rank != 0) return 0;
    char cpath[4200], tpath[4200];
    snprintf(cpath, sizeof cpath, "%s/conservation.txt", outdir);
    snprintf(tpath, sizeof tpath, "%s/timings.txt", outdir);
    if (resume_step >= 0) {
        L->cons = reopen_truncated(cpath, resume_step);
        L->timing = reopen_truncated(tpath, resume_step);
        return L->cons && L->timing ? 0 : -1;
    }
    L->cons = fopen(cpath, "w");
    L->timing = fopen(tpath, "w");
    if (!L->cons || !L->timing) return -1;
#ifdef BOX_BND_PARTICLES /* the fluid's sums, and the force on the walls */
    fprintf(L->cons, "# step time dt mass momentum_x momentum_y momentum_z kinetic_energy sum_m_abs_u wall_force_x "
                     "wall_force_y wall_force_z\n");
#else
    fprintf(L->cons, "# step time dt mass momentum_x momentum_y momentum_z kinetic_energy sum_m_abs_u\n");
#endif
    fprintf(L->timing, "# wall seconds per phase of each step (rank 0)\n# step");
    for (int p = 0; p < T_NPHASES; p++) fprintf(L->timing, " %s", phase_name[p]);
    fprintf(L->timing, "\n");
    return 0;
}

void log_step(struct runlog *L, long step, double t, double dt, const struct conserved *c)
{
    if (L->cons) {
#ifdef BOX_BND_PARTICLES
        fprintf(L->cons, "%ld %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", step, t, dt,
                c->mass, c->mom[0], c->mom[1], c->mom[2], c->ekin, c->sum_m_abs_u, c->wall_force[0], c->wall_force[1],
                c->wall_force[2]);
#else
        fprintf(L->cons, "%ld %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", step, t, dt, c->mass, c->mom[0],
                c->mom[1], c->mom[2], c->ekin, c->sum_m_abs_u);
#endif
        fprintf(L->timing, "%ld", step);
        for (int p = 0; p < T_NPHASES; p++) fprintf(L->timing, " %.6e", L->t_phase[p]);
        fprintf(L->timing, "\n");
    }
    for (int p = 0; p < T_NPHASES; p++) {
        L->t_total[p] += L->t_phase[p];
        L->t_phase[p] = 0.0;
    }
}

void log_progress(struct runlog *L, long step, double t, double dt, double t0, double t1, int force)
{
    const double now = MPI_Wtime();
    if (!L->cons || (!force && now - L->last_print < 0.5) || (force && step == L->last_step_printed)) return;
    L->last_print = now;
    L->last_step_printed = step;
    const double done = (t - t0) / (t1 - t0);
    const double done_here = (t - L->t_start) / (t1 - L->t_start); /* of what this process had left */
    const double eta = done_here > 0.0 ? (now - L->wall_start) * (1.0 - done_here) / done_here : 0.0;
    printf("step %8ld  t = %.6e  dt = %.4e  %5.1f%%  ETA %.0f s\n", step, t, dt, 100.0 * done, eta);
    fflush(stdout);
    fflush(L->cons); /* a script watching the logs sees them as often as the progress line */
    fflush(L->timing);
}

/* s as a JSON string, quotes included. */
static void json_string(FILE *f, const char *s)
{
    fputc('"', f);
    for (; *s; s++) {
        const unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\') fprintf(f, "\\%c", c);
        else if (c == '\n') fputs("\\n", f);
        else if (c == '\t') fputs("\\t", f);
        else if (c < 0x20) fprintf(f, "\\u%04x", c);
        else fputc(c, f);
    }
    fputc('"', f);
}

/* The "failure" value: null, or the cause as an object. */
static void json_failure(FILE *f, const struct run_failure *F)
{
    static const char *const kind[] = {"none", "nonfinite", "timestep_floor", "stopped", "error"};
    if (F->kind == FAILURE_NONE) {
        fputs("null", f);
        return;
    }
    fprintf(f, "{\"kind\": \"%s\", \"step\": %ld, \"time\": ", kind[F->kind], F->step);
    if (isfinite(F->time)) fprintf(f, "%.17g", F->time);
    else fputs("null", f);
    fputs(", \"particle_id\": ", f);
    if (F->has_particle) fprintf(f, "%llu", F->particle_id);
    else fputs("null", f);
    fputs(", \"quantity\": ", f);
    if (F->quantity[0]) json_string(f, F->quantity);
    else fputs("null", f);
    fputs(", \"value\": ", f);
    if (F->has_value && isfinite(F->value)) fprintf(f, "%.17g", F->value);
    else fputs("null", f);
    fputs(", \"message\": ", f);
    json_string(f, F->message);
    fputc('}', f);
}

void log_summary(const struct runlog *L, const char *outdir, const char *status, const struct run_failure *failure,
                 long steps, long long nparts, int nranks, long long updates, double cpu_seconds,
                 double max_rss_bytes)
{
    if (!L->cons) return;
    char path[4200];
    snprintf(path, sizeof path, "%s/run_summary.json", outdir);
    FILE *f = fopen(path, "w");
    if (!f) return;
    fputs("{\n  \"status\": ", f);
    json_string(f, status);
    fputs(",\n  \"failure\": ", f);
    json_failure(f, failure);
    fprintf(f, ",\n  \"steps\": %ld,\n  \"n_particles\": %lld,\n  \"n_wall_particles\": %lld,\n  \"nranks\": %d,\n",
            steps, nparts, L->wall_particles, nranks);
    const double part_wall = MPI_Wtime() - L->wall_start;
    fprintf(f, "  \"particle_updates\": %lld,\n  \"wall_seconds\": %.6f,\n  \"cpu_seconds\": %.6f,\n", updates,
            L->wall_before + part_wall, L->cpu_before + cpu_seconds);
    fprintf(f, "  \"part_from_step\": %ld,\n  \"part_wall_seconds\": %.6f,\n  \"part_cpu_seconds\": %.6f,\n",
            L->step_start, part_wall, cpu_seconds);
    fprintf(f, "  \"max_rss_bytes\": %.0f,\n", max_rss_bytes);
    fprintf(f, "  \"particle_record_bytes\": %zu,\n  \"ghosts_per_step\": %.1f,\n", L->record_bytes,
            L->ghosts_per_step);
    fprintf(f, "  \"messages_per_step\": %.1f,\n  \"bytes_sent_per_step\": %.0f,\n", L->messages_per_step,
            L->bytes_per_step);
    fprintf(f, "  \"decompositions\": %ld,\n  \"work_imbalance\": ", L->decompositions);
    if (L->imbalance_n > 0)
        fprintf(f, "{\"steps\": %ld, \"mean\": %.6f, \"max\": %.6f, \"last\": %.6f},\n", L->imbalance_n,
                L->imbalance_sum / (double)L->imbalance_n, L->imbalance_max, L->imbalance_last);
    else
        fputs("null,\n", f);
    fprintf(f, "  \"phase_seconds\": {");
    for (int p = 0; p < T_NPHASES; p++) fprintf(f, "%s\"%s\": %.6f", p ? ", " : "", phase_name[p], L->t_total[p]);
    fprintf(f, "}\n}\n");
    fclose(f);
}

void log_close(struct runlog *L)
{
    if (L->cons) fclose(L->cons);
    if (L->timing) fclose(L->timing);
    L->cons = L->timing = NULL;
}
