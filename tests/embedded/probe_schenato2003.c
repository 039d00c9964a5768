/* The schenato2003 part of the probe: every flapsym_schenato2003 function at the points of
 * probe_points_schenato2003.h, printed as probe.c prints doman2009's (function names prefixed). */
#include <stdio.h>

#include "flapsym/schenato2003.h"
#include "probe_points_schenato2003.h"

void print_bits(const char *name, int k, int status, const flapsym_real *v, int n);
void probe_schenato2003(void);

void probe_schenato2003(void)
{
    int k;
    for (k = 0; k < SCHENATO_N; ++k) {
        flapsym_real angle[2];
        flapsym_real w[6];
        flapsym_real jac[36];
        flapsym_real B[30];
        flapsym_real B_pinv[30];
        int status = flapsym_schenato2003_stroke(&schenato_p[k], schenato_u[k][0], schenato_u[k][1],
                                                 schenato_u[k][2], schenato_t[k], &angle[0], &angle[1]);
        print_bits("schenato2003_stroke", k, status, angle, 2);
        status = flapsym_schenato2003_instantaneous_wrench(&schenato_p[k], schenato_u[k], schenato_t[k], w);
        print_bits("schenato2003_instantaneous_wrench", k, status, w, 6);
        status = flapsym_schenato2003_average_wrench(&schenato_p[k], schenato_u[k], w);
        print_bits("schenato2003_average_wrench", k, status, w, 6);
        status = flapsym_schenato2003_average_wrench_jacobian(&schenato_p[k], schenato_u[k], jac);
        print_bits("schenato2003_average_wrench_jacobian", k, status, jac, 36);
        status = flapsym_schenato2003_input_map(&schenato_p[k], B, B_pinv);
        print_bits("schenato2003_input_map", k, status, B, 30);
        print_bits("schenato2003_input_map_pinv", k, status, B_pinv, 30);
    }
}
