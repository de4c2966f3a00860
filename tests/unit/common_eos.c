/* Tait EOS: p(rho(p)) round trip over a wide pressure range for the paper's phase
 * constants, c^2 = dp/drho against a finite difference, and the fast integer-gamma
 * power against pow(). */
#include <math.h>
#include "check.h"
#include "eos.h"

int main(void)
{
    /* the oscillating drop's liquid and gas, and a non-integer gamma */
    const struct eos_phase ph[3] = {eos_phase_make(1.0, 30.0, 7.0, 100.0), eos_phase_make(0.001, 359.0, 1.0, 100.0),
                                    eos_phase_make(1233.0, 150.0, 7.3, 275e3)};
    const char *names[3] = {"liquid gamma 7", "gas gamma 1", "gamma 7.3"};
    char name[96];
    for (int k = 0; k < 3; k++) {
        const struct eos_phase *e = &ph[k];
        double worst = 0.0, worst_c = 0.0;
        for (double s = 0.5; s <= 2.0; s += 0.01) { /* rho from rho0/2 to 2 rho0 */
            const double rho = s * e->rho0;
            const double p = eos_pressure_from_density(e, rho);
            worst = fmax(worst, fabs(eos_density_from_pressure(e, p) / rho - 1.0));
            const double d = 1e-6 * rho;
            const double c2 = (eos_pressure_from_density(e, rho + d) - eos_pressure_from_density(e, rho - d)) / (2 * d);
            const double c = eos_soundspeed_from_density(e, rho);
            worst_c = fmax(worst_c, fabs(c * c / c2 - 1.0));
        }
        snprintf(name, sizeof name, "%s: rho(p(rho))/rho - 1", names[k]);
        check_small(name, worst, 1e-13);
        snprintf(name, sizeof name, "%s: c^2 against dp/drho", names[k]);
        check_small(name, worst_c, 1e-7);
        snprintf(name, sizeof name, "%s: p(rho0) - p0", names[k]);
        check_small(name, eos_pressure_from_density(e, e->rho0) - e->p0, 1e-12 * e->p0);
        snprintf(name, sizeof name, "%s: c(rho0) - a", names[k]);
        check_small(name, eos_soundspeed_from_density(e, e->rho0) - e->a, 1e-12 * e->a);
    }
    check_true("density below the tension limit is NaN", isnan(eos_density_from_pressure(&ph[0], 100.0 - 2.0 * ph[0].B)));
    check_small("integer power against pow", eos_pow_gamma(&ph[0], 1.37) / pow(1.37, 7.0) - 1.0, 1e-15);
    check_small("impedance matching: B_liquid / B_gas - 1", ph[0].B / ph[1].B - 1.0, 3e-3);
    return check_status();
}
