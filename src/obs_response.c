/* obs_response.c — first-response times of the grains and the sound speed
 * they give (PD08 sects. 3.2.2-3.2.3): one rule for the chain pulse, the
 * pushed cakes, `sand run`, the validation and the tests. */
#include "config.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "checkpoint.h"

const double sand_response_factors[SAND_RESPONSE_NTHR] = {0.1, 1.0, 3.0};

struct sand_response {
    sand_response_opts o;
    size_t n;
    double (*x0)[3];   /* positions at attach [cm] */
    double *dist;      /* distance from the origin [cm] */
    double *u_prev;    /* displacement at the last step [cm] */
    double *t[SAND_RESPONSE_NTHR]; /* response time per threshold [s], NAN: not yet */
    size_t *wait;      /* grains still below the largest threshold */
    size_t nwait;
    double t_prev;
    double t_attach;   /* times count from here */
};

static double dot3(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

/* Every step: a grain whose displacement crosses a threshold gets the
 * crossing time, interpolated linearly within the step. */
static int response_step(const sand_sim *sim, const sand_event *ev, void *ctx)
{
    (void)ev;
    sand_response *r = ctx;
    double t = sand_sim_time(sim), h = t - r->t_prev;
    r->t_prev = t;
    double L[3];
    unsigned per = sand_sim_periodic(sim, L, NULL);
    for (size_t q = 0; q < r->nwait;) {
        size_t i = r->wait[q];
        const double *x = sand_sim_grain(sim, i)->x;
        const double *b = r->o.baseline ? sand_sim_grain(r->o.baseline, i)->x : r->x0[i];
        double d[3] = {x[0] - b[0], x[1] - b[1], x[2] - b[2]};
        for (int k = 0; k < 3; k++)   /* a periodic axis: the displacement's minimum image */
            if (per >> k & 1) d[k] -= L[k] * nearbyint(d[k] / L[k]);
        double u = sqrt(dot3(d, d)), up = r->u_prev[i];
        for (int k = 0; k < SAND_RESPONSE_NTHR; k++) {
            double thr = r->o.threshold * sand_response_factors[k];
            if (isnan(r->t[k][i]) && u > thr)
                r->t[k][i] = (u > up ? t - h * (u - thr) / (u - up) : t) - r->t_attach;
        }
        r->u_prev[i] = u;
        if (!isnan(r->t[SAND_RESPONSE_NTHR - 1][i])) r->wait[q] = r->wait[--r->nwait];
        else q++;
    }
    return r->o.stop_when_all && r->nwait == 0 ? 1 : 0;
}

int sand_response_attach(sand_sim *sim, const sand_response_opts *o, sand_response **out)
{
    sand_error_clear();
    *out = NULL;
    if (!(o->threshold > 0 && isfinite(o->threshold)))
        return sand_error(SAND_EINVAL, "response: threshold must be a displacement > 0 cm (got %g)", o->threshold);
    if (!(o->far_fraction > 0 && o->far_fraction <= 1))
        return sand_error(SAND_EINVAL, "response: far_fraction must lie in (0, 1] (got %g)", o->far_fraction);
    double nn = o->plane ? sqrt(dot3(o->normal, o->normal)) : 1.0;
    if (!(nn > 0 && isfinite(nn)))
        return sand_error(SAND_EINVAL, "response: the plane's normal must be a finite non-zero vector");
    size_t n = sand_sim_grain_count(sim);
    if (o->baseline && (sand_sim_grain_count(o->baseline) != n || sand_sim_time(o->baseline) != sand_sim_time(sim)))
        return sand_error(SAND_EINVAL, "response: the baseline must be a twin: the same %zu grains at the same time", n);
    sand_response *r = calloc(1, sizeof *r);
    if (!r) return sand_error(SAND_ENOMEM, "out of memory (response)");
    r->o = *o;
    for (int k = 0; k < 3; k++) r->o.normal[k] = o->plane ? o->normal[k] / nn : 0.0;
    r->n = n;
    size_t m = n ? n : 1;
    r->x0 = malloc(m * sizeof *r->x0);
    r->dist = malloc(m * sizeof *r->dist);
    r->u_prev = calloc(m, sizeof *r->u_prev);
    r->wait = malloc(m * sizeof *r->wait);
    int ok = r->x0 && r->dist && r->u_prev && r->wait;
    for (int k = 0; k < SAND_RESPONSE_NTHR; k++) ok = ok && (r->t[k] = malloc(m * sizeof *r->t[k]));
    if (!ok) {
        sand_response_free(r);
        return sand_error(SAND_ENOMEM, "out of memory (response, %zu grains)", n);
    }
    for (size_t i = 0; i < n; i++) {
        const sand_grain *g = sand_sim_grain(sim, i);
        memcpy(r->x0[i], g->x, sizeof r->x0[i]);
        double d[3] = {g->x[0] - o->origin[0], g->x[1] - o->origin[1], g->x[2] - o->origin[2]};
        /* a plane: to the grain's near surface; a point: to its centre */
        r->dist[i] = o->plane ? dot3(d, r->o.normal) - g->r : sqrt(dot3(d, d));
        for (int k = 0; k < SAND_RESPONSE_NTHR; k++) r->t[k][i] = NAN;
        r->wait[i] = i;
    }
    r->nwait = n;
    r->t_prev = r->t_attach = sand_sim_time(sim);
    int rc = sand_sim_add_sampler(sim, 0.0, response_step, r);
    if (rc) {
        sand_response_free(r);
        return rc;
    }
    *out = r;
    return SAND_OK;
}

void sand_response_free(sand_response *r)
{
    if (!r) return;
    free(r->x0);
    free(r->dist);
    free(r->u_prev);
    free(r->wait);
    for (int k = 0; k < SAND_RESPONSE_NTHR; k++) free(r->t[k]);
    free(r);
}

/* Its state for a checkpoint (checkpoint.h): all of it, the options too
 * (the origin was the walls' place at attach). */
int sand_response_state_io(sand_response *r, sand_ckpt *k)
{
    int rc;
    const sand_sim *baseline = r->o.baseline;   /* a pointer: the caller's, not state */
    if (baseline) return sand_error(SAND_EINVAL, "checkpoint: a response observer with a baseline twin is not saved");
    if ((rc = sand_ckpt_same(k, "response grains", &r->n, sizeof r->n, 1, "the response observer's grains")) ||
        (rc = SAND_CK(k, r->o)) || (rc = SAND_CKN(k, r->x0, r->n)) || (rc = SAND_CKN(k, r->dist, r->n)) ||
        (rc = SAND_CKN(k, r->u_prev, r->n)) || (rc = SAND_CK(k, r->nwait)) || (rc = SAND_CKN(k, r->wait, r->n)) ||
        (rc = SAND_CK(k, r->t_prev)) || (rc = SAND_CK(k, r->t_attach)))
        return rc;
    for (int q = 0; q < SAND_RESPONSE_NTHR; q++)
        if ((rc = SAND_CKN(k, r->t[q], r->n))) return rc;
    return SAND_OK;
}

size_t sand_response_count(const sand_response *r) { return r->n; }
double sand_response_threshold(const sand_response *r, int k)
{
    return r->o.threshold * sand_response_factors[k];
}
double sand_response_distance(const sand_response *r, size_t i) { return i < r->n ? r->dist[i] : NAN; }
const double *sand_response_x0(const sand_response *r, size_t i) { return i < r->n ? r->x0[i] : NULL; }
double sand_response_time(const sand_response *r, int k, size_t i)
{
    return i < r->n && k >= 0 && k < SAND_RESPONSE_NTHR ? r->t[k][i] : NAN;
}

/* Grain indices by increasing distance (ties by index). */
static const sand_response *sort_r;
static int by_distance(const void *a, const void *b)
{
    size_t i = *(const size_t *)a, j = *(const size_t *)b;
    double di = sort_r->dist[i], dj = sort_r->dist[j];
    if (di != dj) return di < dj ? -1 : 1;
    return (i > j) - (i < j);
}

static int by_value(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int sand_response_summarize(const sand_response *r, int k, sand_response_summary *s)
{
    sand_error_clear();
    if (k < 0 || k >= SAND_RESPONSE_NTHR)
        return sand_error(SAND_EINVAL, "response: threshold index %d out of 0..%d", k, SAND_RESPONSE_NTHR - 1);
    memset(s, 0, sizeof *s);
    s->threshold = sand_response_threshold(r, k);
    s->n = r->n;
    s->slope = s->front = s->far_mean = s->far_sd = s->end_speed = s->t_last = s->far_from = s->median = NAN;
    size_t *ord = malloc((r->n ? r->n : 1) * sizeof *ord);
    if (!ord) return sand_error(SAND_ENOMEM, "out of memory (response summary)");
    for (size_t i = 0; i < r->n; i++) ord[i] = i;
    sort_r = r;
    qsort(ord, r->n, sizeof *ord, by_distance);
    const double *t = r->t[k];
    /* least squares distance = c t + b over the responders past the skip */
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    size_t m = 0;
    for (size_t q = 0; q < r->n; q++) {
        size_t i = ord[q];
        if (isnan(t[i])) continue;
        s->responded++;
        if (!(t[i] <= s->t_last)) s->t_last = t[i];
        if (t[i] > 0) s->end_speed = r->dist[i] / t[i];   /* the farthest responder last */
        if (q < r->o.skip) continue;
        sx += t[i]; sy += r->dist[i]; sxx += t[i] * t[i]; sxy += t[i] * r->dist[i];
        m++;
    }
    double den = (double)m * sxx - sx * sx;
    if (m >= 2 && den > 0) s->slope = ((double)m * sxy - sx * sy) / den;
    /* Time against distance: the distances are exact and the times carry
     * the scatter, so this slope is not diluted (its inverse a speed). */
    double syy = 0;
    for (size_t q = r->o.skip; q < r->n; q++) {
        size_t i = ord[q];
        if (!isnan(t[i])) syy += r->dist[i] * r->dist[i];
    }
    double den_t = (double)m * syy - sy * sy;
    if (m >= 2 && den_t > 0 && (double)m * sxy - sx * sy > 0) s->front = den_t / ((double)m * sxy - sx * sy);
    /* the far end: the farthest far_fraction of all grains */
    size_t nf = (size_t)ceil(r->o.far_fraction * (double)r->n - 1e-9);
    double a = 0, b = 0;
    for (size_t q = r->n - nf; q < r->n; q++) {
        size_t i = ord[q];
        s->far_total++;
        if (isnan(t[i]) || !(t[i] > 0)) continue;
        double c = r->dist[i] / t[i];
        a += c;
        b += c * c;
        s->far_n++;
    }
    if (nf > 0) s->far_from = r->dist[ord[r->n - nf]];
    /* the median speed past the skip: robust where a few responders come
     * late (hit by the wall, or moved by a slip far from the front) */
    double *c = ord ? malloc((r->n ? r->n : 1) * sizeof *c) : NULL;
    if (!c) {
        free(ord);
        return sand_error(SAND_ENOMEM, "out of memory (response summary)");
    }
    size_t nc = 0;
    for (size_t q = r->o.skip; q < r->n; q++) {
        size_t i = ord[q];
        if (!isnan(t[i]) && t[i] > 0) c[nc++] = r->dist[i] / t[i];
    }
    qsort(c, nc, sizeof *c, by_value);
    if (nc > 0) s->median = nc % 2 ? c[nc / 2] : 0.5 * (c[nc / 2 - 1] + c[nc / 2]);
    free(c);
    if (s->far_n > 0) {
        s->far_mean = a / (double)s->far_n;
        s->far_sd = s->far_n > 1 ? sqrt(fmax(0.0, (b - a * a / (double)s->far_n) / (double)(s->far_n - 1))) : NAN;
    }
    free(ord);
    return SAND_OK;
}
