/* sfjm_plant_me_fmi2.c: the whole FMU sfjm_plant_me_fmi2 as one translation unit.
 * Everything but the fmi* functions has hidden visibility (GCC/Clang), so two sfjm FMUs
 * loaded into one process cannot interfere.  Build: cc -shared -fPIC -O2 this file -lm. */
/* system headers first: declared outside the hidden region, libc/libm stay external */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "config.h"
#if defined(__GNUC__)
#pragma GCC visibility push(hidden)
#endif
#include "sfjm_plant_me_fmi2_casadi.c"
#include "fmu_common.h"
#include "model.c"
#if defined(__GNUC__)
#pragma GCC visibility pop
#endif
#include "fmi2.c"
