/* same_state.h — whether two runs of the engine are in the same state to
 * the bit: every grain (x, v, w, f, t), every contact's state, the
 * energies and the counts (the tests that hold two paths of the step to
 * each other: test-fused, test-step-passes), stepped side by side. */
#ifndef SAND_TEST_SAME_STATE_H
#define SAND_TEST_SAME_STATE_H

#include <stdio.h>
#include <string.h>
#include "sim_internal.h"
#include "must.h"

/* Whether two runs' states are the same to the bit. */
static int same_state(const sand_sim *a, const sand_sim *b, char *why, size_t len)
{
    if (a->n != b->n || a->nc != b->nc) {
        snprintf(why, len, "grains %zu / %zu, contacts %zu / %zu", a->n, b->n, a->nc, b->nc);
        return 0;
    }
    for (size_t i = 0; i < a->n; i++)
        if (memcmp(a->g[i].x, b->g[i].x, sizeof a->g[i].x) || memcmp(a->g[i].v, b->g[i].v, sizeof a->g[i].v) ||
            memcmp(a->g[i].w, b->g[i].w, sizeof a->g[i].w) || memcmp(a->g[i].f, b->g[i].f, sizeof a->g[i].f) ||
            memcmp(a->g[i].t, b->g[i].t, sizeof a->g[i].t)) {
            snprintf(why, len, "grain %zu", a->id[i]);
            return 0;
        }
    for (size_t k = 0; k < a->nc; k++) {
        const sim_contact *p = &a->c[k], *q = &b->c[k];
        if (memcmp(&p->pub, &q->pub, sizeof p->pub) || p->delta_prev != q->delta_prev || p->y != q->y ||
            p->phi_prev != q->phi_prev || memcmp(p->fn, q->fn, sizeof p->fn)) {
            snprintf(why, len, "contact %zu (%zu-%zu)", k, p->pub.i, p->pub.j);
            return 0;
        }
    }
    sand_energy ea, eb;
    sand_sim_energy(a, &ea);
    sand_sim_energy(b, &eb);
    if (memcmp(&ea, &eb, sizeof ea)) {
        snprintf(why, len, "energies (total %.17g / %.17g)", ea.total, eb.total);
        return 0;
    }
    if (memcmp(&a->counts, &b->counts, sizeof a->counts)) {
        snprintf(why, len, "counts");
        return 0;
    }
    snprintf(why, len, "same");
    return 1;
}

/* Both runs stepped `steps` times, compared every `every` steps and at
 * the last (why: the first difference, or "same"). */
static int steps_same(sand_sim *a, sand_sim *b, uint64_t steps, uint64_t every, char *why, size_t len)
{
    int same = 1;
    snprintf(why, len, "same");
    for (uint64_t k = 0; k < steps && same; k++) {
        MUST(sand_sim_step(a));
        MUST(sand_sim_step(b));
        if (k % every == 0 || k + 1 == steps) same = same_state(a, b, why, len);
    }
    return same;
}

#endif
