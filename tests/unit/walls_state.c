/* Wall particles (BOX_BND_PARTICLES): the wall state Adami et al. (2012) eqs. (22)-(23) extrapolate
 * from the fluid, and (SPH) the fluid-wall pair force.
 *   - A fluid in hydrostatic balance at constant rho, grad p = rho g, p(x) = p_top + rho g.(x - x_top),
 *     gives a wall the same linear profile at the wall's own position, whatever the kernel weights:
 *     the head term carries each fluid particle's pressure to the wall exactly.
 *   - A fluid moving uniformly at u_f past a wall moving at u_w gives the wall the predicted
 *     velocity 2 u_w - u_f (no-slip: the mean of the two is the wall's).
 *   - Both hold with the wall as first or second particle of a pair (both branches of the loop).
 *   - SPH: a fluid-wall pair's accelerations conserve momentum, m_f a_f + m_w a_w = 0, and swapping
 *     the pair's order changes nothing.
 *   - MFM: a fluid-wall face solves its Riemann problem along the wall's normal: a stream along a
 *     wall (normal +y) at uniform pressure p meets p* = p on a diagonal face, F = -p A exactly (no
 *     drag from the stream); moving towards the wall, the reflection's p* - p acts along y only
 *     (F_x still -p A_x); m_f a_f + m_w a_w = 0, and swapping the pair's order changes nothing.
 *   - The wall normal -grad c / |grad c| of the walls' kernel sum c: +y on a flat wall of a square
 *     lattice (its rows are symmetric about the particle), (1, 1)/sqrt 2 at the corner of a quarter
 *     plane (x and y swap), both to round-off; 0 for a wall particle without wall neighbours. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "check.h"
#include "hydro/hydro.h"
#include "walls.h"

#define NPART 4

static struct run_params rp;

/* Particle 0 a wall, 1..3 fluid around it, all within the wall's support. */
static void setup(struct particles *P, const double g[3], double rho, double p_top, double y_top)
{
    particles_init(P, sizeof(struct hydro_part), 0);
    particles_reserve(P, NPART);
    P->n_local = NPART;
    const double x[NPART][3] = {{0.5, 0.1, 0.0}, {0.47, 0.16, 0.0}, {0.55, 0.18, DIM == 3 ? 0.02 : 0.0},
                                {0.52, 0.13, DIM == 3 ? -0.03 : 0.0}};
    for (int i = 0; i < NPART; i++) {
        for (int k = 0; k < 3; k++) {
            P->pos[i][k] = x[i][k];
            P->vel[i][k] = P->vel_pred[i][k] = 0.0;
        }
        P->wall[i] = i == 0;
        P->mass[i] = 1e-3;
        P->H[i] = 0.12;
        P->phase[i] = 0;
        P->rho[i] = rho;
        double head = 0.0;
        const double top[3] = {0.0, y_top, 0.0}; /* the reference point of p_top */
        for (int k = 0; k < DIM; k++) head += g[k] * (x[i][k] - top[k]);
        P->pressure[i] = p_top + rho * head;
        struct hydro_part *hp = (struct hydro_part *)P->hydro + i;
        hp->V = P->mass[i] / P->rho[i];
        hp->m_inv = 1.0 / P->mass[i];
    }
}

static void geom(const struct particles *P, size_t i, size_t j, struct pair_geom *g)
{
    double dx[3];
    for (int k = 0; k < 3; k++) dx[k] = P->pos[i][k] - P->pos[j][k];
    pair_geom_make(P, i, j, dx, dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2], g);
}

/* The wall state from pairs (0, 1), (2, 0), (0, 3): the wall first, second, first. */
static void wall_state(struct walls *Wl, struct particles *P, const double g[3])
{
    walls_init_extrapolation(Wl, P, g);
    const size_t pairs[3][2] = {{0, 1}, {2, 0}, {0, 3}};
    for (int n = 0; n < 3; n++) {
        struct pair_geom pg;
        geom(P, pairs[n][0], pairs[n][1], &pg);
        walls_extrapolation_pair(Wl, P, pairs[n][0], pairs[n][1], &pg, 1, hydro_wall_noslip_fraction);
    }
    for (size_t i = 0; i < P->n_local; i++) walls_end_extrapolation(Wl, P, &rp, i);
}

/* The normal of the wall particle at the origin of a square lattice of spacing 1/16 (exact in binary),
 * sites (i, j) for |i|, |j| <= 3 that `keep` selects, all of them walls, pairs within H = 0.15. */
