#include "config.h"
/* build_cylinder.c — cutting a grain set to a cylinder, and its filling
 * factor (PD08 sect. 3.1.1: the cake is "shaped into a cylinder by
 * removing all grains outside of the desired contour"). */
#include <math.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>

#include "sand.h"

/* Gauss-Legendre nodes per smooth piece of a straddling sphere: 12 give
 * its volume inside to 1.2e-7 of the sphere's (worst of 20,000 random
 * straddling spheres against adaptive quadrature at 1e-10; 8 nodes:
 * 2.7e-6, 16: 1.3e-8), at a fixed cost per grain. */
#define SAND_FILLING_NODES 12

/* fmin and fmax for the finite numbers here, inline: the calls into
 * libm were 8 % of the filling factor's instructions (the compression
 * observer takes two every 10 steps). */
static inline double lesser(double a, double b) { return b < a ? b : a; }
static inline double greater(double a, double b) { return b > a ? b : a; }

typedef struct frame {
    double c[3], n[3]; /* centre, unit axis */
    double R, H2;      /* radius, half height */
} frame;

static int frame_make(const sand_cylinder *cyl, frame *f)
{
    if (!cyl)
        return sand_error(SAND_EINVAL, "cylinder is NULL");
    double len = sqrt(cyl->axis[0] * cyl->axis[0] + cyl->axis[1] * cyl->axis[1] +
                      cyl->axis[2] * cyl->axis[2]);
    if (!(len > 0.0) || !isfinite(len))
        return sand_error(SAND_EINVAL, "cylinder: axis must be a non-zero vector");
    if (!(cyl->diameter > 0.0) || !isfinite(cyl->diameter))
        return sand_error(SAND_EINVAL, "cylinder: diameter must be > 0, got %g", cyl->diameter);
    if (!(cyl->height > 0.0) || !isfinite(cyl->height))
        return sand_error(SAND_EINVAL, "cylinder: height must be > 0, got %g", cyl->height);
    for (int k = 0; k < 3; k++) {
        f->c[k] = cyl->c[k];
        f->n[k] = cyl->axis[k] / len;
    }
    f->R = 0.5 * cyl->diameter;
    f->H2 = 0.5 * cyl->height;
    return SAND_OK;
}

/* Axial coordinate h and distance s from the axis of point p. */
static void frame_coords(const frame *f, const double p[3], double *h, double *s)
{
    double w[3] = {p[0] - f->c[0], p[1] - f->c[1], p[2] - f->c[2]};
    *h = w[0] * f->n[0] + w[1] * f->n[1] + w[2] * f->n[2];
    double q = w[0] * w[0] + w[1] * w[1] + w[2] * w[2] - *h * *h;
    *s = sqrt(greater(q, 0.0));
}

int sand_grains_cut_cylinder_kept(sand_grains *g, const sand_cylinder *cyl, size_t *kept)
{
    frame f;
    int rc = frame_make(cyl, &f);
    if (rc)
        return rc;
    size_t k = 0;
    for (size_t i = 0; i < g->n; i++) {
        double h, s;
        frame_coords(&f, g->x[i], &h, &s);
        if (fabs(h) <= f.H2 && s <= f.R) {
            for (int d = 0; d < 3; d++)
                g->x[k][d] = g->x[i][d];
            g->r[k] = g->r[i];
            if (kept) kept[k] = i;
            k++;
        }
    }
    g->n = k;
    return SAND_OK;
}

int sand_grains_cut_cylinder(sand_grains *g, const sand_cylinder *cyl)
{
    return sand_grains_cut_cylinder_kept(g, cyl, NULL);
}

/* Area of the intersection of two discs of radii a and b whose centres
 * are s apart (the circle-circle lens, e.g. Weisstein, MathWorld). */
static double disc_overlap(double a, double b, double s)
{
    if (a <= 0.0 || b <= 0.0 || s >= a + b)
        return 0.0;
    if (s <= fabs(a - b)) {
        double m = lesser(a, b);
        return M_PI * m * m;
    }
    double ca = (s * s + a * a - b * b) / (2.0 * s * a);
    double cb = (s * s + b * b - a * a) / (2.0 * s * b);
    ca = greater(-1.0, lesser(1.0, ca));
    cb = greater(-1.0, lesser(1.0, cb));
    double k = (-s + a + b) * (s + a - b) * (s - a + b) * (s + a + b);
    return a * a * acos(ca) + b * b * acos(cb) - 0.5 * sqrt(greater(k, 0.0));
}

/* Volume of a sphere of radius r between the planes z = lo and z = hi
 * relative to its centre: integral of pi (r^2 - z^2) dz. */
static double sphere_slab(double r, double lo, double hi)
{
    lo = greater(lo, -r);
    hi = lesser(hi, r);
    if (hi <= lo)
        return 0.0;
    return M_PI * (r * r * (hi - lo) - (hi * hi * hi - lo * lo * lo) / 3.0);
}

