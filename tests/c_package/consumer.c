/* A firmware's use of flapsym, built against an installed package (CMakeLists.txt) or from the plain
 * source list alone (firmware.mk): the general library and the RoboFly-class folded library at that
 * vehicle's hover, a refused input, the hover controller's start and the status strings. */
#include <stdio.h>
#include <string.h>

#include "flapsym/doman2009.h"
#include "flapsym/robofly.h"
#include "flapsym/robofly_hover.h"

#ifdef FLAPSYM_SINGLE_PRECISION
#define CONSUMER_CODE_SINGLE 1
#else
#define CONSUMER_CODE_SINGLE 0
#endif

/* the folded parameter record holds the general struct's fields in their order */
typedef char params_match[sizeof(flapsym_doman2009_params) == sizeof flapsym_robofly_params_from_geometry_p ? 1 : -1];

int main(void)
{
    flapsym_doman2009_params p;
    flapsym_real general[6], folded[6], refused[6] = {0};
    flapsym_real bad[4];
    flapsym_robofly_hover controller;
    const flapsym_real *u = flapsym_robofly_hover_trim_u;
    int s_general, s_folded, s_bad, s_hover;

    memcpy(&p, flapsym_robofly_params_from_geometry_p, sizeof p);
    memcpy(bad, u, sizeof bad);
    bad[1] = bad[0]; /* |delta| >= omega/2: outside its domain */
    s_general = flapsym_doman2009_average_wrench(&p, u, general);
    s_folded = flapsym_robofly_average_wrench(u, folded);
    s_bad = flapsym_robofly_average_wrench(bad, refused);
    s_hover = flapsym_robofly_hover_init(&controller);

    printf("real %u bytes, code single %d, package single %d\n", (unsigned)sizeof(flapsym_real),
           CONSUMER_CODE_SINGLE, CONSUMER_PACKAGE_SINGLE);
    printf("general %d %s\n", s_general, flapsym_status_string(s_general));
    printf("folded %d %s\n", s_folded, flapsym_status_string(s_folded));
    printf("refused %d %s\n", s_bad, flapsym_status_string(s_bad));
    printf("hover %d %s\n", s_hover, flapsym_status_string(s_hover));
    printf("unknown %s\n", flapsym_status_string(99));
    printf("lift general %.17g folded %.17g\n", (double)general[0], (double)folded[0]);
    printf("untouched %d\n", refused[0] == (flapsym_real)0 ? 1 : 0);
    return (s_general == FLAPSYM_OK && s_folded == FLAPSYM_OK && s_bad == FLAPSYM_ERR_DOMAIN) ? 0 : 1;
}
