/* The RoboFly-class vehicle's commands (flapsym/robofly.h, the folded library flapsym_robofly). A command
 * is one row of pil_commands: its name on the wire, how many floats it reads and writes, and a function
 * adapting the call to (in, out); state a call keeps (a controller's struct) is a static here. */
#include "flapsym/robofly.h"
#include "processor_in_loop.h"

const char pil_vehicle[] = "robofly";

static int average_wrench(const flapsym_real *in, flapsym_real *out)
{
    return flapsym_robofly_average_wrench(in, out);
}

static int average_wrench_jacobian(const flapsym_real *in, flapsym_real *out)
{
    return flapsym_robofly_average_wrench_jacobian(in, out);
}

/* in: u[4], t */
static int instantaneous_wrench(const flapsym_real *in, flapsym_real *out)
{
    return flapsym_robofly_instantaneous_wrench(in, in[4], out);
}

/* in: omega, delta, t; out: phi, phidot */
static int stroke(const flapsym_real *in, flapsym_real *out)
{
    return flapsym_robofly_stroke(in[0], in[1], in[2], &out[0], &out[1]);
}

const pil_command pil_commands[] = {
    {"average_wrench", 4, 6, average_wrench},
    {"average_wrench_jacobian", 4, 24, average_wrench_jacobian},
    {"instantaneous_wrench", 5, 6, instantaneous_wrench},
    {"stroke", 3, 2, stroke},
};
const int pil_command_count = (int)(sizeof pil_commands / sizeof pil_commands[0]);