typedef struct slice_arg {
    double r, s, R;
} slice_arg;

/* Area of the slice z of the sphere that lies inside the cylinder. */
static double slice_area(double z, void *vp)
{
    const slice_arg *a = vp;
    double rho2 = a->r * a->r - z * z;
    if (rho2 <= 0.0)
        return 0.0;
    return disc_overlap(sqrt(rho2), a->R, a->s);
}

/* The slice area over z in [a, b] with z = a + (b - a)(1 - cos(pi u))/2:
 * the substitution clusters the nodes at the ends, where the area has
 * square-root behaviour (the sphere's pole, a disc touching the cylinder
 * wall), and makes the integrand smooth; then fixed Gauss-Legendre in u.
 * The rule in z on [0, 1]: nodes q->z[i], weights q->w[i]. */
typedef struct slice_rule {
    double z[SAND_FILLING_NODES], w[SAND_FILLING_NODES];
} slice_rule;

static int slice_rule_make(slice_rule *q)
{
    gsl_integration_glfixed_table *t = gsl_integration_glfixed_table_alloc(SAND_FILLING_NODES);
    if (!t) return sand_error(SAND_ENOMEM, "filling factor: out of memory");
    for (size_t i = 0; i < SAND_FILLING_NODES; i++) {
        double x, w;
        gsl_integration_glfixed_point(0.0, 1.0, i, &x, &w, t);
        q->z[i] = 0.5 * (1.0 - cos(M_PI * x));
        q->w[i] = w * 0.5 * M_PI * sin(M_PI * x);
    }
    gsl_integration_glfixed_table_free(t);
    return SAND_OK;
}

static double slice_integral(const slice_arg *arg, double a, double b, const slice_rule *q)
{
    double sum = 0.0;
    for (size_t i = 0; i < SAND_FILLING_NODES; i++)
        sum += q->w[i] * slice_area(a + (b - a) * q->z[i], (void *)arg);
    return (b - a) * sum;
}

/* Volume of the sphere (radius r, axial position h, off-axis s) inside
 * the cylinder f: closed forms when the sphere's disc projection lies
 * wholly inside or outside, quadrature over z otherwise. */
static double sphere_inside(const frame *f, double r, double h, double s,
                            const slice_rule *t)
{
    double lo = -f->H2 - h, hi = f->H2 - h; /* the caps, relative to the centre */
    if (s >= f->R + r || hi <= -r || lo >= r)
        return 0.0;
    if (s + r <= f->R)
        return sphere_slab(r, lo, hi);
    lo = greater(lo, -r);
    hi = lesser(hi, r);
    /* the slice area has kinks where the slice disc radius equals |R - s|
     * (disc wholly inside, or the cylinder wholly inside the slice); split
     * the integral there so that each piece is smooth inside */
    double cuts[4];
    int nc = 0;
    double k = fabs(f->R - s);
    if (k < r) {
        double zk = sqrt(r * r - k * k);
        if (-zk > lo && -zk < hi)
            cuts[nc++] = -zk;
        if (zk > lo && zk < hi)
            cuts[nc++] = zk;
    }
    slice_arg arg = {r, s, f->R};
    double a = lo, total = 0.0;
    for (int i = 0; i <= nc; i++) {
        double b = i < nc ? cuts[i] : hi;
        total += slice_integral(&arg, a, b, t);
        a = b;
    }
    return total;
}

int sand_grains_filling_factor(const sand_grains *g, const sand_cylinder *cyl,
                               int exact, double *phi)
{
    frame f;
    int rc = frame_make(cyl, &f);
    if (rc)
        return rc;
    double vol = 0.0;
    slice_rule t;
    if (exact && (rc = slice_rule_make(&t)))
        return rc;
    for (size_t i = 0; i < g->n; i++) {
        double h, s, r = g->r[i];
        frame_coords(&f, g->x[i], &h, &s);
        if (!exact) {
            if (fabs(h) <= f.H2 && s <= f.R)
                vol += 4.0 / 3.0 * M_PI * r * r * r; /* whole grain by its centre */
        } else
            vol += sphere_inside(&f, r, h, s, &t);
    }
    *phi = vol / (M_PI * f.R * f.R * 2.0 * f.H2);
    return SAND_OK;
}

int sand_grains_filling_slab(const sand_grains *g, int axis, double lo, double hi, double area, double *phi)
{
    if (axis < 0 || axis > 2) return sand_error(SAND_EINVAL, "slab: axis %d is not 0, 1 or 2", axis);
    if (!(hi > lo) || !(area > 0) || !isfinite(area))
        return sand_error(SAND_EINVAL, "slab: expected lo < hi and area > 0, got lo %g, hi %g, area %g", lo, hi, area);
    double vol = 0.0;
    for (size_t i = 0; i < g->n; i++) vol += sphere_slab(g->r[i], lo - g->x[i][axis], hi - g->x[i][axis]);
    *phi = vol / (area * (hi - lo));
    return SAND_OK;
}
