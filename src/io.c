/* GIZMO-format HDF5 I/O; see io.h. */
#include "io.h"

#include <hdf5.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/statvfs.h>
#include "common.h"
#include "mpiutil.h"


/* ---------------------------------------------------------------- reading */

/* Check a dataset's presence, rank, shape and type class; 0 or -1 with err. */
static int check_dataset(hid_t grp, const char *file, const char *name, long long n, int ncomp,
                         H5T_class_t cls, char *err, size_t errlen)
{
    if (H5Lexists(grp, name, H5P_DEFAULT) <= 0) {
        snprintf(err, errlen, "IC file '%s': dataset PartType0/%s is missing", file, name);
        return -1;
    }
    hid_t ds = H5Dopen2(grp, name, H5P_DEFAULT);
    if (ds < 0) {
        snprintf(err, errlen, "IC file '%s': dataset PartType0/%s cannot be opened", file, name);
        return -1;
    }
    hid_t sp = H5Dget_space(ds), ty = H5Dget_type(ds);
    hsize_t dims[3] = {0, 0, 0};
    const int rank = H5Sget_simple_extent_ndims(sp);
    if (rank >= 1 && rank <= 2) H5Sget_simple_extent_dims(sp, dims, NULL);
    const H5T_class_t c = H5Tget_class(ty);
    int status = 0;
    const int want_rank = ncomp > 1 ? 2 : 1;
    if (rank != want_rank || (long long)dims[0] != n || (ncomp > 1 && (int)dims[1] != ncomp)) {
        if (ncomp > 1)
            snprintf(err, errlen, "IC file '%s': dataset PartType0/%s must have shape (%lld, %d), it has rank %d "
                                  "and shape (%llu, %llu)", file, name, n, ncomp, rank,
                     (unsigned long long)dims[0], (unsigned long long)dims[1]);
        else
            snprintf(err, errlen, "IC file '%s': dataset PartType0/%s must have shape (%lld,), it has rank %d "
                                  "and shape (%llu, ...)", file, name, n, rank, (unsigned long long)dims[0]);
        status = -1;
    } else if (c != cls) {
        snprintf(err, errlen, "IC file '%s': dataset PartType0/%s must hold %s, it holds another type", file, name,
                 cls == H5T_FLOAT ? "floating-point numbers" : "integers");
        status = -1;
    }
    H5Tclose(ty);
    H5Sclose(sp);
    H5Dclose(ds);
    return status;
}

/* Read rows [start, start + count) of a dataset into buf as type mem_type. */
static int read_rows(hid_t grp, const char *name, hid_t mem_type, long long start, long long count, int ncomp,
                     void *buf)
{
    hid_t ds = H5Dopen2(grp, name, H5P_DEFAULT);
    hid_t fsp = H5Dget_space(ds);
    hsize_t off[2] = {(hsize_t)start, 0}, cnt[2] = {(hsize_t)count, (hsize_t)ncomp};
    const int rank = ncomp > 1 ? 2 : 1;
    H5Sselect_hyperslab(fsp, H5S_SELECT_SET, off, NULL, cnt, NULL);
    hid_t msp = H5Screate_simple(rank, cnt, NULL);
    if (count == 0) {
        H5Sselect_none(fsp);
        H5Sselect_none(msp);
    }
    hid_t xfer = H5Pcreate(H5P_DATASET_XFER);
    H5Pset_dxpl_mpio(xfer, H5FD_MPIO_COLLECTIVE);
    const herr_t e = H5Dread(ds, mem_type, msp, fsp, xfer, buf);
    H5Pclose(xfer);
    H5Sclose(msp);
    H5Sclose(fsp);
    H5Dclose(ds);
    return e < 0 ? -1 : 0;
}

/* Read header attribute `name` (numbers, between 1 and `room` of them) into buf as mem_type,
 * after checking its extent and type so that it cannot overrun buf. 0, or -1 with err naming
 * the attribute and what is wrong (missing, not numbers, too many values). */