static void lattice_normal(struct walls *Wl, int (*keep)(int, int), double n[3])
{
    struct particles P;
    particles_init(&P, sizeof(struct hydro_part), 0);
    particles_reserve(&P, 49);
    size_t m = 0, origin = 0;
    for (int i = -3; i <= 3; i++)
        for (int j = -3; j <= 3; j++) {
            if (!keep(i, j)) continue;
            if (i == 0 && j == 0) origin = m;
            P.pos[m][0] = 0.5 + i / 16.0, P.pos[m][1] = 0.5 + j / 16.0, P.pos[m][2] = 0.0;
            P.wall[m] = 1, P.H[m] = 0.15, P.mass[m] = 1e-3, P.phase[m] = 0, P.rho[m] = 1.0, P.wsum[m] = 0.0;
            m++;
        }
    P.n_local = m;
    const double none[3] = {0.0, 0.0, 0.0};
    walls_init_extrapolation(Wl, &P, none);
    for (size_t a = 0; a < m; a++)
        for (size_t b = a + 1; b < m; b++) {
            struct pair_geom pg;
            geom(&P, a, b, &pg);
            if (pg.r < 0.15) walls_extrapolation_pair(Wl, &P, a, b, &pg, 1, hydro_wall_noslip_fraction);
        }
    for (size_t a = 0; a < m; a++) walls_end_extrapolation(Wl, &P, &rp, a);
    for (int k = 0; k < 3; k++) n[k] = P.wall_normal[origin][k];
    particles_free(&P);
}

static int half_plane(int i, int j)
{
    (void)i;
    return j <= 0;
}

static int quarter_plane(int i, int j) { return i <= 0 && j <= 0; }

