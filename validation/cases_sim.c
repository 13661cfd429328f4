/* cases_sim.c — cases run with the simulator (libsand). */
#include "config.h"
#include <math.h>
#include "val.h"

double val_vcrit_sim(const sand_pair *p, double h_asp, double yield, int damping, double spp);

double val_vcrit_sim(const sand_pair *p, double h_asp, double yield, int damping, double spp)
{
    (void)p; (void)h_asp; (void)yield; (void)damping; (void)spp;
    return NAN;
}

const val_case val_cases_sim[] = {
    {NULL, 0, NULL},
};
