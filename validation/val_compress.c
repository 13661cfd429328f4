/* val_compress.c — the measurements of one compression run (val_compress.h). */
#include "config.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "val_compress.h"
#include "val_data.h"

const double val_compress_p[VAL_COMPRESS_NP] = {300, 1e3, 3e3, 1e4};

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(double *a, size_t m)
{
    qsort(a, m, sizeof *a, cmp_double);
    return m ? a[m / 2] : NAN;
}

int val_compress_blocks(const val_table *t, val_blocks *b)
{
    memset(b, 0, sizeof *b);
    int cp = val_table_col(t, "pressure_Pa"), cf = val_table_col(t, "filling_factor"),
        ce = val_table_col(t, "filling_factor_err"), ca = val_table_col(t, "area_ratio"),
        cae = val_table_col(t, "area_ratio_err"), co = val_table_col(t, "on_curve");
    if (cp < 0 || cf < 0 || ce < 0 || ca < 0 || cae < 0 || co < 0)
        return sand_error(SAND_EINVAL, "compression.csv: a column is missing");
    size_t cap = t->nrow / VAL_COMPRESS_BLOCK + 1;
    double *w = malloc(5 * VAL_COMPRESS_BLOCK * sizeof *w);
    b->p = malloc(cap * sizeof *b->p);
    b->phi = malloc(cap * sizeof *b->phi);
    b->err = malloc(cap * sizeof *b->err);
    b->area = malloc(cap * sizeof *b->area);
    b->area_err = malloc(cap * sizeof *b->area_err);
    if (!w || !b->p || !b->phi || !b->err || !b->area || !b->area_err) {
        free(w);
        val_blocks_free(b);
        return sand_error(SAND_ENOMEM, "out of memory");
    }
    const int col[5] = {cp, cf, ce, ca, cae};
    double *dst[5] = {b->p, b->phi, b->err, b->area, b->area_err};
    size_t k = 0;
    for (size_t i = 0; i < t->nrow; i++) {
        if (!(val_table_at(t, i, co) > 0)) continue;
        for (int q = 0; q < 5; q++) w[q * VAL_COMPRESS_BLOCK + k] = val_table_at(t, i, col[q]);
        if (++k < VAL_COMPRESS_BLOCK) continue;
        for (int q = 0; q < 5; q++) dst[q][b->n] = median(w + q * VAL_COMPRESS_BLOCK, k);
        b->n++;
        k = 0;
    }
    free(w);
    return SAND_OK;
}

void val_blocks_free(val_blocks *b)
{
    free(b->p);
    free(b->phi);
    free(b->err);
    free(b->area);
    free(b->area_err);
    memset(b, 0, sizeof *b);
}

double val_blocks_bin(const val_blocks *b, const double *which, const double *werr, double lo, double hi,
                      double *err, size_t *count)
{
    double *a = malloc((b->n + 1) * sizeof *a), *e = malloc((b->n + 1) * sizeof *e), med = NAN;
    size_t m = 0;
    for (size_t i = 0; a && e && i < b->n; i++) {
        if (!(b->p[i] > 0)) continue;
        double lp = log10(b->p[i]);
        if (lp < lo || lp >= hi) continue;
        a[m] = which[i];
        e[m++] = werr ? werr[i] : NAN;
    }
    if (count) *count = m;
    if (m >= VAL_COMPRESS_BIN_MIN) {
        med = median(a, m);
        if (err) *err = median(e, m);
    }
    free(a);
    free(e);
    return med;
}

int val_lab_load(const char *kind, val_lab *lab)
{
    char rest[1024];
    memset(lab, 0, sizeof *lab);
    int rc = val_data_row("compression_lab.csv", kind, rest, sizeof rest);
    if (!rc && sscanf(rest, "%lf,%lf,%lf,%lf,%lf,%63[^,]", &lab->phi1, &lab->phi2, &lab->delta, &lab->p_m, &lab->err,
                      lab->status) != 6)
        rc = sand_error(SAND_EINVAL, "compression_lab.csv: the %s row is not phi1,phi2,Delta,p_m,phi1_err,status", kind);
    return rc;
}

double val_lab_phi(const val_lab *lab, double p)
{
    return lab->phi2 - (lab->phi2 - lab->phi1) / (exp((log10(p) - log10(lab->p_m)) / lab->delta) + 1);
}

/* exp((lg p - lg p_m) / Delta) = d / (phi2 - phi1 - d) */
double val_lab_rise(const val_lab *lab, double d)
{
    return pow(10, log10(lab->p_m) + lab->delta * log(d / (lab->phi2 - lab->phi1 - d)));
}

/* The initial cake in its cut cylinder (PD08 counts whole grains). */
static int initial_phi(const val_scene *vs, val_compress *m)
{
    sand_scene sc;
    sand_sim *s = NULL;
    int rc = val_scene_build(vs, &sc, &s);
    if (rc) return rc;
    sand_grains g;
    sand_grains_init(&g);
    for (size_t i = 0; !rc && i < sand_sim_grain_count(s); i++)
        rc = sand_grains_add(&g, sand_sim_grain(s, i)->x, sand_sim_grain(s, i)->r);
    m->grains = g.n;
    m->phi0_centre = m->phi0_exact = NAN;
    if (!rc && sc.geometry.cut_diameter > 0) {
        sand_cylinder cyl = {{0, 0, 0}, {0, 0, 1}, sc.geometry.cut_diameter, sc.geometry.cut_height};
        sand_grains_centroid(&g, cyl.c);
        rc = sand_grains_filling_factor(&g, &cyl, 0, &m->phi0_centre);
        if (!rc) rc = sand_grains_filling_factor(&g, &cyl, 1, &m->phi0_exact);
    }
    sand_grains_free(&g);
    sand_sim_free(s);
    return rc;
}

