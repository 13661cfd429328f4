/* sim_normal.c — the normal channel: the JKR force along the normal on
 * the stable branch a(delta), from touch at delta = 0 to the break at
 * -delta_c (PD08 eqs. 13, 15; DT97), with its potential measured from
 * touch. A conservative force: the contact's life (sim_contact.c) makes
 * the work of its entering, leaving and near-touch steps exact. */
#include "config.h"
#include <math.h>
#ifdef __SSE2__
#include <emmintrin.h>
#endif
/* AVX2 lanes built where the compiler can target them per function (the
 * rest of the build stays at the baseline) */
#if defined(__x86_64__) && defined(__GNUC__)
#define SAND_HAVE_AVX2_LANES 1
#include <immintrin.h>
#else
#define SAND_HAVE_AVX2_LANES 0
#endif
#include "sim_channel.h"

static void normal_pair(const sand_sim *sim, sim_pairc *pc)
{
    (void)sim;
    pc->U_touch = sand_jkr_potential(&pc->p, sand_jkr_radius_touch(&pc->p));
    /* Contact energy left at break: V(a_break) (= E_hyst of the pair). */
    pc->E_hyst = sand_jkr_potential(&pc->p, sand_jkr_radius_break(&pc->p)) - pc->U_touch;
}

#define JKR_TOL 1e-15   /* a step below JKR_TOL y ends the search */
#define JKR_ITER 8      /* steps before the fallback */

/* One Newton step on g(y); *dg = g'(y) (the search falls back where it
 * is below 0.5: near pull-off). The roots found alone and side by side
 * take their steps here, so that both are the same to the bit. */
static inline double jkr_step(double y, double w, double *dg)
{
    double y3 = y * y * y;
    *dg = 4.0 * y3 - 2.0 / 3.0;
    return (y3 * y - 2.0 / 3.0 * y - w) / *dg;
}

/* w = delta R / a0^2 of g(y) = y^4 - 2y/3 - w, as its numerator over its
 * denominator (the lanes take the quotient four at a time) */
static inline double jkr_w_num(const sand_pair *p, double delta) { return delta * p->R; }
static inline double jkr_w_den(const sand_pair *p) { return p->a0 * p->a0; }
static inline double jkr_w(const sand_pair *p, double delta) { return jkr_w_num(p, delta) / jkr_w_den(p); }

/* The contact radius on the stable JKR branch, warm-started from the
 * contact's previous y = sqrt(a/a0): Newton on PD08 eq. 15 written as
 * g(y) = y^4 - 2y/3 - delta R/a0^2 = 0, convex and increasing for
 * y > 6^(-1/3), converges in two or three steps from the last step's
 * root. The test at 1e-15 y asks for one step more than quadratic
 * convergence needs for y (a third step in 9 of 10 calls), and is kept:
 * it carries y to where Newton's floating-point map stands still, so that
 * F is a function of delta to the last bit whatever the warm start. At
 * 1e-8 or 1e-9 y the ulps left depended on the contact's history, and
 * sand and sand-lammps then parted on the chain pulse (forces far below
 * F_c) by 4e-9 in velocity, against 3e-10 (the case lammps-sand-chain).
 * Near pull-off (g' small) or from a cold start, the foundation's
 * sand_jkr_radius, which is built to be robust there. */
static double jkr_radius_warm(const sand_pair *p, double delta, double *y_io)
{
    double y = *y_io, w = jkr_w(p, delta);
    if (y > 0) {
        for (int it = 0; it < JKR_ITER; it++) {
            double dg, step = jkr_step(y, w, &dg);
            if (dg < 0.5) break;                  /* near pull-off: fall back */
            y -= step;
            if (fabs(step) <= JKR_TOL * y) {
                *y_io = y;
                return p->a0 * y * y;
            }
        }
    }
    double a;
    if (sand_jkr_radius(p, delta, &a)) a = sand_jkr_radius_break(p);
    *y_io = sqrt(a / p->a0);
    return a;
}

/* The Newton steps of jkr_radius_warm in SAND_ROOT_LANES lanes (a lane
 * that has ended keeps its y; done: ended by the test, not by a
 * fall-back). */
