/* test-obs-response.c — the response observer on motion known exactly:
 * free grains (no contacts) moving at constant speeds cross a displacement
 * threshold at t = threshold / speed, which the in-step interpolation must
 * find to round-off; the summary's slope, far-end mean and skip follow
 * from those times by hand. */
#include "config.h"
#include <math.h>
#include <string.h>
#include "sand.h"
#include "tap.h"

#define N 10

int main(void)
{
    tap_plan(11);
    sand_material m;
    sand_material_preset("silica", &m);
    double r = 0.6e-4, gap = 10 * r, T0 = 1e-9, thr = 1e-7;
    sand_sim *s = sand_sim_alloc(&m);
    if (!s || sand_sim_set_channels(s, SAND_CH_NORMAL)) tap_bail("set-up: %s", sand_errmsg());
    /* grain i at z = i gap + r above the plane z = 0, crossing thr at
     * t_i = (i + 1) T0: distance d_i = i gap from its near surface */
    for (int i = 0; i < N; i++) {
        double x[3] = {0, 0, i * gap + r}, v[3] = {thr / ((i + 1) * T0), 0, 0};
        if (sand_sim_add_grain(s, x, v, NULL, r) < 0) tap_bail("set-up: %s", sand_errmsg());
    }
    if (sand_sim_set_dt(s, 0.37 * T0) || sand_sim_prepare(s)) tap_bail("prepare: %s", sand_errmsg());
    sand_response_opts o = {.threshold = thr, .plane = 1, .origin = {0, 0, 0}, .normal = {0, 0, 2},
                            .skip = 2, .far_fraction = 0.3, .stop_when_all = 1};
    sand_response *R;
    if (sand_response_attach(s, &o, &R)) tap_bail("attach: %s", sand_errmsg());
    int rc = sand_sim_run(s, 1e3 * T0);
    tap_ok(rc == 0 && sand_sim_stopped(s), "the run stops once all responded at every threshold (t = %g s)",
           sand_sim_time(s));
    double worst = 0, worst_d = 0;
    for (int i = 0; i < N; i++) {
        worst = fmax(worst, fabs(sand_response_time(R, 1, (size_t)i) / ((i + 1) * T0) - 1));
        worst = fmax(worst, fabs(sand_response_time(R, 0, (size_t)i) / (0.1 * (i + 1) * T0) - 1));
        worst_d = fmax(worst_d, fabs(sand_response_distance(R, (size_t)i) - i * gap));
    }
    tap_ok(worst < 1e-12, "crossing times, interpolated within the step, to %.2g (dt = 0.37 T0)", worst);
    tap_ok(worst_d < 1e-12 * gap, "plane distances (normal normalised) to the near surface, to %.2g cm", worst_d);
    sand_response_summary q;
    if (sand_response_summarize(R, 1, &q)) tap_bail("summary: %s", sand_errmsg());
    /* d = gap (t / T0 - 1): the slope is gap / T0 whatever the skip */
    tap_close(q.slope, gap / T0, 1e-12, "slope of distance against time");
    tap_close(q.front, gap / T0, 1e-12, "front speed: inverse slope of time against distance");
    /* far end: the 3 farthest (0.3 of 10), speeds i gap / ((i + 1) T0) */
    double a = 0, b = 0;
    for (int i = N - 3; i < N; i++) {
        double c = i * gap / ((i + 1) * T0);
        a += c;
        b += c * c;
    }
    double mean = a / 3, sd = sqrt((b - a * a / 3) / 2);
    tap_ok(q.far_n == 3 && q.far_total == 3 && fabs(q.far_mean / mean - 1) < 1e-12 && fabs(q.far_sd / sd - 1) < 1e-9,
           "far end: %zu of %zu, mean %.9g (by hand %.9g), sd %.6g (%.6g)", q.far_n, q.far_total, q.far_mean, mean,
           q.far_sd, sd);
    tap_close(q.end_speed, (N - 1) * gap / (N * T0), 1e-12, "the farthest responder's distance / time");
    tap_close(q.far_from, (N - 3) * gap, 1e-12, "the far end starts at the 3rd farthest grain's distance");
    /* past the skip of 2: grains 2..9, speeds i/(i+1) gap/T0; the median of 8 */
    tap_close(q.median, 0.5 * (5.0 / 6 + 6.0 / 7) * gap / T0, 1e-12, "median speed past the skip");
    sand_response_opts bad = o;
    bad.threshold = 0;
    sand_response *R2 = NULL;
    tap_ok(sand_response_attach(s, &bad, &R2) == SAND_EINVAL && R2 == NULL && strstr(sand_errmsg(), "threshold"),
           "a zero threshold is refused: %s", sand_errmsg());
    /* A baseline twin: the same grains at half the speeds, stepped first.
     * Displacement from the twin is half the displacement: the crossings
     * come at twice the times. */
    sand_sim *sa = sand_sim_alloc(&m), *sb = sand_sim_alloc(&m);
    if (!sa || !sb || sand_sim_set_channels(sa, SAND_CH_NORMAL) || sand_sim_set_channels(sb, SAND_CH_NORMAL))
        tap_bail("set-up: %s", sand_errmsg());
    for (int i = 0; i < N; i++) {
        double x[3] = {0, 0, i * gap + r}, v[3] = {thr / ((i + 1) * T0), 0, 0}, vb[3] = {0.5 * v[0], 0, 0};
        if (sand_sim_add_grain(sa, x, v, NULL, r) < 0 || sand_sim_add_grain(sb, x, vb, NULL, r) < 0)
            tap_bail("set-up: %s", sand_errmsg());
    }
    if (sand_sim_set_dt(sa, 0.37 * T0) || sand_sim_set_dt(sb, 0.37 * T0) || sand_sim_prepare(sa) || sand_sim_prepare(sb))
        tap_bail("prepare: %s", sand_errmsg());
    sand_response_opts ob = o;
    ob.baseline = sb;
    ob.stop_when_all = 0;
    sand_response *Rb;
    if (sand_response_attach(sa, &ob, &Rb)) tap_bail("attach: %s", sand_errmsg());
    while (sand_sim_time(sa) < 2.5 * N * T0)
        if (sand_sim_step(sb) || sand_sim_step(sa)) tap_bail("step: %s", sand_errmsg());
    worst = 0;
    for (int i = 0; i < N; i++) worst = fmax(worst, fabs(sand_response_time(Rb, 1, (size_t)i) / (2 * (i + 1) * T0) - 1));
    tap_ok(worst < 1e-12, "from a baseline twin at half the speed: crossings at twice the times, to %.2g", worst);
    sand_sim_free(sa);
    sand_sim_free(sb);
    sand_response_free(Rb);
    sand_sim_free(s);
    sand_response_free(R);
    return tap_done();
}
