/* sand-calibrate — fit the asperity parameter h_asp (deformed volume per
 * unit area, PD08 eq. 10) to measured critical sticking velocities. */
#include "config.h"
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "calib.h"
#include "val_data.h"


static char default_data[1024];

static void usage(FILE *f)
{
    fprintf(f,
        "Usage: sand-calibrate [--data FILE] [--yield Y] [--root N] [--r-asp NM]\n"
        "\n"
        "Fit h_asp, the asperity volume deformed per unit contact area [cm], so that\n"
        "the model's critical sticking velocity (JKR make/break energy plus the\n"
        "asperity loss at first contact, PD08 eqs. 7-10) matches measurements.\n"
        "Prints the fit, each measurement's pull and v_crit(r) with and without it.\n"
        "\n"
        "Options:\n"
        "  --data FILE   measurements CSV: radius_um,v_crit_m_s,sigma_m_s,target,material,source\n"
        "                (default %s)\n"
        "  --yield Y     yield strength [dyn/cm^2, cgs like the rest of sand; 1 MPa = 1e7]\n"
        "                (default: the material preset's; silica 1.04e9 = 104 MPa)\n"
        "  --root N      only solve v_crit(h) = v for measurement N (1-based), no fit\n"
        "  --r-asp NM    radius of hemispherical asperities for the area fraction [nm] (default 1)\n"
        "  --help        this text\n"
        "  --version     the version\n"
        "\n"
        "Environment:\n"
        "  SAND_DATADIR  a directory of measurements, read instead of the installed ones\n"
        "\n"
        "Exit status: 0 done, 1 a fit or root find failed, 2 bad input.\n", default_data);
}

static int parse_pos(const char *opt, const char *s, double *x)
{
    char *end;
    errno = 0;
    *x = s ? strtod(s, &end) : 0;
    if (!s || end == s || *end || errno || !(*x > 0) || !isfinite(*x)) {
        fprintf(stderr, "sand-calibrate: option %s: expected a number > 0, got '%s'\n", opt, s ? s : "");
        return -1;
    }
    return 0;
}

/* Output lost to a full disk or a closed pipe is a failure, not exit 0. */
static int close_stdout(int rc)
{
    int bad = ferror(stdout);
    errno = 0;
    if (fclose(stdout) != 0) bad = 1;
    if (bad) {
        fprintf(stderr, "sand-calibrate: cannot write standard output: %s\n",
                errno ? strerror(errno) : "write error");
        return rc ? rc : 1;
    }
    return rc;
}

