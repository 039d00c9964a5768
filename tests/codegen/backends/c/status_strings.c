/* Prints flapsym_status_string of each status code given on the command line, one line each:
 * "<code>\t<string>". Exits 1 if a string is NULL or a second call gives another pointer (the strings
 * are literals: one per code, the same for every call). */
#include <stdio.h>
#include <stdlib.h>

#include "flapsym/real.h"
#include "flapsym/status.h"

int main(int argc, char **argv)
{
    int i;
    for (i = 1; i < argc; ++i) {
        int code = atoi(argv[i]);
        const char *text = flapsym_status_string(code);
        if (text == NULL || flapsym_status_string(code) != text) {
            printf("status %d: NULL or not one constant string\n", code);
            return 1;
        }
        printf("%d\t%s\n", code, text);
    }
    printf("sizeof(flapsym_real) %u\n", (unsigned)sizeof(flapsym_real));
    return 0;
}
