/* xyz.c — extended XYZ frames (the format OVITO and ASE read):
 *   N
 *   Properties=id:I:1:radius:R:1:pos:R:3:velo:R:3:omega:R:3 Time=t ...
 *   N lines of columns. */
#include "config.h"
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "cancel.h"
#include "output_internal.h"

/* A header value in double quotes, with quotes, backslashes and control
 * characters escaped. */
static void xyz_quoted(FILE *fp, const char *s)
{
    fputc('"', fp);
    sand_put_escaped(fp, s, 1);
    fputc('"', fp);
}

int sand_xyz_write(FILE *fp, const sand_output_info *info, double t, size_t n,
                   const sand_xyz_grain *g)
{
    return sand_xyz_write_box(fp, info, t, n, g, 0, NULL, NULL);
}

int sand_xyz_write_box(FILE *fp, const sand_output_info *info, double t, size_t n, const sand_xyz_grain *g,
                       unsigned periodic, const double length[3], const double origin[3])
{
    fprintf(fp, "%zu\n", n);
    fprintf(fp, "Properties=id:I:1:radius:R:1:pos:R:3:velo:R:3:omega:R:3 Time=%.17g ", t);
    if (periodic) {
        double L[3], O[3], rmax = 0;
        for (size_t k = 0; k < n; k++) rmax = fmax(rmax, g[k].radius);
        for (int a = 0; a < 3; a++) {
            if (periodic >> a & 1) { L[a] = length[a]; O[a] = origin[a]; continue; }
            double lo = INFINITY, hi = -INFINITY;
            for (size_t k = 0; k < n; k++) { lo = fmin(lo, g[k].pos[a]); hi = fmax(hi, g[k].pos[a]); }
            if (!(hi >= lo)) lo = hi = 0;
            O[a] = lo - 2 * rmax;
            L[a] = hi - lo + 4 * rmax;
        }
        fprintf(fp, "Lattice=\"%.17g 0 0 0 %.17g 0 0 0 %.17g\" Origin=\"%.17g %.17g %.17g\" pbc=\"%c %c %c\"", L[0],
                L[1], L[2], O[0], O[1], O[2], periodic & 1 ? 'T' : 'F', periodic & 2 ? 'T' : 'F',
                periodic & 4 ? 'T' : 'F');
    } else
        fputs("pbc=\"F F F\"", fp);
    fputs(" units=\"cgs: cm cm/s rad/s s\" scene=", fp);
    xyz_quoted(fp, info->scene);
    if (info->run) fprintf(fp, " run=\"%s\"", info->run);
    fprintf(fp, " seed=%" PRIu64 " version=", info->seed);
    xyz_quoted(fp, sand_version());
    fputc('\n', fp);
    for (size_t k = 0; k < n; k++) {
        const sand_xyz_grain *q = &g[k];
        fprintf(fp, "%ld %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n",
                q->id, q->radius, q->pos[0], q->pos[1], q->pos[2], q->vel[0],
                q->vel[1], q->vel[2], q->omega[0], q->omega[1], q->omega[2]);
    }
    return ferror(fp) ? sand_error(SAND_EIO, "write failed: %s", strerror(errno ? errno : EIO)) : SAND_OK;
}

/* One column group of the Properties key. */
typedef struct {
    char name[32];
    char type;
    int ncol, first;
} xyz_prop;

#define XYZ_MAX_PROPS 32
#define XYZ_MAX_COLS 1000

/* Where the value of key ("Properties=", "Time=") starts on the comment
 * line, the key at a word's start; NULL if absent. */
static const char *xyz_key(const char *line, const char *key)
{
    const char *p = line;
    while ((p = strstr(p, key)) != NULL) {
        if (p == line || p[-1] == ' ' || p[-1] == '\t') return p + strlen(key);
        p++;
    }
    return NULL;
}

/* The value of Properties= on the comment line (NULL if absent). */
static const char *xyz_properties(const char *line, char *buf, size_t len)
{
    const char *p = xyz_key(line, "Properties=");
    if (!p) return NULL;
    char end = ' ';
    if (*p == '"') { end = '"'; p++; }
    size_t k = 0;
    while (*p && *p != end && *p != '\n' && (end == '"' || *p != '\t') && k + 1 < len)
        buf[k++] = *p++;
    buf[k] = '\0';
    return buf;
}

