/* The processor-in-the-loop firmware's command table: each vehicle's commands file (commands_<vehicle>.c)
 * lists the calls the host may make, with their argument counts, and the loop in processor_in_loop.c
 * reads a request, runs the call under the timer and writes the reply. */
#ifndef FLAPSYM_PROCESSOR_IN_LOOP_H
#define FLAPSYM_PROCESSOR_IN_LOOP_H

#include "flapsym/real.h"

/* the most floats a request or a reply carries (a 13-state sample and its time fit with room) */
#define PIL_MAX_VALUES 48

/* One call: reads `inputs` floats of in, writes up to `outputs` floats of out, returns a flapsym status.
 * The loop fills out with PIL_UNTOUCHED first, so the host sees which outputs a call left alone. */
typedef int (*pil_call)(const flapsym_real *in, flapsym_real *out);

typedef struct {
    const char *name;
    int inputs;
    int outputs;
    pil_call call;
} pil_command;

/* the vehicle's commands and how many (defined in commands_<vehicle>.c) */
extern const char pil_vehicle[];
extern const pil_command pil_commands[];
extern const int pil_command_count;

#endif