static inline void lanes_scalar(double y[SAND_ROOT_LANES], const double wnd[2 * SAND_ROOT_LANES],
                                int live[SAND_ROOT_LANES], int done[SAND_ROOT_LANES])
{
    double w[SAND_ROOT_LANES];
    for (int l = 0; l < SAND_ROOT_LANES; l++) w[l] = wnd[l] / wnd[SAND_ROOT_LANES + l];
    int any = 0;
    for (int l = 0; l < SAND_ROOT_LANES; l++) any |= live[l];
    for (int it = 0; it < JKR_ITER && any; it++) {
        any = 0;
        for (int l = 0; l < SAND_ROOT_LANES; l++) {
            double dg, step = jkr_step(y[l], w[l], &dg);
            double yn = y[l] - step;
            int go = live[l] & !(dg < 0.5), end = fabs(step) <= JKR_TOL * yn;
            y[l] = go ? yn : y[l];
            done[l] |= go & end;
            live[l] = go & !end;
            any |= live[l];
        }
    }
}

#ifdef __SSE2__
/* The same, two lanes a register: jkr_step's and the test's operations,
 * each correctly rounded as the scalar one is, on half the instructions
 * (the roots were a fifth of a dense aggregate's step). Eight lanes, four
 * chains of Newton steps side by side: each step waits on its division,
 * and four lanes left the core idle for most of it (bench/PROFILE.md). */
static inline void lanes_sse2(double y[SAND_ROOT_LANES], const double w[2 * SAND_ROOT_LANES],
                              const int live[SAND_ROOT_LANES], int done[SAND_ROOT_LANES])
{
    enum { NR = SAND_ROOT_LANES / 2 };
    const __m128d four = _mm_set1_pd(4.0), c23 = _mm_set1_pd(2.0 / 3.0), half = _mm_set1_pd(0.5),
                  tol = _mm_set1_pd(JKR_TOL), absmask = _mm_castsi128_pd(_mm_set1_epi64x(0x7fffffffffffffffLL));
    __m128d Y[NR], W[NR], LIVE[NR], DONE[NR];
    int any = 0;
    for (int h = 0; h < NR; h++) {
        Y[h] = _mm_loadu_pd(y + 2 * h);
        W[h] = _mm_div_pd(_mm_loadu_pd(w + 2 * h), _mm_loadu_pd(w + SAND_ROOT_LANES + 2 * h));
        LIVE[h] = _mm_castsi128_pd(_mm_set_epi64x(-(long long)live[2 * h + 1], -(long long)live[2 * h]));
        DONE[h] = _mm_setzero_pd();
        any |= live[2 * h] | live[2 * h + 1];
    }
    for (int it = 0; it < JKR_ITER && any; it++) {
        __m128d still = _mm_setzero_pd();
        for (int h = 0; h < NR; h++) {
            __m128d yy = Y[h], y3 = _mm_mul_pd(_mm_mul_pd(yy, yy), yy);
            __m128d dg = _mm_sub_pd(_mm_mul_pd(four, y3), c23);
            __m128d g = _mm_sub_pd(_mm_sub_pd(_mm_mul_pd(y3, yy), _mm_mul_pd(c23, yy)), W[h]);
            __m128d step = _mm_div_pd(g, dg), yn = _mm_sub_pd(yy, step);
            __m128d go = _mm_andnot_pd(_mm_cmplt_pd(dg, half), LIVE[h]);
            __m128d end = _mm_cmple_pd(_mm_and_pd(step, absmask), _mm_mul_pd(tol, yn));
            Y[h] = _mm_or_pd(_mm_and_pd(go, yn), _mm_andnot_pd(go, yy));
            DONE[h] = _mm_or_pd(DONE[h], _mm_and_pd(go, end));
            LIVE[h] = _mm_andnot_pd(end, go);
            still = _mm_or_pd(still, LIVE[h]);
        }
        any = _mm_movemask_pd(still) != 0;
    }
    for (int h = 0; h < NR; h++) {
        _mm_storeu_pd(y + 2 * h, Y[h]);
        int d = _mm_movemask_pd(DONE[h]);
        done[2 * h] = d & 1;
        done[2 * h + 1] = d >> 1 & 1;
    }
}
#endif