static int xyz_parse_props(const char *path, long lineno, const char *spec, xyz_prop *pr, int *np,
                           int *ncol)
{
    char buf[512];
    snprintf(buf, sizeof buf, "%s", spec);
    int n = 0, col = 0;
    char *save = NULL;
    char *tok = strtok_r(buf, ":", &save);
    while (tok) {
        char *type = strtok_r(NULL, ":", &save);
        char *cnt = strtok_r(NULL, ":", &save);
        char *endp;
        long c = cnt ? strtol(cnt, &endp, 10) : 0;
        /* At most XYZ_MAX_COLS per group: no int overflow in col, no huge allocation. */
        if (!type || !cnt || *endp || c < 1 || c > XYZ_MAX_COLS || strlen(type) != 1 ||
            !strchr("SRIL", type[0]) ||
            n == XYZ_MAX_PROPS)
            return sand_error(SAND_EINVAL,
                              "%s:%ld: Properties: expected name:type:count triples (type S, R, I or L, "
                              "count 1 to %d)", path, lineno, XYZ_MAX_COLS);
        snprintf(pr[n].name, sizeof pr[n].name, "%s", tok);
        pr[n].type = type[0];
        pr[n].ncol = (int)c;
        pr[n].first = col;
        col += (int)c;
        n++;
        tok = strtok_r(NULL, ":", &save);
    }
    *np = n;
    *ncol = col;
    return SAND_OK;
}

static const xyz_prop *xyz_find(const xyz_prop *pr, int np, const char *name, char type, int ncol)
{
    for (int k = 0; k < np; k++)
        if (strcmp(pr[k].name, name) == 0 && pr[k].type == type && pr[k].ncol == ncol)
            return &pr[k];
    return NULL;
}

/* Read one line of any length into *buf. */
static int xyz_getline(FILE *fp, char **buf, size_t *cap)
{
    return getline(buf, cap, fp) >= 0;
}

/* The value of Time= on the comment line, NAN if absent or not a number. */
static double xyz_time(const char *line)
{
    const char *p = xyz_key(line, "Time=");
    if (!p) return NAN;
    char *endp;
    errno = 0;
    double t = strtod(p, &endp);
    return endp == p || errno == ERANGE ? NAN : t;
}