static int measure_curve(const val_table *c, val_compress *m)
{
    const double dex = VAL_COMPRESS_BIN_DEX;
    val_blocks b;
    int rc = val_compress_blocks(c, &b);
    if (rc) return rc;
    m->phi_start = m->p_start = m->onset = m->phi_max = m->p_max = NAN;
    /* the start: the first ten blocks on the curve */
    if (b.n >= 10) {
        double a[10], q[10];
        memcpy(a, b.phi, sizeof a);
        memcpy(q, b.p, sizeof q);
        m->phi_start = median(a, 10);
        m->p_start = median(q, 10);
    }
    for (double lo = -1.0; lo < 7; lo += dex) {
        double e, phi = val_blocks_bin(&b, b.phi, b.err, lo, lo + dex, &e, NULL);
        if (!isfinite(phi)) continue;
        double p = pow(10, lo + 0.5 * dex);
        if (isnan(m->onset) && p > m->p_start && phi >= m->phi_start + 0.01) m->onset = p;
        if (!(phi <= m->phi_max)) { m->phi_max = phi; m->p_max = p; }
    }
    for (int k = 0; k < VAL_COMPRESS_NP; k++) {
        double lp = log10(val_compress_p[k]);
        m->err[k] = NAN;
        m->phi[k] = val_blocks_bin(&b, b.phi, b.err, lp - 0.5 * dex, lp + 0.5 * dex, &m->err[k], &m->n[k]);
    }
    m->area_err = NAN;
    m->area = val_blocks_bin(&b, b.area, b.area_err, 4 - 0.5 * dex, 4 + 0.5 * dex, &m->area_err, NULL);
    val_blocks_free(&b);
    /* force balance over the on-curve windows above 100 Pa (below it one
     * contact's pull is as large as the load) */
    int cp = val_table_col(c, "pressure_Pa"), cm = val_table_col(c, "force_mean_dyn"),
        cf = val_table_col(c, "force_fixed_mean_dyn"), co = val_table_col(c, "on_curve");
    double sm = 0, sf = 0;
    m->balance_n = 0;
    for (size_t i = 0; i < c->nrow; i++) {
        if (!(val_table_at(c, i, co) > 0) || !(val_table_at(c, i, cp) > 100)) continue;
        sm += val_table_at(c, i, cm);
        sf += val_table_at(c, i, cf);
        m->balance_n++;
    }
    m->balance = m->balance_n ? sf / sm : NAN;
    int ci = val_table_col(c, "filling_factor");
    m->phi0_inner = c->nrow ? val_table_at(c, 0, ci) : NAN;
    return SAND_OK;
}

void val_mean_sd(const double *x, int n, double *mean, double *sd)
{
    double a = 0, b = 0;
    int m = 0;
    for (int k = 0; k < n; k++)
        if (isfinite(x[k])) { a += x[k]; b += x[k] * x[k]; m++; }
    *mean = m ? a / m : NAN;
    *sd = m > 1 ? sqrt(fmax(0, (b - a * a / m) / (m - 1))) : NAN;
}

void val_series_energy(const val_table *t, const char *work, double *drift, double *w)
{
    int ct = val_table_col(t, "E_total_erg"), cw = val_table_col(t, work);
    *drift = *w = NAN;
    if (ct < 0 || cw < 0 || t->nrow < 2) return;
    size_t last = t->nrow - 1;
    double scale = 0;
    for (size_t k = 1; k < t->ncol; k++)
        if (t->names[k] && strncmp(t->names[k], "E_total", 7) != 0 &&
            (strncmp(t->names[k], "E_", 2) == 0 || strncmp(t->names[k], "W_", 2) == 0))
            scale += fabs(val_table_at(t, last, (int)k));
    *drift = fabs(val_table_at(t, last, ct) - val_table_at(t, 0, ct)) / scale;
    *w = val_table_at(t, last, cw);
}

int val_compress_tables(const val_scene *vs, const char *dir, val_table *c, val_table *s, int reuse, int *reused)
{
    sand_scene sc;
    const char *sets[VAL_SCENE_MAX_SETS];
    for (int i = 0; i < vs->n; i++) sets[i] = vs->sets[i];
    int rc = sand_scene_open(&sc, vs->name, sets, vs->n);
    *reused = reuse && !rc && sand_scene_done(&sc, dir);
    if (!rc && !*reused) rc = sand_scene_run(&sc, dir, NULL);
    char path[1200];
    snprintf(path, sizeof path, "%s/compression.csv", dir);
    if (!rc) rc = val_table_read(c, path);
    snprintf(path, sizeof path, "%s/series.csv", dir);
    if (!rc) rc = val_table_read(s, path);
    return rc;
}

int val_compress_run(const val_scene *vs, const char *dir, int reuse, val_compress *m)
{
    memset(m, 0, sizeof *m);
    double t0 = val_cpu_now();
    val_scene_cmd(vs, m->cmd, sizeof m->cmd);
    val_table c = {0}, s = {0};
    int rc = initial_phi(vs, m);
    if (!rc) rc = val_compress_tables(vs, dir, &c, &s, reuse, &m->reused);
    if (!rc) rc = measure_curve(&c, m);
    if (!rc) val_series_energy(&s, "W_walls_erg", &m->energy, &m->work);
    val_table_free(&c);
    val_table_free(&s);
    if (rc) snprintf(m->msg, sizeof m->msg, "%s", sand_errmsg());
    m->cpu = val_cpu_now() - t0;
    return m->rc = rc;
}