int main(void)
{
    rp.nphases = 1;
    rp.nu[0] = 0.05;
    rp.BackgroundPressure = 100.0;
    rp.eos[0] = eos_phase_make(1.0, 10.0, 1.0, 100.0);
    const double g[3] = {0.3, -9.8, 0.0}, rho = 1.0, p_top = 100.0, y_top = 0.3;
    struct particles P;
    struct walls Wl = {0};
    setup(&P, g, rho, p_top, y_top);
    wall_state(&Wl, &P, g);
    const double p_exact = p_top + rho * (g[0] * P.pos[0][0] + g[1] * (P.pos[0][1] - y_top));
    check_small("wall pressure against the hydrostatic line (relative)", (P.pressure[0] - p_exact) / p_exact, 1e-14);
    check_small("wall density is the EOS's at that pressure (relative)",
                P.rho[0] / eos_density_from_pressure(&rp.eos[0], p_exact) - 1.0, 1e-14);

    /* a uniform flow past a moving wall, no gravity: p_w is the fluid's, u_pred = 2 u_w - u_f
     * (no-slip), or the fluid's own u_f (BOX_BND_FREE_SLIP) */
    const double none[3] = {0.0, 0.0, 0.0}, uf[3] = {0.7, -0.2, DIM == 3 ? 0.1 : 0.0}, uw[3] = {-0.4, 0.0, 0.0};
    setup(&P, none, rho, p_top, y_top);
    for (int i = 0; i < NPART; i++)
        for (int k = 0; k < 3; k++) P.vel[i][k] = P.vel_pred[i][k] = i ? uf[k] : uw[k];
    wall_state(&Wl, &P, none);
    double dv = 0.0;
#ifdef BOX_BND_FREE_SLIP
    for (int k = 0; k < DIM; k++) dv = fmax(dv, fabs(P.vel_pred[0][k] - uf[k]));
    check_small("wall velocity u_f (free slip)", dv, 1e-15);
#else
    for (int k = 0; k < DIM; k++) dv = fmax(dv, fabs(P.vel_pred[0][k] - (2.0 * uw[k] - uf[k])));
    check_small("wall velocity 2 u_w - u_f (no-slip)", dv, 1e-15);
#endif
    check_small("wall pressure of a uniform fluid (relative)", P.pressure[0] / p_top - 1.0, 1e-15);
    check_true("the wall keeps its own velocity", P.vel[0][0] == uw[0] && P.vel[0][1] == uw[1]);

#ifdef HYDRO_SPH
    /* the fluid-wall pair force: momentum and order */
    setup(&P, g, rho, p_top, y_top);
    for (int i = 0; i < NPART; i++)
        for (int k = 0; k < 3; k++) P.vel[i][k] = P.vel_pred[i][k] = i ? uf[k] : uw[k];
    wall_state(&Wl, &P, g);
    struct pair_geom pg;
    double a[2][2][3];
    for (int order = 0; order < 2; order++) {
        const size_t i = order ? 1 : 0, j = order ? 0 : 1;
        for (int k = 0; k < 3; k++) P.acc[0][k] = P.acc[1][k] = 0.0;
        geom(&P, i, j, &pg);
        hydro_wall_force_pair(&P, &rp, i, j, &pg, 1);
        for (int k = 0; k < 3; k++) a[order][0][k] = P.acc[0][k], a[order][1][k] = P.acc[1][k];
    }
    double mom = 0.0, scale = 0.0, swap = 0.0;
    for (int k = 0; k < DIM; k++) {
        mom = fmax(mom, fabs(P.mass[0] * a[0][0][k] + P.mass[1] * a[0][1][k]));
        scale = fmax(scale, fabs(P.mass[1] * a[0][1][k]));
        swap = fmax(swap, fabs(a[0][0][k] - a[1][0][k]) + fabs(a[0][1][k] - a[1][1][k]));
    }
    check_true("the fluid-wall force is not zero", scale > 0.0);
    check_small("m_f a_f + m_w a_w (relative)", mom / scale, 1e-15);
    check_small("swapping fluid and wall changes nothing (relative)", swap / (scale / P.mass[1]), 1e-15);
#endif
#ifdef HYDRO_MESHLESS_FINITE_MASS
    {
        /* the MFM wall face: fluid 1 streams along the wall (its normal +y) at uniform pressure, no gradients */
        const double us[3] = {0.7, 0.0, 0.0};
        setup(&P, none, rho, p_top, y_top);
        rp.nu[0] = 0.0; /* the pressure alone (the viscous face sees the wall's no-slip) */
        mfm_face_tables(&rp);
        for (int i = 0; i < NPART; i++) {
            struct hydro_part *hp = (struct hydro_part *)P.hydro + i;
            memset(hp, 0, sizeof *hp);
            hp->V = P.mass[i] / P.rho[i];
            hp->m_inv = 1.0 / P.mass[i];
            for (int k = 0; k < DIM; k++) hp->B[k * DIM - k * (k - 1) / 2] = 1.0; /* the diagonal of the packed B */
            hp->Z = P.rho[i] * 10.0;
            hp->alpha_p = 1.0;
            for (int k = 0; k < DIM; k++) hp->alpha_v[k] = 1.0;
            for (int k = 0; k < 3; k++) P.vel[i][k] = P.vel_pred[i][k] = i ? us[k] : 0.0;
        }
        P.wall_normal[0][1] = 1.0;
        double a[2][2][3], A[DIM];
        struct pair_geom pg;
        for (int order = 0; order < 2; order++) {
            const size_t i = order ? 1 : 0, j = order ? 0 : 1;
            for (int k = 0; k < 3; k++) P.acc[0][k] = P.acc[1][k] = 0.0;
            geom(&P, i, j, &pg);
            hydro_wall_force_pair(&P, &rp, i, j, &pg, 1);
            for (int k = 0; k < 3; k++) a[order][0][k] = P.acc[0][k], a[order][1][k] = P.acc[1][k];
        }
        geom(&P, 1, 0, &pg);
        mfm_face_area(&P, 1, 0, &pg, A);
        double mom = 0.0, swap = 0.0;
        for (int k = 0; k < DIM; k++) {
            mom = fmax(mom, fabs(P.mass[0] * a[0][0][k] + P.mass[1] * a[0][1][k]));
            swap = fmax(swap, fabs(a[0][0][k] - a[1][0][k]) + fabs(a[0][1][k] - a[1][1][k]));
        }
        const double Fx = P.mass[1] * a[0][1][0], Fy = P.mass[1] * a[0][1][1];
        check_true("MFM wall face: the pair is diagonal (A has an x part)", fabs(A[0]) > 0.1 * fabs(A[1]));
        check_small("MFM wall face: stream along it, F_x against -p A_x (relative)", Fx / (-p_top * A[0]) - 1.0,
                    1e-14);
        check_small("MFM wall face: stream along it, F_y against -p A_y (relative)", Fy / (-p_top * A[1]) - 1.0,
                    1e-14);
        check_small("MFM wall face: m_f a_f + m_w a_w (relative)", mom / fabs(Fy), 1e-15);
        check_small("MFM wall face: swapping fluid and wall (relative)", swap / fabs(a[0][1][1]), 1e-15);
        /* towards the wall at 0.3 (Mach 0.03): p* = p + Z 0.3 to first order, along y only */
        P.vel[1][1] = P.vel_pred[1][1] = -0.3;
        for (int k = 0; k < 3; k++) P.acc[1][k] = 0.0;
        geom(&P, 1, 0, &pg);
        hydro_wall_force_pair(&P, &rp, 1, 0, &pg, 0);
        check_small("MFM wall face: impact, F_x against -p A_x (relative)",
                    P.mass[1] * P.acc[1][0] / (-p_top * A[0]) - 1.0, 1e-14);
        const double jump = P.mass[1] * P.acc[1][1] / (-A[1]) - p_top; /* (p* - p) (A.e) e_y / (-A_y) */
        check_small("MFM wall face: impact, p* - p against Z u (relative)", jump / (10.0 * 0.3) - 1.0, 0.05);
        rp.nu[0] = 0.05;
    }
#endif
    /* the wall normals */
    double n[3];
    lattice_normal(&Wl, half_plane, n);
    check_small("flat wall: the normal against +y", fabs(n[0]) + fabs(n[1] - 1.0) + fabs(n[2]), 1e-15);
    lattice_normal(&Wl, quarter_plane, n);
    check_small("corner: the normal against (1, 1)/sqrt 2",
                fabs(n[0] - sqrt(0.5)) + fabs(n[1] - sqrt(0.5)) + fabs(n[2]), 1e-15);
    setup(&P, none, rho, p_top, y_top);
    wall_state(&Wl, &P, none);
    check_true("a wall without wall neighbours has no normal",
               P.wall_normal[0][0] == 0.0 && P.wall_normal[0][1] == 0.0 && P.wall_normal[0][2] == 0.0);
    walls_free(&Wl);
    particles_free(&P);
    return check_status();
}