int sand_xyz_read_frame(FILE *fp, const char *path, long *lineno, double default_radius, size_t *n_out,
                        sand_xyz_grain **g_out, double *t_out)
{
    *n_out = 0;
    *g_out = NULL;
    if (t_out) *t_out = NAN;
    char *line = NULL;
    size_t cap = 0;
    int rc = SAND_OK;
    sand_xyz_grain *g = NULL;
    char **tok = NULL;
    char *endp;
    long l0 = *lineno;
    if (!xyz_getline(fp, &line, &cap)) goto out;   /* the end of the file: no frame */
    long n = strtol(line, &endp, 10);
    while (*endp == ' ' || *endp == '\t' || *endp == '\n' || *endp == '\r') endp++;
    if (endp == line || *endp || n < 1 || n > 100000000) {
        rc = sand_error(SAND_EINVAL, "%s:%ld: expected the number of grains (an integer >= 1)", path, l0);
        goto out;
    }
    if (!xyz_getline(fp, &line, &cap)) {
        rc = sand_error(SAND_EINVAL, "%s:%ld: expected the comment line, found end of file", path, l0 + 1);
        goto out;
    }
    if (t_out) *t_out = xyz_time(line);
    xyz_prop pr[XYZ_MAX_PROPS];
    int np = 0, ncol = 0;
    char spec[512];
    if (!xyz_properties(line, spec, sizeof spec))
        snprintf(spec, sizeof spec, "species:S:1:pos:R:3"); /* plain XYZ */
    if ((rc = xyz_parse_props(path, l0 + 1, spec, pr, &np, &ncol))) goto out;
    const xyz_prop *p_pos = xyz_find(pr, np, "pos", 'R', 3);
    const xyz_prop *p_id = xyz_find(pr, np, "id", 'I', 1);
    const xyz_prop *p_rad = xyz_find(pr, np, "radius", 'R', 1);
    const xyz_prop *p_vel = xyz_find(pr, np, "velo", 'R', 3);
    const xyz_prop *p_om = xyz_find(pr, np, "omega", 'R', 3);
    if (!p_pos) {
        rc = sand_error(SAND_EINVAL, "%s:%ld: Properties: expected a column group pos:R:3", path, l0 + 1);
        goto out;
    }
    if (!p_rad && !(default_radius > 0)) {
        rc = sand_error(SAND_EINVAL, "%s:%ld: Properties: no radius:R:1 column and no default radius", path, l0 + 1);
        goto out;
    }
    /* The grain array grows with the lines read, so that a count line
     * claiming 1e8 grains in a short file allocates nothing large. */
    size_t g_cap = 0;
    tok = malloc((size_t)ncol * sizeof *tok);
    if (!tok) { rc = sand_error(SAND_ENOMEM, "%s: out of memory", path); goto out; }
    for (long k = 0; k < n; k++) {
        long ln = l0 + 2 + k;
        if (k % 4096 == 0 && (rc = sand_cancel_check("reading %s (line %ld of %ld)", path, ln, l0 + 1 + n))) goto out;
        if (!xyz_getline(fp, &line, &cap)) {
            rc = sand_error(SAND_EINVAL, "%s:%ld: expected %ld grain lines, found end of file", path, ln, n);
            goto out;
        }
        if ((size_t)k == g_cap) {
            size_t nc = g_cap ? 2 * g_cap : 1024;
            if (nc > (size_t)n) nc = (size_t)n;
            sand_xyz_grain *ng = realloc(g, nc * sizeof *g);
            if (!ng) { rc = sand_error(SAND_ENOMEM, "%s: out of memory", path); goto out; }
            g = ng;
            g_cap = nc;
        }
        memset(&g[k], 0, sizeof g[k]);
        int nt = 0;
        char *save = NULL;
        for (char *t = strtok_r(line, " \t\r\n", &save); t; t = strtok_r(NULL, " \t\r\n", &save)) {
            if (nt == ncol) { nt++; break; }
            tok[nt++] = t;
        }
        if (nt != ncol) {
            rc = sand_error(SAND_EINVAL, "%s:%ld: expected %d columns, found %s%d", path, ln,
                            ncol, nt > ncol ? "more than " : "", nt > ncol ? ncol : nt);
            goto out;
        }
        /* Every numeric column is checked, used or not. */
        for (int q = 0; q < np; q++) {
            if (pr[q].type == 'S') continue;
            for (int c = 0; c < pr[q].ncol; c++) {
                const char *t = tok[pr[q].first + c];
                errno = 0;
                double x = 0;
                if (pr[q].type == 'R') x = strtod(t, &endp);
                else (void)strtol(t, &endp, 10);
                if (endp == t || *endp || errno == ERANGE || !isfinite(x)) {
                    rc = sand_error(SAND_EINVAL, "%s:%ld: column '%s': expected %s, found '%s'",
                                    path, ln, pr[q].name,
                                    pr[q].type == 'R' ? "a finite number" : "an integer", t);
                    goto out;
                }
            }
        }
        sand_xyz_grain *q = &g[k];
        q->id = p_id ? strtol(tok[p_id->first], NULL, 10) : k;
        q->radius = p_rad ? strtod(tok[p_rad->first], NULL) : default_radius;
        for (int c = 0; c < 3; c++) {
            q->pos[c] = strtod(tok[p_pos->first + c], NULL);
            q->vel[c] = p_vel ? strtod(tok[p_vel->first + c], NULL) : 0.0;
            q->omega[c] = p_om ? strtod(tok[p_om->first + c], NULL) : 0.0;
        }
        if (!(q->radius > 0)) {
            rc = sand_error(SAND_EINVAL, "%s:%ld: column 'radius': expected a radius > 0 cm", path, ln);
            goto out;
        }
    }
    *n_out = (size_t)n;
    *g_out = g;
    g = NULL;
    *lineno = l0 + 2 + n;
out:
    free(tok);
    free(g);
    free(line);
    return rc;
}

int sand_xyz_read(const char *path, double default_radius, size_t *n_out,
                  sand_xyz_grain **g_out)
{
    *n_out = 0;
    *g_out = NULL;
    FILE *fp = fopen(path, "r");
    if (!fp) return sand_error(SAND_EIO, "%s: cannot open: %s", path, strerror(errno));
    long lineno = 1;
    int rc = sand_xyz_read_frame(fp, path, &lineno, default_radius, n_out, g_out, NULL);
    fclose(fp);
    if (!rc && *n_out == 0) rc = sand_error(SAND_EINVAL, "%s:1: expected the number of grains, found end of file", path);
    return rc;
}
