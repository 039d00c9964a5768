/* Calls every flapsym_doman2009 function at the points of probe_points.h (written by the test) and
 * prints each status and the exact bits of each output, so that a Cortex-M4 run under QEMU can be
 * compared with the host. Lines: <function> <point> <status> <hex bits of each output, when OK>. */
#include <stdio.h>
#include <string.h>

#include "flapsym/doman2009.h"
#include "probe_points.h"

/* shared with probe_schenato2003.c, which prints every flapsym_schenato2003 function the same way */
void print_bits(const char *name, int k, int status, const flapsym_real *v, int n);
void probe_schenato2003(void);

void print_bits(const char *name, int k, int status, const flapsym_real *v, int n)
{
    int i;
    printf("%s %d %d", name, k, status);
    for (i = 0; status == FLAPSYM_OK && i < n; ++i) {
#ifdef FLAPSYM_SINGLE_PRECISION
        unsigned long bits = 0;
        memcpy(&bits, &v[i], sizeof v[i]);
        printf(" %08lx", bits);
#else
        unsigned long long bits = 0;
        memcpy(&bits, &v[i], sizeof v[i]);
        printf(" %016llx", bits);
#endif
    }
    printf("\n");
}

int main(void)
{
    int k;
    for (k = 0; k < PROBE_N; ++k) {
        flapsym_doman2009_params q = probe_p[k];
        flapsym_real fields[12];
        flapsym_real angle[2];
        flapsym_real w[6];
        flapsym_real jac[24];
        flapsym_real trim[5];
        flapsym_real E[25];
        flapsym_real E_inv[25];
        int status = flapsym_doman2009_params_from_geometry(&probe_geometry[k], &q);
        fields[0] = q.k_L;
        fields[1] = q.k_D;
        fields[2] = q.x_cp;
        fields[3] = q.y_cp;
        fields[4] = q.alpha;
        fields[5] = q.w;
        fields[6] = q.dx_R;
        fields[7] = q.dz_R;
        fields[8] = q.dx_L;
        fields[9] = q.dz_L;
        fields[10] = q.A;
        fields[11] = q.eta;
        print_bits("params_from_geometry", k, status, fields, 12);
        status = flapsym_doman2009_stroke(&probe_p[k], probe_u[k][0], probe_u[k][1], probe_t[k], &angle[0], &angle[1]);
        print_bits("stroke", k, status, angle, 2);
        status = flapsym_doman2009_instantaneous_wrench(&probe_p[k], probe_u[k], probe_t[k], w);
        print_bits("instantaneous_wrench", k, status, w, 6);
        status = flapsym_doman2009_average_wrench(&probe_p[k], probe_u[k], w);
        print_bits("average_wrench", k, status, w, 6);
        status = flapsym_doman2009_average_wrench_jacobian(&probe_p[k], probe_u[k], jac);
        print_bits("average_wrench_jacobian", k, status, jac, 24);
        status = flapsym_doman2009_hover_trim(&probe_p[k], probe_m[k], probe_g[k], &trim[0], &trim[1]);
        print_bits("hover_trim", k, status, trim, 5);
        status = flapsym_doman2009_allocation(&probe_p[k], probe_omega_0[k], E, E_inv);
        print_bits("allocation", k, status, E, 25);
        print_bits("allocation_inverse", k, status, E_inv, 25);
    }
    probe_schenato2003();
    printf("done %d\n", PROBE_N);
    return 0;
}
