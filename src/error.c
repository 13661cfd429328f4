/* error.c — one error message per thread, set where the error is found. */
#include "config.h"
#include <stdarg.h>
#include <stdio.h>
#include "sand.h"

static _Thread_local char sand_msg[512];

const char *sand_errmsg(void) { return sand_msg; }

int sand_error(int code, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(sand_msg, sizeof sand_msg, fmt, ap);
    va_end(ap);
    return code;
}

const char *sand_version(void) { return PACKAGE_VERSION; }
