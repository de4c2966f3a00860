/* libFuzzer harness for the IC reader. The input bytes describe an IC rather than
 * being one: which datasets exist, their shapes and types, and the values, so that
 * every run produces a valid HDF5 file and the fuzzer explores mfmsph's checks (not
 * libhdf5's parser). Each input must be read or refused with a message naming the
 * file; never a crash. */
#include <hdf5.h>
#include <mpi.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "io.h"

/* A reader of the fuzz input that yields zeros once exhausted. */
struct bytes {
    const uint8_t *p;
    size_t n;
};
static unsigned take(struct bytes *b)
{
    if (!b->n) return 0;
    b->n--;
    return *b->p++;
}
static double take_double(struct bytes *b)
{
    const unsigned k = take(b);
    if (k == 255) return 0.0 / 0.0;
    if (k == 254) return 1.0 / 0.0;
    return ((int)k - 64) / 64.0 + take(b) / 16384.0;
}

static void dataset(hid_t g, const char *name, struct bytes *b, long long n, int ncomp)
{
    const unsigned mode = take(b);
    if (mode % 9 == 0) return;                            /* missing */
    const long long rows = mode % 9 == 1 ? n + 1 : n;    /* wrong length */
    const int cols = mode % 9 == 2 ? ncomp + 1 : ncomp;  /* wrong width */
    const int rank = (cols > 1 || mode % 9 == 3) ? 2 : 1;
    hsize_t dims[2] = {(hsize_t)rows, (hsize_t)cols};
    const int as_int = mode % 9 == 4;
    hid_t sp = H5Screate_simple(rank, dims, NULL);
    hid_t ds = H5Dcreate2(g, name, as_int ? H5T_NATIVE_INT : H5T_NATIVE_DOUBLE, sp, H5P_DEFAULT, H5P_DEFAULT,
                          H5P_DEFAULT);
    const size_t count = (size_t)(rows * cols);
    double *v = malloc(sizeof(double) * (count + 1));
    int *iv = malloc(sizeof(int) * (count + 1));
    for (size_t k = 0; k < count; k++) {
        v[k] = take_double(b);
        iv[k] = (int)take(b) - 3;
    }
    H5Dwrite(ds, as_int ? H5T_NATIVE_INT : H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, as_int ? (void *)iv : v);
    free(v);
    free(iv);
    H5Dclose(ds);
    H5Sclose(sp);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static int mpi = 0;
    if (!mpi) {
        MPI_Init(NULL, NULL);
        mpi = 1;
    }
    struct bytes b = {data, size};
    char file[64];
    snprintf(file, sizeof file, "/tmp/mfmsph_fuzz_ic_%d.hdf5", (int)getpid());
    const long long n = 1 + take(&b) % 12;
    hid_t f = H5Fcreate(file, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    const unsigned hmode = take(&b);
    /* hmode / 7 picks an attribute whose extent is larger than the reader's buffer (the
     * reader must refuse it instead of overrunning): 1 NumPart_Total[9], 2 BoxSize[4],
     * 3 Time[3], 4 NumPart_Total_HighWord[8], 5 BoxSize as a string */
    const unsigned ext = (hmode / 7) % 6;
    if (hmode % 7 != 0) {
        hid_t h = H5Gcreate2(f, "Header", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        unsigned np[9] = {(unsigned)(hmode % 7 == 1 ? 0 : n), 0, 0, 0, 0, 0, 0, 0, 0};
        hsize_t six = ext == 1 ? 9 : 6;
        hid_t sp = H5Screate_simple(1, &six, NULL);
        hid_t a = H5Acreate2(h, "NumPart_Total", H5T_NATIVE_UINT, sp, H5P_DEFAULT, H5P_DEFAULT);
        H5Awrite(a, H5T_NATIVE_UINT, np);
        H5Aclose(a);
        if (ext == 4) {
            a = H5Acreate2(h, "NumPart_Total_HighWord", H5T_NATIVE_UINT, sp, H5P_DEFAULT, H5P_DEFAULT);
            H5Awrite(a, H5T_NATIVE_UINT, np + 1); /* zeros */
            H5Aclose(a);
        }
        H5Sclose(sp);
        hid_t sc = H5Screate(H5S_SCALAR);
        hsize_t four = ext == 2 ? 4 : 3;
        hid_t big = H5Screate_simple(1, &four, NULL);
        const double box[4] = {hmode % 7 == 2 ? 2.0 : 1.0, 1.0, 1.0, 1.0}, t[3] = {0.0, 0.0, 0.0};
        if (hmode % 7 != 3 && ext == 5) {
            hid_t str = H5Tcopy(H5T_C_S1);
            H5Tset_size(str, 4);
            a = H5Acreate2(h, "BoxSize", str, sc, H5P_DEFAULT, H5P_DEFAULT);
            H5Awrite(a, str, "1.0");
            H5Aclose(a);
            H5Tclose(str);
        } else if (hmode % 7 != 3) {
            a = H5Acreate2(h, "BoxSize", H5T_NATIVE_DOUBLE, ext == 2 ? big : sc, H5P_DEFAULT, H5P_DEFAULT);
            H5Awrite(a, H5T_NATIVE_DOUBLE, box);
            H5Aclose(a);
        }
        a = H5Acreate2(h, "Time", H5T_NATIVE_DOUBLE, ext == 3 ? big : sc, H5P_DEFAULT, H5P_DEFAULT);
        H5Awrite(a, H5T_NATIVE_DOUBLE, t);
        H5Aclose(a);
        H5Sclose(big);
        H5Sclose(sc);
        H5Gclose(h);
    }
    if (take(&b) % 5 != 0) {
        hid_t g = H5Gcreate2(f, "PartType0", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        dataset(g, "Coordinates", &b, n, 3);
        dataset(g, "Velocities", &b, n, 3);
        dataset(g, "ParticleIDs", &b, n, 1);
        dataset(g, "Masses", &b, n, 1);
        dataset(g, "CompositionType", &b, n, 1);
        dataset(g, "SmoothingLength", &b, n, 1);
        H5Gclose(g);
    }
    H5Fclose(f);
    struct particles P;
    particles_init(&P, 8, 0);
    const struct ic_spec spec = {2, 1, 1, 1.0};
    double t;
    char err[2048] = "";
    if (io_read_ic(file, MPI_COMM_WORLD, &spec, &P, &t, err, sizeof err) != 0 && !strstr(err, file)) abort();
    particles_free(&P);
    unlink(file);
    return 0;
}
