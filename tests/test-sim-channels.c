/* test-sim-channels.c — the channel table: each row's description agrees
 * with the physics it fills in (sim_channel.h), the names and event kinds
 * are found both ways, the series columns it generates are those
 * series.csv has always had, and a channel's parameters are set, checked
 * and refused by their descriptions. */
#include "config.h"
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "sand.h"
#include "sim_channel.h"
#include "tap.h"
#include "must.h"

int main(void)
{
    /* 1-6: every row against its functions. */
    int bits = 1, slots = 1, events = 1, names = 1, params = 1, kinds = 1;
    for (int k = 0; k < SAND_NCHANNELS; k++) {
        const sim_channel *ch = sand_channel_rows[k];
        const sand_channel_info *in = sand_channel(k);
        if (in != &ch->info || in->bit != 1u << k) bits = 0;
        int diss = ch->slip || ch->touch_loss || (ch->normal && !ch->pot);
        if (in->has_pot != (ch->pot != NULL) || in->has_diss != diss) {
            slots = 0;
            tap_diag("%s: has_pot %d, has_diss %d do not match its functions", in->name, in->has_pot,
                     in->has_diss);
        }
        /* A spring slips (events every step of an episode); a touch loss
         * is one event; a normal force has none. */
        int want_event = ch->slip || ch->touch_loss;
        if ((in->event != SAND_EV_NONE) != want_event || in->event_slips != (ch->slip != NULL)) events = 0;
        if (ch->slip && !(ch->spring && ch->force && ch->pot)) events = 0;
        if (sand_channel_find(in->name) != k) names = 0;
        if (in->event != SAND_EV_NONE &&
            (strcmp(sand_event_kind_name(in->event), in->name) || sand_event_kind_find(in->name) != in->event))
            kinds = 0;
        if (in->nparams > SIM_MAX_PARAMS) params = 0;
        for (int j = 0; j < in->nparams; j++) {
            const sand_channel_param *p = &in->params[j];
            double d = p->def;
            if (!isnan(d) && ((p->min_incl ? d < p->min : d <= p->min) || (p->max_incl ? d > p->max : d >= p->max)))
                params = 0;
        }
    }
    tap_ok(bits, "each row is sand_channel(k), with the bit 1 << k (SAND_CH_ALL = 0x%x)", SAND_CH_ALL);
    tap_ok(slots, "has_pot: the row has a potential; has_diss: it slips, loses at touch or is a force without one");
    tap_ok(events, "events: a spring slips (with its spring, force and potential), a touch loss is one event");
    tap_ok(names && sand_channel_find("nonexistent") < 0 && !sand_channel(SAND_NCHANNELS) && !sand_channel(-1),
           "names found both ways; beyond the table: none");
    tap_ok(kinds && !strcmp(sand_event_kind_name(SAND_EV_MADE), "made") &&
               !strcmp(sand_event_kind_name(SAND_EV_BROKEN), "broken") &&
               !strcmp(sand_event_kind_name(SAND_EV_SAMPLE), "sample") && !sand_event_kind_name(SAND_EV_NONE) &&
               sand_event_kind_find("sample") == SAND_EV_SAMPLE && sand_event_kind_find("nope") == SAND_EV_NONE,
           "event kinds: made, broken, sample and each channel's events by the channel's name");
    tap_ok(params, "every parameter's default lies in its range (at most %d per channel)", SIM_MAX_PARAMS);

    /* 7: the series columns, in the order series.csv has had them (W_box_erg
     * came with the shrinking box, issue 14). */
    static const char *const cols[] = {
        "E_kin_trans_erg", "E_kin_rot_erg", "E_pot_normal_erg", "E_pot_roll_erg", "E_pot_slide_erg",
        "E_pot_twist_erg", "E_diss_break_erg", "E_diss_roll_erg", "E_diss_slide_erg", "E_diss_twist_erg",
        "E_diss_asperity_erg", "E_diss_damping_erg", "W_walls_erg", "W_external_erg", "W_box_erg", "E_total_erg"};
    sand_energy e;
    memset(&e, 0, sizeof e);
    e.kin_rot = 1;
    e.pot[SAND_CHANNEL_SLIDE] = 2;
    e.diss[SAND_CHANNEL_DAMPING] = 3;
    e.total = 4;
    sand_energy_term t[SAND_ENERGY_TERMS_MAX];
    int nt = sand_energy_terms(&e, t), same = nt == (int)(sizeof cols / sizeof *cols);
    for (int k = 0; same && k < nt; k++) same = !strcmp(t[k].name, cols[k]);
    tap_ok(same && t[1].value == 1 && t[4].value == 2 && t[11].value == 3 && t[15].value == 4,
           "energy terms: %d columns, named and ordered as series.csv's, with their values", nt);

    /* 8-13: parameters through the simulation. */
    sand_material silica;
    MUST(sand_material_preset("silica", &silica));
    sand_sim *s = MUST_PTR(sand_sim_alloc(&silica));
    tap_ok(sand_sim_channel_param(s, SAND_CHANNEL_DAMPING, "removed") == 0.95 &&
               sand_sim_channel_param(s, SAND_CHANNEL_DAMPING, "periods") == 100 &&
               isnan(sand_sim_channel_param(s, SAND_CHANNEL_ASPERITY, "yield")) &&
               isnan(sand_sim_channel_param(s, SAND_CHANNEL_NORMAL, "h")),
           "defaults from the rows: damping removes 0.95 in 100 periods; the yield is the material's");
    int rc = sand_sim_set_channel_param(s, SAND_CHANNEL_DAMPING, "removed", 1.5);
    tap_ok(rc == SAND_EINVAL && strstr(sand_errmsg(), "channels.damping.removed") && strstr(sand_errmsg(), "(0, 1)"),
           "out of range: refused, naming the field and its range: %s", sand_errmsg());
    rc = sand_sim_set_channel_param(s, SAND_CHANNEL_ASPERITY, "hh", 1e-7);
    tap_ok(rc == SAND_EINVAL && strstr(sand_errmsg(), "no parameter 'hh'"), "unknown name: %s", sand_errmsg());
    rc = sand_sim_set_asperity(s, 3.3e-7, -1);
    tap_ok(rc == SAND_EINVAL && sand_sim_channel_param(s, SAND_CHANNEL_ASPERITY, "h") == 0,
           "sand_sim_set_asperity sets both or neither: %s", sand_errmsg());
    MUST(sand_sim_set_asperity(s, 3.3e-7, 1e10));
    MUST(sand_sim_set_damping(s, 2e-5));
    tap_ok(sand_sim_channel_param(s, SAND_CHANNEL_ASPERITY, "h") == 3.3e-7 &&
               sand_sim_channel_param(s, SAND_CHANNEL_ASPERITY, "yield") == 1e10 &&
               sand_sim_channel_param(s, SAND_CHANNEL_DAMPING, "c") == 2e-5,
           "the setters store what the channel reads");
    double x0[3] = {0, 0, 0}, x1[3] = {1.19e-4, 0, 0};
    MUST_INDEX(sand_sim_add_grain(s, x0, NULL, NULL, 0.6e-4));
    MUST_INDEX(sand_sim_add_grain(s, x1, NULL, NULL, 0.6e-4));
    MUST(sand_sim_set_channels(s, SAND_CH_NORMAL | SAND_CH_DAMPING));
    MUST(sand_sim_prepare(s));
    rc = sand_sim_set_channel_param(s, SAND_CHANNEL_DAMPING, "c", 1e-5);
    tap_ok(rc == SAND_EINVAL && sand_sim_pair_damping(s, 0, 1, 0) == 2e-5,
           "frozen once prepared; the pair uses the constant given (%g g/s)", sand_sim_pair_damping(s, 0, 1, 0));
    sand_sim_free(s);
    return tap_done();
}