static int read_attr(hid_t hdr, const char *file, const char *name, hid_t mem_type, void *buf, int room, char *err,
                     size_t errlen)
{
    if (hdr < 0 || H5Aexists(hdr, name) <= 0) {
        snprintf(err, errlen, "IC file '%s': attribute Header/%s is missing", file, name);
        return -1;
    }
    hid_t a = H5Aopen(hdr, name, H5P_DEFAULT);
    hid_t sp = a >= 0 ? H5Aget_space(a) : -1, ty = a >= 0 ? H5Aget_type(a) : -1;
    const hssize_t npoints = sp >= 0 ? H5Sget_simple_extent_npoints(sp) : -1;
    const H5T_class_t cls = ty >= 0 ? H5Tget_class(ty) : H5T_NO_CLASS;
    int status = 0;
    if (a < 0 || sp < 0 || ty < 0) {
        snprintf(err, errlen, "IC file '%s': attribute Header/%s cannot be opened", file, name);
        status = -1;
    } else if (cls != H5T_INTEGER && cls != H5T_FLOAT) {
        snprintf(err, errlen, "IC file '%s': attribute Header/%s must hold numbers, it holds another type", file, name);
        status = -1;
    } else if (npoints < 1 || npoints > room) {
        snprintf(err, errlen, "IC file '%s': attribute Header/%s has %lld values, it must have %s%d", file, name,
                 (long long)npoints, room > 1 ? "1 to " : "", room);
        status = -1;
    } else if (H5Aread(a, mem_type, buf) < 0) {
        snprintf(err, errlen, "IC file '%s': attribute Header/%s cannot be read as %s", file, name,
                 mem_type == H5T_NATIVE_DOUBLE ? "a number" : "whole numbers");
        status = -1;
    }
    if (ty >= 0) H5Tclose(ty);
    if (sp >= 0) H5Sclose(sp);
    if (a >= 0) H5Aclose(a);
    return status;
}

/* Validate this rank's part of the IC; 0 or -1 with err naming dataset and particle. */
static int validate_ic(const char *file, const struct ic_spec *spec, const struct particles *P, long long start,
                       char *err, size_t errlen)
{
    for (size_t i = 0; i < P->n_local; i++) {
        const long long row = start + (long long)i;
        for (int k = 0; k < 3; k++) {
            if (!isfinite(P->pos[i][k]) || !isfinite(P->vel[i][k])) {
                snprintf(err, errlen, "IC file '%s': dataset PartType0/%s has a non-finite value at row %lld "
                                      "(ParticleID %llu)", file, isfinite(P->pos[i][k]) ? "Velocities" : "Coordinates",
                         row, (unsigned long long)P->id[i]);
                return -1;
            }
        }
        if (DIM == 2 && (P->pos[i][2] != 0.0 || P->vel[i][2] != 0.0)) {
            snprintf(err, errlen, "IC file '%s': row %lld (ParticleID %llu) has a non-zero z in PartType0/%s, but this "
                                  "is a 2D build (BOX_SPATIAL_DIMENSION=2); build with BOX_SPATIAL_DIMENSION=3 for 3D "
                                  "ICs", file, row, (unsigned long long)P->id[i],
                     P->pos[i][2] != 0.0 ? "Coordinates" : "Velocities");
            return -1;
        }
        if (spec->periodic)
            for (int k = 0; k < DIM; k++)
                if (P->pos[i][k] < 0.0 || P->pos[i][k] >= spec->box) {
                    snprintf(err, errlen, "IC file '%s': dataset PartType0/Coordinates row %lld (ParticleID %llu) "
                                          "lies outside the periodic box [0, %g)", file, row,
                             (unsigned long long)P->id[i], spec->box);
                    return -1;
                }
        if (!(P->mass[i] > 0.0) || !isfinite(P->mass[i])) {
            snprintf(err, errlen, "IC file '%s': dataset PartType0/Masses row %lld (ParticleID %llu) is %g; masses "
                                  "must be positive and finite", file, row, (unsigned long long)P->id[i], P->mass[i]);
            return -1;
        }
        if (P->phase[i] < 0 || P->phase[i] >= spec->nphases) {
            snprintf(err, errlen, "IC file '%s': dataset PartType0/CompositionType row %lld (ParticleID %llu) is %d, "
                                  "but the parameter file defines phases 0..%d", file, row,
                     (unsigned long long)P->id[i], P->phase[i], spec->nphases - 1);
            return -1;
        }
#ifdef BOX_BND_PARTICLES
        if (P->wall[i] != 0 && P->wall[i] != 1) {
            snprintf(err, errlen, "IC file '%s': dataset PartType0/WallFlag row %lld (ParticleID %llu) is %d; it must "
                                  "be 0 (fluid) or 1 (wall)", file, row, (unsigned long long)P->id[i], P->wall[i]);
            return -1;
        }
#endif
        if (spec->need_H && (!(P->H[i] > 0.0) || !isfinite(P->H[i]))) {
            snprintf(err, errlen, "IC file '%s': dataset PartType0/SmoothingLength row %lld (ParticleID %llu) is %g; "
                                  "it must be positive", file, row, (unsigned long long)P->id[i], P->H[i]);
            return -1;
        }
    }
    return 0;
}

