/* GIZMO-format HDF5 initial conditions and snapshots, read and written
 * collectively with parallel HDF5 (one file per output). */
#ifndef MFMSPH_IO_H
#define MFMSPH_IO_H

#include <mpi.h>
#include <stddef.h>
#include "particles.h"

/* Longest file path handed to parallel HDF5. Open MPI's MPI-IO layer (4.1, its shared-file
 * component) aborts with a buffer overflow on paths longer than 244 characters, for reading
 * and writing alike (measured); longer paths are refused with a message instead. */
#define IO_MAX_PATH 220

/* What the IC reader needs to know to validate a file. */
struct ic_spec {
    int nphases;     /* CompositionType must lie in [0, nphases) */
    int need_H;      /* SmoothingLength is required (fixed smoothing lengths) */
    int periodic;    /* positions must lie inside [0, box) */
    double box;      /* BoxSize the header must carry */
};

/* Read an IC file into P's local slots (each rank a contiguous part of the file).
 * Returns 0, or -1 with err naming the file and the dataset (and the first bad
 * particle where that applies); all ranks return the same. *time receives the
 * header's Time. */
int io_read_ic(const char *file, MPI_Comm comm, const struct ic_spec *spec, struct particles *P, double *time,
               char *err, size_t errlen);

/* The unit system of the data: the engine is unit-agnostic, so a snapshot states the units
 * its IC states (Header/UnitLength_In_CGS, UnitMass_In_CGS, UnitVelocity_In_CGS, Unit_System). */
struct io_units {
    double length_cm;     /* code length in cm (100: metres); 0: not stated (placeholders of 1 are written) */
    double mass_g;        /* code mass in g (1000: kilograms) */
    double velocity_cm_s; /* code velocity in cm/s (100: m/s) */
    char system[240];     /* Header/Unit_System in words ("" : derived from the numbers when written) */
};

/* Read the unit attributes of an IC's header into u (rank 0 reads, all ranks receive).
 * Never fails: attributes that are missing or unreadable leave the units "not stated",
 * and u->system says so. */
void io_read_units(const char *file, MPI_Comm comm, struct io_units *u);

/* Write P's local particles to `file` (written under file.tmp, renamed when complete),
 * the header declaring `units` (NULL: not stated). Returns 0 or -1 with err set. */
int io_write_snapshot(const char *file, MPI_Comm comm, const struct particles *P, double time, double box,
                      const struct io_units *units, char *err, size_t errlen);

/* 1 when a snapshot file could not be closed (a write failed at the end, disk full): HDF5
 * then still holds it and crashes closing it again inside MPI_Finalize, so the process must
 * end through MPI_Abort instead. */
int io_library_broken(void);

#endif
