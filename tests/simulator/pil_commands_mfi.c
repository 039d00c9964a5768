/* The MFI-class vehicle's commands (flapsym/mfi.h, the folded library flapsym_mfi); see commands_robofly.c. */
#include "flapsym/mfi.h"
#include "processor_in_loop.h"

const char pil_vehicle[] = "mfi";

static int average_wrench(const flapsym_real *in, flapsym_real *out)
{
    return flapsym_mfi_average_wrench(in, out);
}

static int average_wrench_jacobian(const flapsym_real *in, flapsym_real *out)
{
    return flapsym_mfi_average_wrench_jacobian(in, out);
}

/* in: u[6], t */
static int instantaneous_wrench(const flapsym_real *in, flapsym_real *out)
{
    return flapsym_mfi_instantaneous_wrench(in, in[6], out);
}

/* in: rho, kappa, gamma, t; out: phi, phidot */
static int stroke(const flapsym_real *in, flapsym_real *out)
{
    return flapsym_mfi_stroke(in[0], in[1], in[2], in[3], &out[0], &out[1]);
}

const pil_command pil_commands[] = {
    {"average_wrench", 6, 6, average_wrench},
    {"average_wrench_jacobian", 6, 36, average_wrench_jacobian},
    {"instantaneous_wrench", 7, 6, instantaneous_wrench},
    {"stroke", 4, 2, stroke},
};
const int pil_command_count = (int)(sizeof pil_commands / sizeof pil_commands[0]);
