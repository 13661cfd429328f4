/* calib.h — calibration of the asperity parameter h_asp (deformed volume
 * per unit area, PD08 eq. 10) against measured sticking velocities. */
#ifndef SAND_CALIB_H
#define SAND_CALIB_H

#include <stddef.h>
#include "sand.h"

/* One measured critical sticking velocity. */
typedef struct calib_point {
    double r;          /* grain radius [cm] */
    double v, sigma;   /* v_crit and its 1-sigma error [cm/s] */
    int flat;          /* 1: grain on a flat target; 0: two equal grains */
    char material[32];
    char source[96];
} calib_point;

/* Read a CSV (columns radius_um, v_crit_m_s, sigma_m_s, target, material,
 * source; '#' starts a comment). Errors name file:line and the field.
 * *pts is malloc'd; free() it. */
int calib_load(const char *path, calib_point **pts, size_t *n);

/* The model: v_crit from the energy balance with the asperity loss at
 * first contact (foundation, sand_pair_vcrit_asperity), at yield Y. */
int calib_vcrit(const calib_point *pt, double Y, double h, double *v);

/* The h that makes the model's v_crit equal pt->v (root find). */
int calib_root(const calib_point *pt, double Y, double *h);

typedef struct calib_fit {
    double h;          /* best h_asp [cm] */
    double sigma_h;    /* 1-sigma from the covariance, errors as given */
    double chi2;
    int dof;
    double sigma_h_scaled; /* sigma_h sqrt(chi2/dof) (dof > 0), else NAN */
    int iterations;
} calib_fit;

/* Weighted least squares over n >= 1 points (GSL multifit_nlinear). */
int calib_fit_lsq(const calib_point *pts, size_t n, double Y, calib_fit *fit);

/* The equivalent area fraction of hemispherical asperities of radius
 * r_asp: h = (2/3) r_asp f (PD08 eq. 10). */
double calib_area_fraction(double h, double r_asp);

#endif
