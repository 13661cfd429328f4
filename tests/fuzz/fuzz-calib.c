/* fuzz-calib.c — libFuzzer harness for the sand-calibrate CSV reader
 * (calib_load), with the per-point root and the fit on what it accepts. */
#include "config.h"
#include <math.h>
#include "fuzz-common.h"
#include "calib.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char path[256];
    fuzz_file("in.csv", data, size, path, sizeof path);
    calib_point *pts = NULL;
    size_t n = 0;
    if (calib_load(path, &pts, &n) != SAND_OK) {
        if (pts || n) abort();
        fuzz_check_error("calib_load");
        return 0;
    }
    const double Y = 1.04e9; /* silica, PD08 table: 104 MPa */
    for (size_t i = 0; i < n && i < 4; i++) {
        if (!(pts[i].r > 0) || !(pts[i].v > 0) || !(pts[i].sigma > 0)) abort();
        double h;
        if (calib_root(&pts[i], Y, &h) != SAND_OK) fuzz_check_error("calib_root");
    }
    if (n <= 4) {
        calib_fit fit;
        if (calib_fit_lsq(pts, n, Y, &fit) != SAND_OK) fuzz_check_error("calib_fit_lsq");
    }
    free(pts);
    return 0;
}
