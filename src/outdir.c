/* OutputDir hygiene; see outdir.h. */
#include "outdir.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <inttypes.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/time.h>
#include <unistd.h>
#include "io.h"
#include "mpiutil.h"

#define PATHLEN 4200

/* This host's name ("?" if unknown). */
static void host_name(char *buf, size_t len)
{
    if (gethostname(buf, len) != 0) snprintf(buf, len, "?");
    buf[len - 1] = '\0';
}

/* Create the lock file exclusively; 0, 1 when it exists, -1 on another error (errno set). */
static int lock_create(const char *path)
{
    const int fd = open(path, O_WRONLY | O_CREAT | O_EXCL, 0644);
    if (fd < 0) return errno == EEXIST ? 1 : -1;
    char host[256], text[400];
    host_name(host, sizeof host);
    const int n = snprintf(text, sizeof text, "pid %ld host %s\n", (long)getpid(), host);
    const int ok = write(fd, text, (size_t)n) == n;
    close(fd);
    return ok ? 0 : -1;
}

/* Rank 0's part of outdir_open's lock. */
static int lock_take(const char *outdir, char *err, size_t errlen)
{
    char path[PATHLEN];
    snprintf(path, sizeof path, "%s/%s", outdir, OUTDIR_LOCK_NAME);
    for (int attempt = 0; attempt < 2; attempt++) {
        const int c = lock_create(path);
        if (c == 0) return 0;
        if (c < 0) {
            snprintf(err, errlen, "cannot create the lock file '%s': %s", path, strerror(errno));
            return -1;
        }
        long pid = 0;
        char holder[256] = "?", host[256];
        FILE *f = fopen(path, "r");
        if (f) {
            if (fscanf(f, "pid %ld host %255s", &pid, holder) < 1) pid = 0;
            fclose(f);
        }
        host_name(host, sizeof host);
        const int same_host = strcmp(holder, host) == 0;
        const int dead = same_host && pid > 0 && kill((pid_t)pid, 0) != 0 && errno == ESRCH;
        if (!dead || attempt > 0) {
            snprintf(err, errlen, "OutputDir '%s' is in use by another mfmsph run (PID %ld on host %s, lock file '%s'); "
                     "wait for it to end, use another OutputDir, or remove the lock file if that run is gone",
                     outdir, pid, holder, path);
            return -1;
        }
        printf("note: taking over the stale lock '%s' of PID %ld on this host (%s): that process no longer exists\n",
               path, pid, host);
        fflush(stdout);
        unlink(path);
    }
    return -1;
}

/* A new run id from the clock, the PID and the host name (FNV-1a mixed). */
static uint64_t new_run_id(void)
{
    struct timeval tv;
    gettimeofday(&tv, NULL);
    char seed[400], host[256];
    host_name(host, sizeof host);
    snprintf(seed, sizeof seed, "%ld.%ld.%ld.%s", (long)tv.tv_sec, (long)tv.tv_usec, (long)getpid(), host);
    uint64_t h = 1469598103934665603ull;
    for (const char *s = seed; *s; s++) h = (h ^ (unsigned char)*s) * 1099511628211ull;
    return h ? h : 1;
}

int outdir_open(const char *outdir, MPI_Comm comm, int resume, uint64_t *run_id, char *err, size_t errlen)
{
    int rank, failed = 0;
    MPI_Comm_rank(comm, &rank);
    const size_t len = strlen(outdir);
    if (len > OUTDIR_MAX_LEN) {
        snprintf(err, errlen, "OutputDir '%s' is %zu characters long; at most %d are accepted (the parallel HDF5 / "
                 "MPI-IO layer aborts on file paths beyond %d characters, and the snapshot names add up to 40): use "
                 "a shorter path", outdir, len, OUTDIR_MAX_LEN, IO_MAX_PATH);
        return -1; /* the same on every rank */
    }
    unsigned long long id = 0;
    if (rank == 0) {
        failed = lock_take(outdir, err, errlen) != 0;
        const int locked = !failed;
        if (!failed && resume) {
            char path[PATHLEN];
            snprintf(path, sizeof path, "%s/%s", outdir, OUTDIR_RUN_ID_NAME);
            FILE *f = fopen(path, "r");
            if (!f || fscanf(f, "%16llx", &id) != 1 || id == 0) {
                snprintf(err, errlen, "OutputDir '%s' has no readable run id file '%s', which the fresh start of the "
                         "run wrote: its restart files cannot be matched to the run", outdir, path);
                failed = 1;
            }
            if (f) fclose(f);
        } else if (!failed) {
            id = new_run_id();
        }
        if (failed && locked) outdir_close(outdir, MPI_COMM_SELF);
    }
    MPI_Bcast(&id, 1, MPI_UNSIGNED_LONG_LONG, 0, comm);
    *run_id = id;
    return mpi_agree_on_error(comm, failed, err, errlen);
}

