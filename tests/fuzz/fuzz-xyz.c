/* fuzz-xyz.c — libFuzzer harness for sand_xyz_read (extended XYZ input).
 * Checks: no crash/UB, errors are one line, accepted grains are sane. */
#include "config.h"
#include <math.h>
#include "fuzz-common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char path[256];
    fuzz_file("in.xyz", data, size, path, sizeof path);
    /* Both with and without a default radius. */
    for (int k = 0; k < 2; k++) {
        size_t n = 0;
        sand_xyz_grain *g = NULL;
        if (sand_xyz_read(path, k ? 0.0 : 6e-5, &n, &g) == SAND_OK) {
            if (n < 1 || !g) abort();
            for (size_t q = 0; q < n; q++)
                if (!(g[q].radius > 0) || !isfinite(g[q].radius)) {
                    fprintf(stderr, "grain %zu accepted with radius %g\n", q, g[q].radius);
                    abort();
                }
            free(g);
        } else {
            if (g || n) abort();
            fuzz_check_error("sand_xyz_read");
        }
    }
    return 0;
}
