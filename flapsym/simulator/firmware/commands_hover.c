/* A vehicle's hover controller as the firmware's commands (flapsym/<vehicle>_hover.h, the folded library
 * flapsym_<vehicle>): the build names the vehicle (PIL_HOVER_HEADER, PIL_HOVER_PREFIX), so one table
 * serves every vehicle. The controller's memory is a static here: the firmware's one controller. */
#include PIL_HOVER_HEADER
#include "processor_in_loop.h"

#define PIL_CAT(a, b) a##b
#define PIL_XCAT(a, b) PIL_CAT(a, b)
#define PIL_HOVER(name) PIL_XCAT(PIL_HOVER_PREFIX, name)
/* the number of wing inputs: the controller's u */
#define PIL_INPUTS ((int)(sizeof(((PIL_HOVER_PREFIX *)0)->u) / sizeof(flapsym_real)))
/* the number of wings with wingbeat starts of their own */
#define PIL_WINGS ((int)(sizeof(((PIL_HOVER_PREFIX *)0)->origin) / sizeof(flapsym_real)))

const char pil_vehicle[] = PIL_VEHICLE_NAME;

static PIL_HOVER_PREFIX controller;

static int hover_init(const flapsym_real *in, flapsym_real *out)
{
    (void)in;
    (void)out;
    return PIL_HOVER(_init)(&controller);
}

/* in: t, x[13] */
static int hover_sample(const flapsym_real *in, flapsym_real *out)
{
    (void)out;
    return PIL_HOVER(_sample)(&controller, in[0], &in[1]);
}

/* out: the next wingbeat start */
static int hover_next_start(const flapsym_real *in, flapsym_real *out)
{
    (void)in;
    return PIL_HOVER(_next_start)(&controller, &out[0]);
}

/* out: each wing's current wingbeat start */
static int hover_origins(const flapsym_real *in, flapsym_real *out)
{
    (void)in;
    return PIL_HOVER(_origins)(&controller, out);
}

/* in: t; out: u */
static int hover_update(const flapsym_real *in, flapsym_real *out)
{
    return PIL_HOVER(_update)(&controller, in[0], out);
}

const pil_command pil_commands[] = {
    {"hover_init", 0, 0, hover_init},
    {"hover_sample", 14, 0, hover_sample},
    {"hover_next_start", 0, 1, hover_next_start},
    {"hover_origins", 0, PIL_WINGS, hover_origins},
    {"hover_update", 1, PIL_INPUTS, hover_update},
};
const int pil_command_count = (int)(sizeof pil_commands / sizeof pil_commands[0]);
