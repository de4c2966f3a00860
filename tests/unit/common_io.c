/* HDF5 round trip: particles written by io_write_snapshot and read back by
 * io_read_ic are bit-for-bit the same; a damaged IC is refused naming the dataset. */
#include <math.h>
#include <mpi.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "check.h"
#include "common.h"
#include "io.h"

int main(int argc, char **argv)
{
    MPI_Init(&argc, &argv);
    struct particles P, Q;
    particles_init(&P, 8, 0);
    particles_init(&Q, 8, 0);
    const size_t n = 257;
    particles_reserve(&P, n);
    P.n_local = n;
    srand(7);
    for (size_t i = 0; i < n; i++) {
        for (int k = 0; k < DIM; k++) {
            P.pos[i][k] = 2.0 * rand() / ((double)RAND_MAX + 1.0);
            P.vel[i][k] = rand() / (double)RAND_MAX - 0.5;
        }
        P.mass[i] = 1e-3 * (1.0 + rand() / (double)RAND_MAX);
        P.H[i] = 0.1 + 0.01 * (double)(i % 7);
        P.id[i] = 1000 + i;
        P.phase[i] = (int)(i % 2);
        P.rho[i] = 1.0 + 1e-3 * (double)i;
        P.pressure[i] = 100.0 + (double)i;
    }
    char err[1024];
    const char *file = "/tmp/mfmsph_unit_io.hdf5";
    check_true("snapshot written", io_write_snapshot(file, MPI_COMM_WORLD, &P, 0.25, 2.0, NULL, err, sizeof err) == 0);
    const struct ic_spec spec = {2, 1, 1, 2.0};
    double t = 0;
    const int rd = io_read_ic(file, MPI_COMM_WORLD, &spec, &Q, &t, err, sizeof err);
    check_true("snapshot read back as an IC", rd == 0);
    if (rd) printf("     %s\n", err);
    int same = Q.n_local == n;
    for (size_t i = 0; same && i < n; i++) {
        same &= memcmp(P.pos[i], Q.pos[i], sizeof P.pos[i]) == 0 && memcmp(P.vel[i], Q.vel[i], sizeof P.vel[i]) == 0;
        same &= P.mass[i] == Q.mass[i] && P.H[i] == Q.H[i] && P.id[i] == Q.id[i] && P.phase[i] == Q.phase[i];
    }
    check_true("every field identical", same);
    check_small("time", t - 0.25, 0.0);
    /* one phase only: the CompositionType of the odd particles is now invalid */
    const struct ic_spec one = {1, 1, 1, 2.0};
    io_read_ic(file, MPI_COMM_WORLD, &one, &Q, &t, err, sizeof err);
    check_true("phase out of range names CompositionType and the particle",
               strstr(err, "PartType0/CompositionType") && strstr(err, "ParticleID 1001"));
    const struct ic_spec box = {2, 1, 1, 3.0};
    io_read_ic(file, MPI_COMM_WORLD, &box, &Q, &t, err, sizeof err);
    check_true("box size mismatch names BoxSize", strstr(err, "BoxSize") != NULL);
    FILE *f = fopen("/tmp/mfmsph_unit_io_bad.hdf5", "w");
    fputs("not hdf5", f);
    fclose(f);
    io_read_ic("/tmp/mfmsph_unit_io_bad.hdf5", MPI_COMM_WORLD, &spec, &Q, &t, err, sizeof err);
    check_true("a text file is refused as not HDF5", strstr(err, "not an HDF5 file") != NULL);
    io_read_ic("/tmp/does/not/exist.hdf5", MPI_COMM_WORLD, &spec, &Q, &t, err, sizeof err);
    check_true("a missing file is named", strstr(err, "/tmp/does/not/exist.hdf5") && strstr(err, "cannot be opened"));
    /* units: the header states what it is given, and io_read_units reads it back (numbers and words) */
    struct io_units u;
    io_read_units(file, MPI_COMM_WORLD, &u);
    check_true("no units given: not stated, placeholders of 1", u.length_cm == 1.0 && strstr(u.system, "not stated"));
    const struct io_units si = {100.0, 1000.0, 100.0, ""};
    io_write_snapshot(file, MPI_COMM_WORLD, &P, 0.25, 2.0, &si, err, sizeof err);
    io_read_units(file, MPI_COMM_WORLD, &u);
    check_true("SI units round trip", u.length_cm == 100.0 && u.mass_g == 1000.0 && u.velocity_cm_s == 100.0 &&
                                          strncmp(u.system, "SI:", 3) == 0);
    io_read_units("/tmp/does/not/exist.hdf5", MPI_COMM_WORLD, &u);
    check_true("a missing IC leaves the units not stated", u.length_cm == 0.0 && strstr(u.system, "not stated"));
    remove(file);
    particles_free(&P);
    particles_free(&Q);
    const int status = check_status();
    MPI_Finalize();
    return status;
}
