/* val_chain.h — the pulse along a linear chain, run with the simulator. */
#ifndef SAND_VAL_CHAIN_H
#define SAND_VAL_CHAIN_H

#include <stdio.h>
#include "sand.h"

typedef struct val_chainres {
    double speed;      /* front speed, slope over grains 5..n-1 [cm/s] */
    double speed_end;  /* first-to-last distance / arrival time [cm/s] */
    double t_last, dt, cpu;
    unsigned long long steps;
    int rc;
    char msg[256];
} val_chainres;

/* n grains of radius r, the first pushed in by disp delta0; spp <= 0:
 * the default time step. pulse: CSV rows t,grain,displacement or NULL. */
int val_chain_run(const char *mat, double r, size_t n, double disp,
                  double spp, sand_integrator integ, FILE *pulse, val_chainres *out);
int val_chain_run_thr(const char *mat, double r, size_t n, double disp,
                      double spp, sand_integrator integ, double thr, FILE *pulse,
                      val_chainres *out);

#endif
