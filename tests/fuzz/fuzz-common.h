/* fuzz-common.h — shared by the libFuzzer harnesses: the input as a file
 * (the parsers take paths), and the one-line error check. */
#ifndef SAND_FUZZ_COMMON_H
#define SAND_FUZZ_COMMON_H
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "sand.h"

/* A private directory per process, so that two fuzzers never share files. */
static const char *fuzz_dir(void)
{
    static char dir[64];
    if (!dir[0]) {
        snprintf(dir, sizeof dir, "/tmp/sand-fuzz-XXXXXX");
        if (!mkdtemp(dir)) abort();
    }
    return dir;
}

/* Write data to DIR/name; the path in path. */
static void fuzz_file(const char *name, const uint8_t *data, size_t size, char *path, size_t len)
{
    snprintf(path, len, "%s/%s", fuzz_dir(), name);
    FILE *fp = fopen(path, "wb");
    if (!fp || fwrite(data, 1, size, fp) != size || fclose(fp)) abort();
}

/* The error standard: a message, on one line. */
static void fuzz_check_error(const char *what)
{
    const char *m = sand_errmsg();
    if (!m || !m[0] || strchr(m, '\n')) {
        fprintf(stderr, "%s: error message is empty or not one line: '%s'\n", what, m ? m : "(null)");
        abort();
    }
}
#endif