#if SAND_HAVE_AVX2_LANES
/* The same, four lanes a register, on a processor with AVX2 (chosen at
 * run time, sand_sim_alloc): the same operations, without FMA (not
 * enabled here: a fused multiply-add rounds once, not twice), so the
 * same bits as the SSE2 and scalar lanes (tests/test-jkr-roots.c). */
__attribute__((target("avx2"))) static void lanes_avx2(double y[SAND_ROOT_LANES], const double w[2 * SAND_ROOT_LANES],
                                                       const int live[SAND_ROOT_LANES], int done[SAND_ROOT_LANES])
{
    enum { NR = SAND_ROOT_LANES / 4 };
    const __m256d four = _mm256_set1_pd(4.0), c23 = _mm256_set1_pd(2.0 / 3.0), half = _mm256_set1_pd(0.5),
                  tol = _mm256_set1_pd(JKR_TOL),
                  absmask = _mm256_castsi256_pd(_mm256_set1_epi64x(0x7fffffffffffffffLL));
    __m256d Y[NR], W[NR], LIVE[NR], DONE[NR];
    int any = 0;
    for (int h = 0; h < NR; h++) {
        const int *lv = live + 4 * h;
        Y[h] = _mm256_loadu_pd(y + 4 * h);
        W[h] = _mm256_div_pd(_mm256_loadu_pd(w + 4 * h), _mm256_loadu_pd(w + SAND_ROOT_LANES + 4 * h));
        LIVE[h] = _mm256_castsi256_pd(
            _mm256_set_epi64x(-(long long)lv[3], -(long long)lv[2], -(long long)lv[1], -(long long)lv[0]));
        DONE[h] = _mm256_setzero_pd();
        any |= lv[0] | lv[1] | lv[2] | lv[3];
    }
    for (int it = 0; it < JKR_ITER && any; it++) {
        __m256d still = _mm256_setzero_pd();
        for (int h = 0; h < NR; h++) {
            __m256d yy = Y[h], y3 = _mm256_mul_pd(_mm256_mul_pd(yy, yy), yy);
            __m256d dg = _mm256_sub_pd(_mm256_mul_pd(four, y3), c23);
            __m256d g = _mm256_sub_pd(_mm256_sub_pd(_mm256_mul_pd(y3, yy), _mm256_mul_pd(c23, yy)), W[h]);
            __m256d step = _mm256_div_pd(g, dg), yn = _mm256_sub_pd(yy, step);
            __m256d go = _mm256_andnot_pd(_mm256_cmp_pd(dg, half, _CMP_LT_OQ), LIVE[h]);
            __m256d end = _mm256_cmp_pd(_mm256_and_pd(step, absmask), _mm256_mul_pd(tol, yn), _CMP_LE_OQ);
            Y[h] = _mm256_or_pd(_mm256_and_pd(go, yn), _mm256_andnot_pd(go, yy));
            DONE[h] = _mm256_or_pd(DONE[h], _mm256_and_pd(go, end));
            LIVE[h] = _mm256_andnot_pd(end, go);
            still = _mm256_or_pd(still, LIVE[h]);
        }
        any = _mm256_movemask_pd(still) != 0;
    }
    for (int h = 0; h < NR; h++) {
        _mm256_storeu_pd(y + 4 * h, Y[h]);
        int d = _mm256_movemask_pd(DONE[h]);
        for (int q = 0; q < 4; q++) done[4 * h + q] = d >> q & 1;
    }
}
#endif

int sand_root_lanes_best(void)
{
#if SAND_HAVE_AVX2_LANES
    if (__builtin_cpu_supports("avx2")) return SAND_LANES_AVX2;
#endif
#ifdef __SSE2__
    return SAND_LANES_SSE2;
#else
    return SAND_LANES_SCALAR;
#endif
}

/* jkr_radius_warm's search for up to SAND_ROOT_LANES contacts at once,
 * each lane taking the steps it would take alone; a lane whose search
 * would fall back is left to it (y = 0). */
