/* OutputDir hygiene: one run at a time per folder (a lock file), no fresh run over an
 * earlier run's output unless asked to set it aside, the run's identity (a run id drawn at
 * the fresh start, kept in OutputDir/run_id and in every restart file), and a path length
 * the parallel I/O layer can take. All functions are collective over comm; rank 0 touches
 * the file system and every rank returns the same. */
#ifndef MFMSPH_OUTDIR_H
#define MFMSPH_OUTDIR_H

#include <mpi.h>
#include <stddef.h>
#include <stdint.h>

/* Longest OutputDir accepted: the longest name the run writes in it
 * ("snapshot_failed_stepN.hdf5.tmp", about 40 characters) must keep every path within
 * IO_MAX_PATH (io.h), the limit of the parallel I/O layer. */
#define OUTDIR_MAX_LEN 160
/* The lock file in OutputDir: "pid PID host HOST". */
#define OUTDIR_LOCK_NAME "mfmsph.lock"
/* The run id of the run whose output OutputDir holds (16 hex digits). */
#define OUTDIR_RUN_ID_NAME "run_id"
/* The command-line flag that lets a fresh run set an earlier run's output aside. */
#define OUTDIR_SET_ASIDE_FLAG "--set-aside"

/* Check the path length and take OutputDir's lock (a stale lock of a dead process on this
 * host is taken over with a note on stdout). Fresh runs draw a new *run_id; resumed runs
 * read OutputDir/run_id. 0, or -1 with err naming the folder, the lock's holder (PID and
 * host) or the limit. */
int outdir_open(const char *outdir, MPI_Comm comm, int resume, uint64_t *run_id, char *err, size_t errlen);

/* Before a fresh run writes anything: refuse an OutputDir that holds an earlier run's output
 * (snapshots, restart files, logs) unless set_aside, which moves those files into
 * OutputDir/earlier_run_K/; then write run_id. 0, or -1 with err naming the files and the flag. */
int outdir_start_fresh(const char *outdir, MPI_Comm comm, int set_aside, uint64_t run_id, char *err,
                       size_t errlen);

/* Release the lock taken by outdir_open. */
void outdir_close(const char *outdir, MPI_Comm comm);

#endif
