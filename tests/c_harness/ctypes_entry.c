/* The shared library for ctypes holds the whole static library; this file only gives it a source. */
#include "flapsym/doman2009.h"

int flapsym_ctypes_real_size(void);

int flapsym_ctypes_real_size(void)
{
    return (int)sizeof(flapsym_real);
}
