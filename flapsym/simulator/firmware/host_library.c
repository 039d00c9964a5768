/* The command table of commands_hover.c as a host shared library (simulator/host_controller.py calls
 * it through ctypes): the firmware's controller without the firmware's request loop, timer or stack
 * paint, in either precision. */
#include "processor_in_loop.h"

int pil_host_count(void)
{
    return pil_command_count;
}

const char *pil_host_name(int i)
{
    return (i >= 0 && i < pil_command_count) ? pil_commands[i].name : (const char *)0;
}

int pil_host_outputs(int i)
{
    return (i >= 0 && i < pil_command_count) ? pil_commands[i].outputs : -1;
}

int pil_host_real_bytes(void)
{
    return (int)sizeof(flapsym_real);
}

/* the command's status; -1000 for an index outside the table (no flapsym status is that) */
int pil_host_call(int i, const flapsym_real *in, flapsym_real *out)
{
    return (i >= 0 && i < pil_command_count) ? pil_commands[i].call(in, out) : -1000;
}
