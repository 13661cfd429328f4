/* cases_ref.c — calls into the CVODE reference solver (reference/) used by
 * the validation cases. */
#include "config.h"
#include <math.h>
#include "val.h"
#include "val_models.h"

int val_ref_config(sandref_config *cfg, const sand_pair *p, double h_asp,
                   double yield, double damp_c)
{
    int rc = sandref_config_init(cfg, p);
    if (rc) return rc;
    cfg->h_asp = h_asp;
    cfg->yield = yield;
    cfg->damp_c = damp_c;
    return sandref_config_check(cfg);
}

double val_vcrit_ref(const sand_pair *p, double h_asp, double yield, double damp_c)
{
    sandref_config cfg;
    sandref_vcrit_result res;
    if (val_ref_config(&cfg, p, h_asp, yield, damp_c) || sandref_vcrit(&cfg, 1e-7, &res))
        return NAN;
    return res.v_crit;
}

double val_restitution_ref(const sand_pair *p, double h_asp, double yield,
                           double damp_c, double v)
{
    sandref_config cfg;
    sandref_result res;
    if (val_ref_config(&cfg, p, h_asp, yield, damp_c) || sandref_collide(&cfg, v, &res))
        return NAN;
    return res.e;
}

const val_case val_cases_ref[] = {
    {NULL, 0, NULL},
};