static int calibrate(int argc, char **argv)
{
    const char *data = val_data_file("poppe2000.csv", default_data, sizeof default_data);
    double Y = NAN, r_asp = 1e-7, x;
    long root = 0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (strcmp(a, "--help") == 0) { usage(stdout); return 0; }
        else if (strcmp(a, "--version") == 0) { printf("sand-calibrate (sand) %s\n", sand_version()); return 0; }
        else if (strcmp(a, "--data") == 0 && v) { data = v; i++; }
        else if (strcmp(a, "--yield") == 0) { if (parse_pos(a, v, &x)) return 2; Y = x; i++; }
        else if (strcmp(a, "--r-asp") == 0) { if (parse_pos(a, v, &x)) return 2; r_asp = 1e-7 * x; i++; }
        else if (strcmp(a, "--root") == 0) {
            if (parse_pos(a, v, &x) || x != floor(x)) {
                if (x != floor(x)) fprintf(stderr, "sand-calibrate: option --root: expected an integer >= 1\n");
                return 2;
            }
            root = (long)x; i++;
        } else {
            fprintf(stderr, "sand-calibrate: unknown option or missing value '%s' (see --help)\n", a);
            return 2;
        }
    }
    calib_point *pts;
    size_t n;
    if (calib_load(data, &pts, &n)) {
        fprintf(stderr, "sand-calibrate: %s\n", sand_errmsg());
        return 2;
    }
    sand_material m;
    sand_material_preset(pts[0].material, &m);
    for (size_t i = 1; i < n; i++)
        if (strcmp(pts[i].material, pts[0].material) != 0) {
            fprintf(stderr, "sand-calibrate: %s: one material per fit (found %s and %s)\n",
                    data, pts[0].material, pts[i].material);
            free(pts);
            return 2;
        }
    if (isnan(Y)) Y = m.yield;
    if (!(Y > 0)) {
        fprintf(stderr, "sand-calibrate: material %s has no yield strength: give --yield Y [dyn/cm^2]\n", m.name);
        free(pts);
        return 2;
    }
    if (root > (long)n) {
        fprintf(stderr, "sand-calibrate: option --root: %ld > %zu measurements in %s\n", root, n, data);
        free(pts);
        return 2;
    }
    printf("# sand-calibrate %s: %zu measurements from %s\n", sand_version(), n, data);
    printf("# material %s, yield strength Y = %.4g dyn/cm^2 (%.4g MPa), model: PD08 eqs. 7-10 at first contact\n",
           m.name, Y, Y / 1e7);
    printf("%-4s %9s %14s %12s %14s\n", "#", "r [um]", "v_meas [m/s]", "v_JKR [m/s]", "h_root [cm]");
    int rc = 0;
    for (size_t i = 0; i < n; i++) {
        double v0, h;
        calib_vcrit(&pts[i], Y, 0, &v0);
        int bad = calib_root(&pts[i], Y, &h);
        printf("%-4zu %9.4g %8.3g +-%4.2g %12.4g ", i + 1, pts[i].r * 1e4, pts[i].v / 100,
               pts[i].sigma / 100, v0 / 100);
        if (bad) printf("%14s  (%s)\n", "-", sand_errmsg());
        else printf("%14.5g\n", h);
        if (bad && (long)i + 1 == root) rc = 1;
    }
    double h, sh = NAN;
    if (root) {
        if (rc || calib_root(&pts[root - 1], Y, &h)) {
            fprintf(stderr, "sand-calibrate: %s\n", sand_errmsg());
            free(pts);
            return 1;
        }
        printf("\nroot find for measurement %ld: h_asp = %.6g cm\n", root, h);
    } else {
        calib_fit fit;
        if (calib_fit_lsq(pts, n, Y, &fit)) {
            fprintf(stderr, "sand-calibrate: %s\n", sand_errmsg());
            free(pts);
            return 1;
        }
        h = fit.h;
        sh = fit.sigma_h;
        printf("\nweighted least squares (GSL multifit_nlinear, %d iterations):\n", fit.iterations);
        printf("h_asp = %.6g +- %.3g cm (1 sigma from the error bars)\n", fit.h, fit.sigma_h);
        printf("chi^2 = %.4g for %d degrees of freedom", fit.chi2, fit.dof);
        if (fit.dof > 0)
            printf(" (chi^2/dof = %.3g; sigma scaled by sqrt(chi^2/dof): %.3g cm)", fit.chi2 / fit.dof,
                   fit.sigma_h_scaled);
        printf("\n");
        for (size_t i = 0; i < n; i++) {
            double v;
            calib_vcrit(&pts[i], Y, h, &v);
            printf("  r = %.4g um: model %.4g m/s, measured %.3g +- %.2g m/s, pull %+.2f sigma\n",
                   pts[i].r * 1e4, v / 100, pts[i].v / 100, pts[i].sigma / 100,
                   (v - pts[i].v) / pts[i].sigma);
        }
    }
    double f = calib_area_fraction(h, r_asp);
    printf("equivalent area fraction of %.3g nm hemispherical asperities: %.4g (%.3g %%)",
           r_asp * 1e7, f, 100 * f);
    if (isfinite(sh)) printf(" +- %.2g %%", 100 * f * sh / h);
    printf("\n");
    /* PD08 sect. 2.2: "1 nm hemispheres ... about 2 %": the h that implies. */
    double h2 = 2.0 / 3.0 * 1e-7 * 0.02;
    calib_point ref = pts[0];
    ref.r = 0.6e-4; ref.flat = 1;
    double v2;
    calib_vcrit(&ref, Y, h2, &v2);
    printf("PD08's \"1 nm asperities covering ~2 %%\" means h_asp = %.3g cm (%.3g x the fit); "
           "it gives v_crit = %.3g m/s for 0.6 um on a flat\n", h2, h2 / h, v2 / 100);
    printf("\nv_crit(r), grain on a flat %s target (m/s):\n", m.name);
    printf("%8s %12s %12s %10s\n", "r [um]", "no asperity", "calibrated", "+- 1 sigma");
    static const double radii[] = {0.1, 0.15, 0.2, 0.25, 0.3, 0.4, 0.5, 0.6, 0.8, 1, 1.5, 2, 3, 4, 5};
    for (size_t i = 0; i < sizeof radii / sizeof *radii; i++) {
        calib_point q = pts[0];
        q.r = radii[i] * 1e-4;
        q.flat = 1;
        double v0, v, vp = NAN, vm = NAN;
        calib_vcrit(&q, Y, 0, &v0);
        calib_vcrit(&q, Y, h, &v);
        if (isfinite(sh) && sh < h) {
            calib_vcrit(&q, Y, h + sh, &vp);
            calib_vcrit(&q, Y, h - sh, &vm);
        }
        printf("%8.3g %12.4g %12.4g", radii[i], v0 / 100, v / 100);
        if (isfinite(vp)) printf(" %10.2g", 0.5 * (vp - vm) / 100);
        printf("\n");
    }
    free(pts);
    return 0;
}

int main(int argc, char **argv)
{
    return close_stdout(calibrate(argc, argv));
}