/* An ID and the file row that holds it. */
struct id_row {
    unsigned long long id, row;
};

static int cmp_id_row(const void *a, const void *b)
{
    const struct id_row *x = a, *y = b;
    if (x->id != y->id) return x->id < y->id ? -1 : 1;
    return x->row < y->row ? -1 : x->row > y->row;
}

/* Collective: no ParticleID occurs twice in the file. Each rank sends its (ID, row) pairs to
 * rank ID mod nranks, which sorts them. 0, or -1 with err naming the ID and both rows. */
static int check_unique_ids(MPI_Comm comm, const char *file, const struct particles *P, long long start, char *err,
                            size_t errlen)
{
    int nranks;
    MPI_Comm_size(comm, &nranks);
    int *scount = calloc((size_t)nranks, sizeof(int)), *rcount = calloc((size_t)nranks, sizeof(int));
    int *sdispl = calloc((size_t)nranks, sizeof(int)), *rdispl = calloc((size_t)nranks, sizeof(int));
    if (!scount || !rcount || !sdispl || !rdispl) {
        fprintf(stderr, "error: out of memory checking the ParticleIDs of '%s'\n", file);
        MPI_Abort(comm, 1);
    }
    for (size_t i = 0; i < P->n_local; i++) scount[P->id[i] % (unsigned long long)nranks] += 2;
    MPI_Alltoall(scount, 1, MPI_INT, rcount, 1, MPI_INT, comm);
    long long nsend = 0, nrecv = 0;
    for (int r = 0; r < nranks; r++) {
        sdispl[r] = (int)nsend;
        rdispl[r] = (int)nrecv;
        nsend += scount[r];
        nrecv += rcount[r];
    }
    unsigned long long *sbuf = malloc(sizeof *sbuf * (size_t)(nsend + 2));
    struct id_row *rbuf = malloc(sizeof *rbuf * (size_t)(nrecv / 2 + 1));
    int *fill = calloc((size_t)nranks, sizeof(int));
    if (!sbuf || !rbuf || !fill) {
        fprintf(stderr, "error: out of memory checking the ParticleIDs of '%s'\n", file);
        MPI_Abort(comm, 1);
    }
    for (size_t i = 0; i < P->n_local; i++) {
        const int r = (int)(P->id[i] % (unsigned long long)nranks);
        sbuf[sdispl[r] + fill[r]++] = P->id[i];
        sbuf[sdispl[r] + fill[r]++] = (unsigned long long)(start + (long long)i);
    }
    MPI_Alltoallv(sbuf, scount, sdispl, MPI_UNSIGNED_LONG_LONG, rbuf, rcount, rdispl, MPI_UNSIGNED_LONG_LONG, comm);
    const size_t m = (size_t)(nrecv / 2);
    qsort(rbuf, m, sizeof *rbuf, cmp_id_row);
    int dup = 0;
    for (size_t k = 1; k < m && !dup; k++)
        if (rbuf[k].id == rbuf[k - 1].id) {
            snprintf(err, errlen, "IC file '%s': dataset PartType0/ParticleIDs holds ID %llu twice (rows %llu and %llu); "
                     "IDs must be unique", file, rbuf[k].id, rbuf[k - 1].row, rbuf[k].row);
            dup = 1;
        }
    free(sbuf);
    free(rbuf);
    free(fill);
    free(scount);
    free(rcount);
    free(sdispl);
    free(rdispl);
    return mpi_agree_on_error(comm, dup, err, errlen);
}

