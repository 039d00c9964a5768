/* How a flight controller uses flapsym's doman2009 model: the lumped model from the wing geometry, the
 * hover trim, the allocation of a wrench command to the wing inputs, and a check of the averaged wrench
 * those inputs produce. Every call returns a status; nothing is written on failure. */
#include <stdio.h>

#include "flapsym/doman2009.h"

/* The RoboFly-class vehicle of flapsym/vehicles/robofly.toml: 15 mm wings, 60 mg. */
static const flapsym_doman2009_geometry GEOMETRY = {
    FLAPSYM_REAL(0.015),                 /* R: wing length [m] */
    FLAPSYM_REAL(0.0075),                /* b: span station of the maximum chord [m] */
    FLAPSYM_REAL(0.0073333333333333333), /* c: maximum chord [m] */
    FLAPSYM_REAL(0.78539816339744831),   /* alpha: angle of attack, 45 deg [rad] */
    FLAPSYM_REAL(1.225),                 /* rho: air density [kg/m^3] */
    FLAPSYM_REAL(0.003),                 /* w: distance between the wing roots [m] */
    FLAPSYM_REAL(0.0),                   /* dx_R, dz_R: right root hinge offset [m] */
    FLAPSYM_REAL(0.0),
    FLAPSYM_REAL(0.0),                   /* dx_L, dz_L: left root hinge offset [m] */
    FLAPSYM_REAL(0.0),
    FLAPSYM_REAL(1.0),                   /* A: stroke amplitude [rad] */
    FLAPSYM_REAL(0.0),                   /* eta: stroke bias [rad] */
};

static int report(const char *what, int status)
{
    if (status != FLAPSYM_OK) {
        printf("%s failed with status %d\n", what, status);
    }
    return status;
}

int main(void)
{
    const flapsym_real mass = FLAPSYM_REAL(6.0e-5);
    const flapsym_real gravity = FLAPSYM_REAL(9.80665);
    /* wrench command {X, Z, L, M, N} relative to hover: 1 % more lift and a small rolling moment */
    const flapsym_real command[5] = {FLAPSYM_REAL(0.01) * mass * gravity, FLAPSYM_REAL(0.0),
                                     FLAPSYM_REAL(1.0e-8), FLAPSYM_REAL(0.0), FLAPSYM_REAL(0.0)};
    flapsym_doman2009_params p;
    flapsym_real omega_0;
    flapsym_real E[25], E_inv[25], du[5], u[4], wrench[6];
    int i, j;

    if (report("params_from_geometry", flapsym_doman2009_params_from_geometry(&GEOMETRY, &p)) ||
        report("hover_trim", flapsym_doman2009_hover_trim(&p, mass, gravity, &omega_0, u)) ||
        report("allocation", flapsym_doman2009_allocation(&p, omega_0, E, E_inv))) {
        return 1;
    }
    /* du = E^-1 command: {d omega_L, d delta_L, d omega_R, d delta_R, d zeta} */
    for (i = 0; i < 5; ++i) {
        du[i] = FLAPSYM_REAL(0.0);
        for (j = 0; j < 5; ++j) {
            du[i] += E_inv[5 * i + j] * command[j];
        }
    }
    u[0] = omega_0 + du[0];
    u[1] = du[1];
    u[2] = omega_0 + du[2];
    u[3] = du[3];
    if (report("average_wrench", flapsym_doman2009_average_wrench(&p, u, wrench))) {
        return 1;
    }
    printf("hover frequency %.2f rad/s (%.1f Hz)\n", (double)omega_0, (double)omega_0 / 6.283185307179586);
    printf("inputs omega_L %.3f delta_L %.4f omega_R %.3f delta_R %.4f rad/s, bob-weight %.3g m\n",
           (double)u[0], (double)u[1], (double)u[2], (double)u[3], (double)du[4]);
    printf("averaged X %.4g N (weight %.4g N), L %.3g N m\n", (double)wrench[0],
           (double)(mass * gravity), (double)wrench[3]);
    return 0;
}
