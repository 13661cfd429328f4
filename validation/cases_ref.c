/* cases_ref.c — cases against the CVODE reference solver (reference/). */
#include "config.h"
#include <math.h>
#include "val.h"

double val_vcrit_ref(const sand_pair *p, double h_asp, double yield, double damp_c);

double val_vcrit_ref(const sand_pair *p, double h_asp, double yield, double damp_c)
{
    (void)p; (void)h_asp; (void)yield; (void)damp_c;
    return NAN;
}

const val_case val_cases_ref[] = {
    {NULL, 0, NULL},
};