int io_read_ic(const char *file, MPI_Comm comm, const struct ic_spec *spec, struct particles *P, double *time,
               char *err, size_t errlen)
{
    int rank, nranks, failed = 0;
    MPI_Comm_rank(comm, &rank);
    MPI_Comm_size(comm, &nranks);
    err[0] = '\0';
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
    if (strlen(file) > IO_MAX_PATH) { /* the same on every rank */
        snprintf(err, errlen, "IC file path '%s' is %zu characters long; at most %d are accepted (the parallel "
                 "HDF5 / MPI-IO layer aborts on longer paths): move or link the file to a shorter path", file,
                 strlen(file), IO_MAX_PATH);
        return -1;
    }

    FILE *probe = fopen(file, "rb");
    if (!probe) {
        snprintf(err, errlen, "IC file '%s' cannot be opened (missing or unreadable)", file);
        return mpi_agree_on_error(comm, 1, err, errlen);
    }
    fclose(probe);
    if (H5Fis_hdf5(file) <= 0) {
        snprintf(err, errlen, "IC file '%s' is not an HDF5 file (or is truncated)", file);
        return mpi_agree_on_error(comm, 1, err, errlen);
    }
    hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
    H5Pset_fapl_mpio(fapl, comm, MPI_INFO_NULL);
    hid_t f = H5Fopen(file, H5F_ACC_RDONLY, fapl);
    H5Pclose(fapl);
    if (f < 0) {
        snprintf(err, errlen, "IC file '%s' cannot be opened as HDF5 (truncated or damaged?)", file);
        return mpi_agree_on_error(comm, 1, err, errlen);
    }
    hid_t hdr = -1, grp = -1;
    unsigned long long ntot[6] = {0}, nhigh[6] = {0};
    double box = 0.0;
    if (H5Lexists(f, "Header", H5P_DEFAULT) <= 0 || (hdr = H5Gopen2(f, "Header", H5P_DEFAULT)) < 0) {
        snprintf(err, errlen, "IC file '%s': group Header is missing", file);
        failed = 1;
    } else if (read_attr(hdr, file, "NumPart_Total", H5T_NATIVE_ULLONG, ntot, 6, err, errlen)) {
        failed = 1;
    } else if (read_attr(hdr, file, "BoxSize", H5T_NATIVE_DOUBLE, &box, 1, err, errlen)) {
        failed = 1;
    } else if (spec->periodic && !(fabs(box - spec->box) <= 1e-12 * spec->box)) {
        snprintf(err, errlen, "IC file '%s': Header/BoxSize is %.15g but the parameter file's BoxSize is %.15g", file,
                 box, spec->box);
        failed = 1;
    } else if (read_attr(hdr, file, "Time", H5T_NATIVE_DOUBLE, time, 1, err, errlen)) {
        failed = 1;
    } else if (hdr >= 0 && H5Aexists(hdr, "NumPart_Total_HighWord") > 0 &&
               read_attr(hdr, file, "NumPart_Total_HighWord", H5T_NATIVE_ULLONG, nhigh, 6, err, errlen)) {
        failed = 1;
    } else if (nhigh[0] >= (1ull << 30)) {
        snprintf(err, errlen, "IC file '%s': Header/NumPart_Total_HighWord[0] is %llu: more particles than any file "
                 "holds", file, nhigh[0]);
        failed = 1;
    } else if (H5Lexists(f, "PartType0", H5P_DEFAULT) <= 0 || (grp = H5Gopen2(f, "PartType0", H5P_DEFAULT)) < 0) {
        snprintf(err, errlen, "IC file '%s': group PartType0 is missing", file);
        failed = 1;
    }
    const long long n = (long long)(ntot[0] + (nhigh[0] << 32));
    if (!failed && n <= 0) {
        snprintf(err, errlen, "IC file '%s': Header/NumPart_Total[0] is 0: no gas particles", file);
        failed = 1;
    }
    static const struct { const char *name; int ncomp; H5T_class_t cls; } want[] = {
        {"Coordinates", 3, H5T_FLOAT}, {"Velocities", 3, H5T_FLOAT}, {"ParticleIDs", 1, H5T_INTEGER},
        {"Masses", 1, H5T_FLOAT}, {"CompositionType", 1, H5T_INTEGER}, {"SmoothingLength", 1, H5T_FLOAT},
    };
    const int nwant = sizeof want / sizeof want[0];
    int have_H = 0;
    for (int w = 0; w < nwant && !failed; w++) {
        if (w == nwant - 1 && !spec->need_H && H5Lexists(grp, want[w].name, H5P_DEFAULT) <= 0) break;
        if (check_dataset(grp, file, want[w].name, n, want[w].ncomp, want[w].cls, err, errlen)) failed = 1;
        else if (w == nwant - 1) have_H = 1;
    }
    /* wall particles (BOX_BND_PARTICLES): PartType0/WallFlag, 1 for a wall; optional */
    const int have_wall = !failed && H5Lexists(grp, "WallFlag", H5P_DEFAULT) > 0;
#ifdef BOX_BND_PARTICLES
    if (have_wall && check_dataset(grp, file, "WallFlag", n, 1, H5T_INTEGER, err, errlen)) failed = 1;
#else
    if (have_wall) {
        snprintf(err, errlen, "IC file '%s': dataset PartType0/WallFlag marks wall particles, but this build has no "
                 "walls: build with BOX_BND_PARTICLES in Config.sh", file);
        failed = 1;
    }
#endif
    if (!failed) {
        const long long start = n * rank / nranks, count = n * (rank + 1) / nranks - start;
        particles_reserve(P, (size_t)count + 1);
        P->n_local = (size_t)count;
        P->n_ghost = 0;
        int e = 0;
        e |= read_rows(grp, "Coordinates", H5T_NATIVE_DOUBLE, start, count, 3, P->pos);
        e |= read_rows(grp, "Velocities", H5T_NATIVE_DOUBLE, start, count, 3, P->vel);
        e |= read_rows(grp, "ParticleIDs", H5T_NATIVE_UINT64, start, count, 1, P->id);
        e |= read_rows(grp, "Masses", H5T_NATIVE_DOUBLE, start, count, 1, P->mass);
        e |= read_rows(grp, "CompositionType", H5T_NATIVE_INT, start, count, 1, P->phase);
        if (have_H) e |= read_rows(grp, "SmoothingLength", H5T_NATIVE_DOUBLE, start, count, 1, P->H);
#ifdef BOX_BND_PARTICLES
        if (have_wall) e |= read_rows(grp, "WallFlag", H5T_NATIVE_INT, start, count, 1, P->wall);
        else memset(P->wall, 0, (size_t)count * sizeof *P->wall);
#endif
        if (e) {
            snprintf(err, errlen, "IC file '%s': reading PartType0 failed (truncated file?)", file);
            failed = 1;
        } else {
            for (size_t i = 0; i < P->n_local; i++) memcpy(P->vel_pred[i], P->vel[i], sizeof P->vel[i]);
            failed = validate_ic(file, spec, P, start, err, errlen) != 0;
        }
    }
    if (grp >= 0) H5Gclose(grp);
    if (hdr >= 0) H5Gclose(hdr);
    H5Fclose(f);
    if (mpi_agree_on_error(comm, failed, err, errlen)) return -1;
    return check_unique_ids(comm, file, P, (long long)(n * rank / nranks), err, errlen);
}

