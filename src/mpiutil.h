/* Small MPI helpers shared by the engine's building blocks. */
#ifndef MFMSPH_MPIUTIL_H
#define MFMSPH_MPIUTIL_H

#include <mpi.h>
#include <stddef.h>

/* Collective: if any rank `failed`, the lowest such rank's message `msg` (msglen
 * bytes) is copied to every rank and -1 is returned everywhere; else 0. */
int mpi_agree_on_error(MPI_Comm comm, int failed, char *msg, size_t msglen);

/* A scratch buffer: buf (*cap bytes) grown to at least `bytes` (and a quarter more, for sizes that
 * vary from step to step, as the ghosts do), its contents not kept; out of memory, every rank
 * stops with a message naming `what`. */
void *mpi_scratch_grow(void *buf, size_t *cap, size_t bytes, const char *what);

#endif
