/* sim_state.c — the simulation's state between two steps, written to a
 * checkpoint or read back into a simulation that the same scene built
 * and prepared (checkpoint.h). Everything a step reads is here, bit for
 * bit and in its internal order (grains in their spatial order, contacts
 * in their array order, the neighbour lists as built, the positions at
 * the last build that decide the next rebuild), so that the steps after a
 * restore are those the run would have taken. Derived at prepare and
 * checked equal rather than read: the pair table, the time step, the
 * neighbour skin; the periodic axes and origin, settings (the lengths
 * are state: a box may shrink). Scratch (the spatial sort,
 * the cell grid, the turn of each grain over a drift) and the step's
 * queues (fixes, events: empty between steps) are not state. The engine draws no random numbers. */
#include "config.h"
#include <stdlib.h>
#include <string.h>
#include "checkpoint.h"
#include "sim_internal.h"
#include "util_grow.h"

/* Grow the parallel arrays of a neighbour list to n on reading. */
static int list_room(sand_ckpt *k, size_t **idx, long **con, size_t *cap, size_t n)
{
    if (!k->reading) return SAND_OK;
    void **const p[2] = {(void **)idx, (void **)con};
    const size_t size[2] = {sizeof **idx, sizeof **con};
    return sand_grow_arrays(cap, n ? n : 1, 2, p, size);
}

int sand_sim_state_io(sand_sim *s, sand_ckpt *k)
{
    int rc;
    if (!s->prepared || s->nfix || s->nev)
        return sand_error(SAND_EINVAL, "checkpoint: the simulation is not between two steps");
    /* The scene's shape: the same grains, walls, radii and time step. */
    if ((rc = sand_ckpt_same(k, "grains", &s->n, sizeof s->n, 1, "the number of grains")) ||
        (rc = sand_ckpt_same(k, "walls", &s->nw, sizeof s->nw, 1, "the number of walls")) ||
        (rc = sand_ckpt_same(k, "radii", s->type_r, sizeof *s->type_r, (size_t)s->ntypes, "the grain radii")) ||
        (rc = sand_ckpt_same(k, "dt", &s->dt, sizeof s->dt, 1, "the time step")) ||
        (rc = sand_ckpt_same(k, "skin", &s->skin, sizeof s->skin, 1, "the neighbour skin")) ||
        (rc = sand_ckpt_same(k, "periodic", &s->periodic, sizeof s->periodic, 1, "the periodic axes")) ||
        (rc = sand_ckpt_same(k, "strain_rate", &s->box_rate, sizeof s->box_rate, 1, "the box's strain rate")) ||
        (rc = sand_ckpt_same(k, "box_origin", s->box_lo, sizeof *s->box_lo, 3, "the periodic box's origin")) ||
(rc = sand_ckpt_same(k, "observers", &s->nobs, sizeof s->nobs, 1, "the observers")))
        return rc;
    size_t n = s->n, nw = s->nw;
    /* Grains, walls (a driven wall's mass, axis, force and travel with
     * them), time. */
    if ((rc = SAND_CKN(k, s->g, n)) || (rc = SAND_CKN(k, s->id, n)) || (rc = SAND_CKN(k, s->slot, n)) ||
        (rc = SAND_CKN(k, s->w, nw)) || (rc = SAND_CK(k, s->t)) || (rc = SAND_CK(k, s->step)) ||
        (rc = SAND_CK(k, s->stopped)) || (rc = SAND_CK(k, s->counts)))
        return rc;
    /* The box: its lengths shrink (sand_sim_set_strain_rate); the lengths
     * at the last build decide the next; the virial of the last
     * evaluation is the remap work's old end. */
    if ((rc = SAND_CKN(k, s->box_L, 3)) || (rc = SAND_CKN(k, s->box_L_built, 3)) || (rc = SAND_CKN(k, s->virial, 3)))
        return rc;
    int loads = s->load != NULL;
    if ((rc = SAND_CK(k, loads))) return rc;
    if (loads && k->reading && !s->load && !(s->load = calloc(s->cap ? s->cap : 1, sizeof *s->load)))
        return sand_error(SAND_ENOMEM, "out of memory (loads)");
    if (loads && (rc = SAND_CKN(k, s->load, n))) return rc;
    /* The energy bookkeeping. */
    if ((rc = SAND_CK(k, s->e)) || (rc = SAND_CK(k, s->E0)) || (rc = SAND_CK(k, s->have_E0))) return rc;
    /* Contacts: their pair constants are a pointer, set again from the
     * grains' types as contact_new sets them. */
    if ((rc = SAND_CK(k, s->nc)) ||
        (rc = sand_ckpt_array(k, "contacts", (void **)&s->c, &s->capc, sizeof *s->c, s->nc)))
        return rc;
    if (k->reading) s->gc_valid = 0;   /* the gather lists follow the contacts read */
    if (k->reading)
        for (size_t q = 0; q < s->nc; q++) {
            sim_contact *c = &s->c[q];
            int ti = s->g[c->i].type;
            c->pc = c->pub.j_is_wall ? &s->pgw[c->j * (size_t)s->ntypes + ti]
                                     : &s->pgg[(size_t)ti * s->ntypes + s->g[c->j].type];
        }
    /* The neighbour lists as built, and where the grains were then. */
    if ((rc = SAND_CKN(k, s->nb_start, n + 1)) || (rc = SAND_CK(k, s->nb_n)) ||
        (rc = list_room(k, &s->nb_j, &s->nb_c, &s->nb_cap, s->nb_n)) || (rc = SAND_CKN(k, s->nb_j, s->nb_n)) ||
        (rc = SAND_CKN(k, s->nb_c, s->nb_n)) || (rc = SAND_CKN(k, s->wnb_start, nw + 1)) ||
        (rc = SAND_CK(k, s->wnb_n)) || (rc = list_room(k, &s->wnb_i, &s->wnb_c, &s->wnb_cap, s->wnb_n)) ||
        (rc = SAND_CKN(k, s->wnb_i, s->wnb_n)) || (rc = SAND_CKN(k, s->wnb_c, s->wnb_n)) ||
        (rc = SAND_CKN(k, s->x_built, n)) || (rc = SAND_CKN(k, s->xw_built, nw)))
        return rc;
    if (k->reading) sand_open_collect(s);   /* the scan's open entries, of the lists read */
    /* The samplers' next times (the observers themselves are the caller's). */
    for (size_t o = 0; o < s->nobs; o++)
        if ((rc = sand_ckpt_same(k, "interval", &s->obs[o].interval, sizeof s->obs[o].interval, 1,
                                 "an observer's interval")) ||
            (rc = SAND_CK(k, s->obs[o].next)))
            return rc;
    return SAND_OK;
}