/* Header/Unit_System: the units in words, so that a reader need not guess from the numbers. */
static const char *units_text(const struct io_units *u)
{
    if (u->system[0]) return u->system;
    if (u->length_cm == 0.0) return "not stated by the IC; the UnitX_In_CGS values of 1 are placeholders";
    if (u->length_cm == 100.0 && u->mass_g == 1000.0 && u->velocity_cm_s == 100.0)
        return "SI: length m, mass kg, velocity m/s, time s";
    if (u->length_cm == 1.0 && u->mass_g == 1.0 && u->velocity_cm_s == 1.0)
        return "CGS: length cm, mass g, velocity cm/s, time s";
    return "length, mass and velocity units as in UnitLength/Mass/Velocity_In_CGS (cm, g, cm/s)";
}

/* Read a scalar string attribute, fixed-length or variable-length (as h5py writes str), into
 * buf (len bytes, NUL-terminated, cut to fit); 0 or -1. */
static int read_string_attr(hid_t hdr, const char *name, char *buf, size_t len)
{
    if (H5Aexists(hdr, name) <= 0) return -1;
    hid_t a = H5Aopen(hdr, name, H5P_DEFAULT), ty = H5Aget_type(a);
    int status = -1;
    if (H5Tget_class(ty) == H5T_STRING) {
        hid_t mem = H5Tcopy(H5T_C_S1);
        H5Tset_cset(mem, H5Tget_cset(ty));
        if (H5Tis_variable_str(ty) > 0) {
            char *text = NULL;
            H5Tset_size(mem, H5T_VARIABLE);
            if (H5Aread(a, mem, &text) >= 0 && text) {
                snprintf(buf, len, "%s", text);
                status = 0;
            }
            if (text) H5free_memory(text);
        } else {
            const size_t n = H5Tget_size(ty);
            char *text = calloc(n + 1, 1);
            H5Tset_size(mem, n + 1);
            if (text && H5Aread(a, mem, text) >= 0) {
                snprintf(buf, len, "%s", text);
                status = 0;
            }
            free(text);
        }
        H5Tclose(mem);
    }
    H5Tclose(ty);
    H5Aclose(a);
    return status;
}