/* Whether `name` in OutputDir is what a run writes (snapshots, restart files, logs). */
static int is_run_output(const char *name)
{
    static const char *const exact[] = {"restartfiles", "conservation.txt", "timings.txt", "run_summary.json"};
    for (size_t k = 0; k < sizeof exact / sizeof exact[0]; k++)
        if (strcmp(name, exact[k]) == 0) return 1;
    const size_t n = strlen(name);
    return strncmp(name, "snapshot_", 9) == 0 && n > 5 &&
           (strcmp(name + n - 5, ".hdf5") == 0 || (n > 9 && strcmp(name + n - 9, ".hdf5.tmp") == 0));
}

/* Rank 0's part of outdir_start_fresh. */
static int fresh_local(const char *outdir, int set_aside, uint64_t run_id, char *err, size_t errlen)
{
    DIR *d = opendir(outdir);
    if (!d) {
        snprintf(err, errlen, "cannot list OutputDir '%s': %s", outdir, strerror(errno));
        return -1;
    }
    char names[600] = "";
    int count = 0;
    struct dirent *e;
    while ((e = readdir(d)))
        if (is_run_output(e->d_name)) {
            if (count < 4) {
                size_t used = strlen(names);
                snprintf(names + used, sizeof names - used, "%s%s", count ? ", " : "", e->d_name);
            }
            count++;
        }
    closedir(d);
    char path[PATHLEN], dest[PATHLEN];
    if (count > 0 && !set_aside) {
        snprintf(err, errlen, "OutputDir '%s' holds the output of an earlier run (%s%s; %d entries): a fresh run would "
                 "mix its snapshots with them. Use another OutputDir, remove them, resume that run with "
                 "'mfmsph PARAMS 1', or start afresh with 'mfmsph PARAMS 0 %s', which moves them into "
                 "OutputDir/earlier_run_N/", outdir, names, count > 4 ? ", ..." : "", count, OUTDIR_SET_ASIDE_FLAG);
        return -1;
    }
    if (count > 0) {
        int k = 1;
        for (struct stat st; k < 100000; k++) {
            snprintf(dest, sizeof dest, "%s/earlier_run_%d", outdir, k);
            if (stat(dest, &st) != 0) break;
        }
        if (mkdir(dest, 0755) != 0) {
            snprintf(err, errlen, "cannot create '%s' to set the earlier run's output aside: %s", dest, strerror(errno));
            return -1;
        }
        if (!(d = opendir(outdir))) {
            snprintf(err, errlen, "cannot list OutputDir '%s': %s", outdir, strerror(errno));
            return -1;
        }
        int failed = 0;
        while ((e = readdir(d)) && !failed)
            if (is_run_output(e->d_name) || strcmp(e->d_name, OUTDIR_RUN_ID_NAME) == 0) {
                char to[2 * PATHLEN];
                snprintf(path, sizeof path, "%s/%s", outdir, e->d_name);
                snprintf(to, sizeof to, "%s/%s", dest, e->d_name);
                if (rename(path, to) != 0) {
                    snprintf(err, errlen, "cannot move '%s' to '%s': %s", path, to, strerror(errno));
                    failed = 1;
                }
            }
        closedir(d);
        if (failed) return -1;
        printf("note: the earlier run's output in OutputDir (%d entries) was moved to %s\n", count, dest);
        fflush(stdout);
    }
    snprintf(path, sizeof path, "%s/%s", outdir, OUTDIR_RUN_ID_NAME);
    FILE *f = fopen(path, "w");
    const int ok = f && fprintf(f, "%016" PRIx64 "\n", run_id) > 0;
    if (f && fclose(f) != 0) {
        snprintf(err, errlen, "cannot write '%s'", path);
        return -1;
    }
    if (!ok) {
        snprintf(err, errlen, "cannot write '%s': %s", path, strerror(errno));
        return -1;
    }
    return 0;
}

int outdir_start_fresh(const char *outdir, MPI_Comm comm, int set_aside, uint64_t run_id, char *err,
                       size_t errlen)
{
    int rank, failed = 0;
    MPI_Comm_rank(comm, &rank);
    if (rank == 0) failed = fresh_local(outdir, set_aside, run_id, err, errlen) != 0;
    return mpi_agree_on_error(comm, failed, err, errlen);
}

void outdir_close(const char *outdir, MPI_Comm comm)
{
    int rank;
    MPI_Comm_rank(comm, &rank);
    if (rank != 0) return;
    char path[PATHLEN];
    snprintf(path, sizeof path, "%s/%s", outdir, OUTDIR_LOCK_NAME);
    FILE *f = fopen(path, "r");
    long pid = 0;
    if (f) {
        if (fscanf(f, "pid %ld", &pid) != 1) pid = 0;
        fclose(f);
    }
    if (pid == (long)getpid()) unlink(path); /* only our own lock */
}