static inline int roots(const sand_sim *sim, sim_pre *pre, size_t k, size_t m, int lanes)
{
    /* w[l] / w[SAND_ROOT_LANES + l]: jkr_w's quotient, taken in the lanes */
    double y[SAND_ROOT_LANES], w[2 * SAND_ROOT_LANES];
    int live[SAND_ROOT_LANES] = {0}, done[SAND_ROOT_LANES] = {0};
    for (int l = 0; l < SAND_ROOT_LANES; l++) {
        y[l] = 1.0;
        w[l] = 0.0;
        w[SAND_ROOT_LANES + l] = 1.0;
    }
    for (size_t l = 0; l < m; l++) {
        const sim_contact *c = &sim->c[k + l];
        const sand_pair *p = &c->pc->p;
        pre[k + l].y = 0.0;
        if (!(c->y > 0) || pre[k + l].delta < -p->delta_c) continue;
        y[l] = c->y;
        w[l] = jkr_w_num(p, pre[k + l].delta);
        w[SAND_ROOT_LANES + l] = jkr_w_den(p);
        live[l] = 1;
    }
    switch (lanes) {
#if SAND_HAVE_AVX2_LANES
    case SAND_LANES_AVX2: lanes_avx2(y, w, live, done); break;
#endif
#ifdef __SSE2__
    case SAND_LANES_SSE2: lanes_sse2(y, w, live, done); break;
#endif
    case SAND_LANES_SCALAR: lanes_scalar(y, w, live, done); break;
    default: return 0;
    }
    for (size_t l = 0; l < m; l++)
        if (done[l]) pre[k + l].y = y[l];
    return 1;
}

int sand_jkr_roots_lanes(const sand_sim *sim, sim_pre *pre, size_t k, size_t m, int lanes)
{
    return roots(sim, pre, k, m, lanes);
}

/* The engine's: the lanes chosen for the processor (sand_sim_alloc). */
void sand_jkr_roots(const sand_sim *sim, sim_pre *pre, size_t k, size_t m) { (void)roots(sim, pre, k, m, sim->lanes); }

/* F(a) of PD08 eq. 13: F = 4 F_c ((a/a0)^3 - (a/a0)^(3/2)) = 4 F_c y^3 (y^3 - 1),
 * y^2 = a/a0. The potential is evaluated only when asked (normal_pot). */
static double normal_force(const sand_sim *sim, sim_contact *c, double delta)
{
    const sand_pair *p = &c->pc->p;
    double a;
    const sim_pre *q = sim->npre && (size_t)(c - sim->c) < sim->npre ? &sim->pre[c - sim->c] : NULL;
    if (q && q->y > 0 && q->delta == delta) {   /* found beforehand (sand_jkr_roots) */
        c->y = q->y;
        a = p->a0 * c->y * c->y;
    } else
        a = jkr_radius_warm(p, delta, &c->y);
    double y3 = c->y * c->y * c->y;
    c->pub.a = a;
    c->pub.F_n = 4.0 * p->Fc * y3 * (y3 - 1.0);
    return c->pub.F_n;
}

/* V(a) = U(a) - U(a_touch) at the last evaluation's radius
 * (sand_jkr_contact_energy). */
static double normal_pot(const sim_contact *c)
{
    return c->pub.a > 0 ? sand_jkr_potential(&c->pc->p, c->pub.a) - c->pc->U_touch : 0.0;
}

static double normal_pot_break(const sim_contact *c) { return c->pc->E_hyst; }

/* Near touch (the step's overlap change exceeds the smaller overlap), the
 * JKR force curves over a step (Hertz-like F'' ~ delta^-1/2 for a fast
 * impact): the trapezoid work Verlet does there is off by ~0.1 F(h) h,
 * h = |d delta|. The touch fix makes the entering step exact; without the
 * same on the way out a fast impact gained up to 1 % (e = 1.009 at
 * 100 m/s). So such a step is made exact too. */
static int normal_exact(double delta_prev, double delta) { return sand_near_touch(delta_prev, delta); }

const sim_channel sand_channel_normal = {
    .info = {.name = "normal", .bit = SAND_CH_NORMAL,
             .doc = "JKR normal force on the stable branch, breaking at -delta_c (PD08 eq. 13, DT97)",
             .has_pot = 1, .event = SAND_EV_NONE},
    .pair = normal_pair,
    .normal = normal_force,
    .pot = normal_pot,
    .pot_break = normal_pot_break,
    .exact = normal_exact,
};