void io_read_units(const char *file, MPI_Comm comm, struct io_units *u)
{
    int rank;
    MPI_Comm_rank(comm, &rank);
    memset(u, 0, sizeof *u);
    if (rank == 0) {
        H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
        hid_t f = H5Fopen(file, H5F_ACC_RDONLY, H5P_DEFAULT);
        hid_t hdr = f >= 0 && H5Lexists(f, "Header", H5P_DEFAULT) > 0 ? H5Gopen2(f, "Header", H5P_DEFAULT) : -1;
        double v[3] = {0.0, 0.0, 0.0};
        char msg[512]; /* the units are optional: a missing or malformed one means "not stated" */
        const int have = hdr >= 0 &&
                         read_attr(hdr, file, "UnitLength_In_CGS", H5T_NATIVE_DOUBLE, &v[0], 1, msg, sizeof msg) == 0 &&
                         read_attr(hdr, file, "UnitMass_In_CGS", H5T_NATIVE_DOUBLE, &v[1], 1, msg, sizeof msg) == 0 &&
                         read_attr(hdr, file, "UnitVelocity_In_CGS", H5T_NATIVE_DOUBLE, &v[2], 1, msg, sizeof msg) == 0;
        if (have && v[0] > 0.0 && v[1] > 0.0 && v[2] > 0.0 && isfinite(v[0] * v[1] * v[2])) {
            u->length_cm = v[0];
            u->mass_g = v[1];
            u->velocity_cm_s = v[2];
            if (read_string_attr(hdr, "Unit_System", u->system, sizeof u->system) || !u->system[0])
                snprintf(u->system, sizeof u->system, "%s", units_text(u)); /* from the numbers */
        } else {
            snprintf(u->system, sizeof u->system, "not stated: IC '%.120s' is unreadable or has no valid Header/UnitX_In_CGS; the "
                     "values of 1 are placeholders", file);
        }
        if (hdr >= 0) H5Gclose(hdr);
        if (f >= 0) H5Fclose(f);
    }
    MPI_Bcast(u, (int)sizeof *u, MPI_BYTE, 0, comm);
}

/* ---------------------------------------------------------------- writing */

static void write_attr(hid_t loc, const char *name, hid_t mem_type, hid_t file_type, int count, const void *v)
{
    hsize_t d = (hsize_t)count;
    hid_t sp = count == 1 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &d, NULL);
    hid_t a = H5Acreate2(loc, name, file_type, sp, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, mem_type, v);
    H5Aclose(a);
    H5Sclose(sp);
}

static void write_string_attr(hid_t loc, const char *name, const char *s)
{
    hid_t ty = H5Tcopy(H5T_C_S1);
    H5Tset_size(ty, strlen(s) + 1);
    hid_t sp = H5Screate(H5S_SCALAR);
    hid_t a = H5Acreate2(loc, name, ty, sp, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, ty, s);
    H5Aclose(a);
    H5Sclose(sp);
    H5Tclose(ty);
}

/* Create dataset `name` of ntot rows and write this rank's rows at `offset`. */
static int write_rows(hid_t grp, const char *name, hid_t mem_type, hid_t file_type, long long ntot,
                      long long offset, long long count, int ncomp, const void *buf)
{
    const int rank = ncomp > 1 ? 2 : 1;
    hsize_t dims[2] = {(hsize_t)ntot, (hsize_t)ncomp};
    hid_t fsp = H5Screate_simple(rank, dims, NULL);
    hid_t ds = H5Dcreate2(grp, name, file_type, fsp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    hsize_t off[2] = {(hsize_t)offset, 0}, cnt[2] = {(hsize_t)count, (hsize_t)ncomp};
    hid_t msp = H5Screate_simple(rank, cnt, NULL);
    if (count > 0) {
        H5Sselect_hyperslab(fsp, H5S_SELECT_SET, off, NULL, cnt, NULL);
    } else {
        H5Sselect_none(fsp);
        H5Sselect_none(msp);
    }
    hid_t xfer = H5Pcreate(H5P_DATASET_XFER);
    H5Pset_dxpl_mpio(xfer, H5FD_MPIO_COLLECTIVE);
    const herr_t e = H5Dwrite(ds, mem_type, msp, fsp, xfer, buf);
    H5Pclose(xfer);
    H5Sclose(msp);
    H5Sclose(fsp);
    H5Dclose(ds);
    return e < 0 ? -1 : 0;
}

/* Write the unit attributes: GIZMO's three numbers, the time unit they imply, Unit_System,
 * and in 2D what the masses and densities of a z-invariant slab mean. */
static void write_units(hid_t hdr, const struct io_units *u)
{
    const int code = u->length_cm == 0.0;
    const double L = code ? 1.0 : u->length_cm, M = code ? 1.0 : u->mass_g, V = code ? 1.0 : u->velocity_cm_s;
    const double T = L / V;
    write_attr(hdr, "UnitLength_In_CGS", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, 1, &L);
    write_attr(hdr, "UnitMass_In_CGS", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, 1, &M);
    write_attr(hdr, "UnitVelocity_In_CGS", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, 1, &V);
    write_attr(hdr, "UnitTime_In_CGS", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, 1, &T);
    write_string_attr(hdr, "Unit_System", units_text(u));
    if (DIM == 2)
        write_string_attr(hdr, "Units_2D", "2D slab, invariant in z: Masses are per unit depth (mass/length), "
                                           "Density is mass/length^3, Coordinates z = 0");
}

/* Set when closing a file failed: HDF5 still holds it and would crash closing it again at exit. */
static int io_broken = 0;

int io_library_broken(void)
{
    return io_broken;
}

/* Bytes a snapshot of n particles takes at most: its datasets and a generous allowance for the header. */
static double snapshot_bytes(long long n)
{
    return (double)n * (3 * 3 * 8 + 5 * 8 + 8 + 4 + 4 + 3 * 8) + 256.0 * 1024.0; /* + WallFlag, WallNormal */
}

/* Rank 0: whether a snapshot of n particles fits the free space of its folder and the
 * process's file-size limit; 0, or 1 with err saying which does not. */
static int io_check_room(const char *tmp, long long n, char *err, size_t errlen)
{
    char dir[4200];
    snprintf(dir, sizeof dir, "%s", tmp);
    char *slash = strrchr(dir, '/');
    if (slash) *slash = '\0';
    else snprintf(dir, sizeof dir, ".");
    const double need = snapshot_bytes(n);
    struct statvfs vfs;
    if (statvfs(dir, &vfs) == 0 && (double)vfs.f_bavail * (double)vfs.f_frsize < need) {
        snprintf(err, errlen, "the disk of '%s' has %.3g bytes free, the snapshot '%s' needs about %.3g: disk full; "
                 "nothing was written", dir, (double)vfs.f_bavail * (double)vfs.f_frsize, tmp, need);
        return 1;
    }
    struct rlimit rl;
    if (getrlimit(RLIMIT_FSIZE, &rl) == 0 && rl.rlim_cur != RLIM_INFINITY && (double)rl.rlim_cur < need) {
        snprintf(err, errlen, "the file-size limit of this process (ulimit -f: %.3g bytes) is below the %.3g bytes "
                 "the snapshot '%s' needs; nothing was written", (double)rl.rlim_cur, need, tmp);
        return 1;
    }
    return 0;
}

int io_write_snapshot(const char *file, MPI_Comm comm, const struct particles *P, double time, double box,
                      const struct io_units *units, char *err, size_t errlen)
{
    int rank;
    MPI_Comm_rank(comm, &rank);
    err[0] = '\0';
    long long n = (long long)P->n_local, ntot = 0, offset = 0;
    MPI_Allreduce(&n, &ntot, 1, MPI_LONG_LONG, MPI_SUM, comm);
    MPI_Exscan(&n, &offset, 1, MPI_LONG_LONG, MPI_SUM, comm);
    if (rank == 0) offset = 0;
    char tmp[4200];
    snprintf(tmp, sizeof tmp, "%s.tmp", file);
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
    if (strlen(tmp) > IO_MAX_PATH) { /* the same on every rank */
        snprintf(err, errlen, "snapshot path '%s' is %zu characters long; at most %d are accepted (the parallel "
                 "HDF5 / MPI-IO layer aborts on longer paths)", tmp, strlen(tmp), IO_MAX_PATH);
        return -1;
    }
    /* a write that fails inside parallel HDF5 can leave the ranks in different collective calls
     * (a hang or a crash at exit): refuse beforehand when the file cannot fit */
    int room = rank == 0 ? io_check_room(tmp, ntot, err, errlen) : 0;
    if (mpi_agree_on_error(comm, room, err, errlen)) return -1;
    hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
    H5Pset_fapl_mpio(fapl, comm, MPI_INFO_NULL);
    hid_t f = H5Fcreate(tmp, H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
    H5Pclose(fapl);
    if (f < 0) {
        snprintf(err, errlen, "cannot create snapshot file '%s'", tmp);
        if (rank == 0) remove(tmp);
        return mpi_agree_on_error(comm, 1, err, errlen);
    }
    hid_t hdr = H5Gcreate2(f, "Header", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    const int npart_file[6] = {(int)ntot, 0, 0, 0, 0, 0};
    const unsigned npart_tot[6] = {(unsigned)(ntot & 0xffffffffu), 0, 0, 0, 0, 0};
    const unsigned npart_high[6] = {(unsigned)(ntot >> 32), 0, 0, 0, 0, 0};
    const double masstab[6] = {0}, zero = 0.0, one = 1.0;
    const int ione = 1, izero = 0, version = MFMSPH_GIZMO_VERSION, dim = DIM;
    write_attr(hdr, "NumPart_ThisFile", H5T_NATIVE_INT, H5T_STD_I32LE, 6, npart_file);
    write_attr(hdr, "NumPart_Total", H5T_NATIVE_UINT, H5T_STD_U32LE, 6, npart_tot);
    write_attr(hdr, "NumPart_Total_HighWord", H5T_NATIVE_UINT, H5T_STD_U32LE, 6, npart_high);
    write_attr(hdr, "MassTable", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, 6, masstab);
    write_attr(hdr, "Time", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, 1, &time);
    write_attr(hdr, "Redshift", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, 1, &zero);
    write_attr(hdr, "BoxSize", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, 1, &box);
    write_attr(hdr, "NumFilesPerSnapshot", H5T_NATIVE_INT, H5T_STD_I32LE, 1, &ione);
    write_attr(hdr, "Omega0", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, 1, &zero);
    write_attr(hdr, "OmegaLambda", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, 1, &zero);
    write_attr(hdr, "HubbleParam", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, 1, &one);
    write_attr(hdr, "Flag_Sfr", H5T_NATIVE_INT, H5T_STD_I32LE, 1, &izero);
    write_attr(hdr, "Flag_Cooling", H5T_NATIVE_INT, H5T_STD_I32LE, 1, &izero);
    write_attr(hdr, "Flag_StellarAge", H5T_NATIVE_INT, H5T_STD_I32LE, 1, &izero);
    write_attr(hdr, "Flag_Metals", H5T_NATIVE_INT, H5T_STD_I32LE, 1, &izero);
    write_attr(hdr, "Flag_Feedback", H5T_NATIVE_INT, H5T_STD_I32LE, 1, &izero);
    write_attr(hdr, "Flag_DoublePrecision", H5T_NATIVE_INT, H5T_STD_I32LE, 1, &ione);
    write_attr(hdr, "GIZMO_version", H5T_NATIVE_INT, H5T_STD_I32LE, 1, &version);
    static const struct io_units unstated = {0.0, 0.0, 0.0, ""};
    write_units(hdr, units ? units : &unstated);
    write_attr(hdr, "Spatial_Dimension", H5T_NATIVE_INT, H5T_STD_I32LE, 1, &dim);
    write_string_attr(hdr, "Compile_Flags", MFMSPH_CONFIG_LINES);
    write_string_attr(hdr, "Code", "mfmsph " MFMSPH_VERSION);
    H5Gclose(hdr);

    hid_t g = H5Gcreate2(f, "PartType0", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    const long long c = n;
    int e = 0;
    e |= write_rows(g, "Coordinates", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, ntot, offset, c, 3, P->pos);
    e |= write_rows(g, "Velocities", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, ntot, offset, c, 3, P->vel);
    e |= write_rows(g, "ParticleIDs", H5T_NATIVE_UINT64, H5T_STD_U64LE, ntot, offset, c, 1, P->id);
    e |= write_rows(g, "Masses", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, ntot, offset, c, 1, P->mass);
    e |= write_rows(g, "CompositionType", H5T_NATIVE_INT, H5T_STD_I32LE, ntot, offset, c, 1, P->phase);
    e |= write_rows(g, "SmoothingLength", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, ntot, offset, c, 1, P->H);
    e |= write_rows(g, "Density", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, ntot, offset, c, 1, P->rho);
    e |= write_rows(g, "Pressure", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, ntot, offset, c, 1, P->pressure);
    e |= write_rows(g, "Acceleration", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, ntot, offset, c, 3, P->acc);
#ifdef BOX_BND_PARTICLES
    e |= write_rows(g, "WallFlag", H5T_NATIVE_INT, H5T_STD_I32LE, ntot, offset, c, 1, P->wall);
    /* the walls' normals of the last force computation (src/walls.h), 0 for the fluid */
    e |= write_rows(g, "WallNormal", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, ntot, offset, c, 3, P->wall_normal);
#endif
    H5Gclose(g);
    if (H5Fclose(f) < 0) {
        e = 1;
        io_broken = H5Iis_valid(f) > 0; /* a failed close (disk full) leaves the file open in HDF5 */
    }
    int any = 0;
    MPI_Allreduce(&e, &any, 1, MPI_INT, MPI_MAX, comm);
    if (any) {
        snprintf(err, errlen, "writing snapshot '%s' failed (disk full?); it was removed, '%s' is left as it was", tmp,
                 file);
        if (rank == 0) remove(tmp);
        return -1;
    }
    int status = 0;
    if (rank == 0 && rename(tmp, file) != 0) {
        snprintf(err, errlen, "cannot rename '%s' to '%s'", tmp, file);
        status = 1;
    }
    return mpi_agree_on_error(comm, status, err, errlen);
}
