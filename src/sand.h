/* sand.h — the one public header of libsand.
 *
 * Soft Aggregate Numerical Dynamics: micron-sized dust grains held together
 * by JKR adhesion (Paszun & Dominik 2008, A&A 484, 859; "PD08" below, with its
 * display equations numbered in order as in ../shared/paper; Dominik & Tielens 1997, ApJ 480, 647, "DT97";
 * Wada et al. 2007, ApJ 661, 320, "W07").
 *
 * Units are cgs throughout: cm, g, s, dyn, erg.
 */
#ifndef SAND_H
#define SAND_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ------------------------------------------------------------------ */
/* Errors (GSL style: every fallible call returns one of these).      */

enum {
    SAND_OK = 0,
    SAND_EINVAL = 1,   /* an argument or input field is out of range */
    SAND_ENOMEM = 2,
    SAND_EIO = 3,      /* a file could not be read or written */
    SAND_ENOCONV = 4,  /* an iteration did not converge */
    SAND_EUNSTABLE = 5 /* a run went unstable (NaN, energy blow-up) */
};

/* The message of the last error in this thread: names the field. */
const char *sand_errmsg(void);
/* Set the message (printf style) and return code. */
int sand_error(int code, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));

/* ------------------------------------------------------------------ */
/* Materials (material.c).                                             */

typedef struct sand_material {
    char name[32];
    double E;       /* Young's modulus [dyn/cm^2] */
    double nu;      /* Poisson's ratio, in (-1, 0.5) */
    double gamma;   /* surface energy per surface [erg/cm^2] */
    double rho;     /* density [g/cm^3] */
    double xi_crit; /* critical rolling displacement [cm] */
    double yield;   /* yield strength for the asperity model [dyn/cm^2] */
} sand_material;

/* Fill *m with a preset: "silica" (PD08 table 1) or "ice" (DT97). */
int sand_material_preset(const char *name, sand_material *m);
/* Check every field; on failure the message names the field. */
int sand_material_check(const sand_material *m);
/* The preset names, NULL-terminated. */
extern const char *const sand_material_presets[];

/* Radius of a flat wall (PD08: the limit R2 -> inf, m2 -> inf). */
#define SAND_FLAT (__builtin_inf())

/* Rolling-spring conventions (see material.c):
 *   SAND_ROLL_WADA   k_r = 4 F_c / R  with xi = R (n1 + n2)  (W07 eq. 25),
 *                    which for equal grains is 12 pi gamma and gives
 *                    PD08 eq. 2, e_roll = 6 pi gamma xi_crit^2 = k_r xi^2/2;
 *   SAND_ROLL_PAPER  k   = 6 pi gamma  (PD08 eqs. 30-31, DT95), the spring
 *                    PD08 uses for the rolling sound speed. */
typedef enum { SAND_ROLL_WADA = 0, SAND_ROLL_PAPER = 1 } sand_roll_convention;

/* Twisting-stiffness conventions: both k_t = 16/3 G a0^3 (Johnson 1985,
 * torsion of a bonded circular contact), differing in the shear modulus:
 *   SAND_TWIST_WADA     G = G* with 1/G* = (2-nu1)/G1 + (2-nu2)/G2 (W07),
 *   SAND_TWIST_JOHNSON  G = (1/G1 + 1/G2)^-1, larger by a factor (2 - nu). */
typedef enum { SAND_TWIST_WADA = 0, SAND_TWIST_JOHNSON = 1 } sand_twist_convention;

/* Constants derived for one pair of grains of one material, or a grain and
 * a flat wall (r2 = SAND_FLAT). */
typedef struct sand_pair {
    sand_material mat;
    double r1, r2;     /* radii [cm] */
    double m1, m2;     /* masses [g] (m2 = inf for a flat) */
    double R;          /* reduced radius [cm] */
    double mu;         /* reduced mass [g] */
    double Estar;      /* reduced Young's modulus [dyn/cm^2] (PD08 eq. 3) */
    double Gstar;      /* reduced shear modulus, W07 (2 - nu) form */
    double Fc;         /* pull-off force 3 pi gamma R [dyn] (PD08 eq. 1) */
    double a0;         /* equilibrium contact radius [cm] (PD08 eq. 5) */
    double delta0;     /* equilibrium overlap a0^2/(3R) [cm] */
    double delta_c;    /* breaking overlap (the contact breaks at -delta_c) */
    double k_n;        /* normal spring constant [dyn/cm] (PD08 eq. 24) */
    double period;     /* small-amplitude period 2 pi sqrt(mu/k_n) [s] */
    double k_roll;     /* rolling spring, W07 convention [dyn/cm] */
    double k_roll_paper; /* rolling spring, PD08 convention 6 pi gamma */
    double xi_roll;    /* critical rolling displacement [cm] */
    double k_slide;    /* sliding spring 8 a0 G* [dyn/cm] (W07) */
    double xi_slide;   /* critical sliding displacement [cm] (W07) */
    double k_twist;    /* twisting spring [dyn cm/rad] */
    double phi_twist;  /* critical twisting angle [rad] (W07) */
    double E_roll;     /* energy to roll by pi/2: 6 pi^2 gamma R xi_crit (DT97) */
    double E_break;    /* energy to break from equilibrium (a0 -> -delta_c) */
    double E_hyst;     /* energy lost in one make/break cycle (-delta_c..0) */
    double v_crit_eq3;   /* PD08 eq. 3 as printed [cm/s] */
    double v_crit;       /* energy balance sqrt(2 E_hyst / mu) [cm/s] */
} sand_pair;

/* Derive every constant; r2 = SAND_FLAT for a flat wall. */
int sand_pair_init(sand_pair *p, const sand_material *m, double r1, double r2);
int sand_pair_init_twist(sand_pair *p, const sand_material *m, double r1,
                         double r2, sand_twist_convention twist);

/* Sound speed of a chain of n equal grains (PD08 eq. 28; n = INFINITY for
 * an infinite chain) with the normal spring k_n, or the rolling spring in
 * the given convention (PD08 eq. 32 uses SAND_ROLL_PAPER). Grain 1 of p. */
double sand_chain_sound_speed(const sand_pair *p, double n);
double sand_chain_sound_speed_roll(const sand_pair *p, double n,
                                   sand_roll_convention conv);

/* Linear damping constant c [g/s] for F = -c v_z (PD08 eq. 11) that
 * removes the fraction `removed` of the vibration energy in n_periods
 * small-amplitude periods: E(t) = E0 exp(-c t / mu). */
double sand_pair_damping(const sand_pair *p, double removed, double n_periods);

/* ------------------------------------------------------------------ */
/* The JKR normal law (jkr.c). x = a/a0 throughout; delta > 0 is        */
/* compression.                                                         */

double sand_jkr_delta(const sand_pair *p, double a);      /* PD08 eq. 15 */
double sand_jkr_force(const sand_pair *p, double a);      /* PD08 eq. 13 */
double sand_jkr_potential(const sand_pair *p, double a);  /* PD08 eq. 16, U(0)=0 */
/* d delta / d a, and dF / d delta along the curve. */
double sand_jkr_ddelta_da(const sand_pair *p, double a);
double sand_jkr_stiffness(const sand_pair *p, double a);
/* The contact radius on the stable branch for delta >= -delta_c
 * (returns SAND_EINVAL for delta < -delta_c). */
int sand_jkr_radius(const sand_pair *p, double delta, double *a);
/* Contact radius on the stable branch at touch (delta = 0) and at break. */
double sand_jkr_radius_touch(const sand_pair *p);
double sand_jkr_radius_break(const sand_pair *p);
/* Elastic energy of a contact relative to the moment it formed at
 * delta = 0: V(a) = U(a) - U(a_touch). Continuous through contact. */
double sand_jkr_contact_energy(const sand_pair *p, double a);
/* Pressure at radius r in a contact of radius a (PD08 eq. 4, DT96). */
double sand_jkr_pressure(const sand_pair *p, double a, double r);
/* Contact radius under a load F (PD08 eq. 6, JKR 1971). */
double sand_jkr_radius_load(const sand_pair *p, double F);

/* ------------------------------------------------------------------ */
/* Asperity dissipation at first contact (plastic.c; PD08 eqs. 7-10).  */
/* h_asp: deformed volume per unit area [cm] — the one calibrated        */
/* parameter; yield: the material's yield strength [dyn/cm^2].           */

/* Equivalent impact force (PD08 eq. 9, Tsai et al. 1990). */
double sand_asperity_force(const sand_pair *p, double E_kin);
/* Maximum contact radius for that force (PD08 eq. 8). */
double sand_asperity_radius(const sand_pair *p, double E_kin);
/* Energy dissipated: Y h_asp pi a_max^2 (PD08 eqs. 7, 10); not capped. */
double sand_asperity_energy(const sand_pair *p, double h_asp, double yield,
                            double E_kin);
/* Area fraction covered by hemispherical asperities of radius r_asp for
 * a given h_asp: h = (2/3) r_asp * fraction (PD08 eq. 10). */
double sand_asperity_area_fraction(double h_asp, double r_asp);
/* Critical sticking velocity from the energy balance with the asperity
 * loss: the largest v with E_kin - min(E_asp, E_kin) <= E_hyst. */
int sand_pair_vcrit_asperity(const sand_pair *p, double h_asp, double yield,
                             double *v);

/* ================================================================== */
/* Simulation: grains, contacts, walls, channels, integrator, events   */
/* (sim.c, contact.c, integrate.c, cells.c).                           */
/* == end simulation == */

/* ================================================================== */
/* Scene builders (build.c): geometry only, as arrays of positions.    */
/* No velocities, no contacts: the simulation takes the positions.      */

/* Pseudo-random numbers for every builder (build_rng.c), independent
 * of libc: xoshiro256** 1.0 (Blackman & Vigna 2018), its state filled
 * from the 64-bit seed by splitmix64 (Steele, Lea & Flood 2014). */
typedef struct sand_rng {
    uint64_t s[4];
} sand_rng;
void sand_rng_seed(sand_rng *g, uint64_t seed);
uint64_t sand_rng_next(sand_rng *g);
/* Uniform in [0, 1) with 53 random bits. */
double sand_rng_uniform(sand_rng *g);
/* A unit vector uniform on the sphere. */
void sand_rng_direction(sand_rng *g, double u[3]);

/* A growable set of spheres: centres x[i] [cm] and radii r[i] [cm], and
 * the seed they were built from (0 for deterministic builders). */
typedef struct sand_grains {
    size_t n, cap;
    double (*x)[3];
    double *r;
    uint64_t seed;
} sand_grains;

void sand_grains_init(sand_grains *g);   /* empty set */
void sand_grains_free(sand_grains *g);   /* frees and empties */
int sand_grains_add(sand_grains *g, const double x[3], double r);
/* Mean of the centres (equal weights) into c. */
void sand_grains_centroid(const sand_grains *g, double c[3]);

/* Every builder below empties *g first, and on error leaves it empty.
 * "Equilibrium distance" is r_i + r_j - delta0 (JKR equilibrium of the
 * pair, sand_pair_init) for the material m. */

/* Grain 1 (r1) at the origin, grain 2 (r2) at (r1 + r2 + gap, b, 0):
 * surface gap `gap` along x and impact parameter b along y, for grain 2
 * moving along -x. r2 = SAND_FLAT: only grain 1 is stored, at
 * (r1 + gap, b, 0), the flat wall being the plane x = 0. */
int sand_build_pair(sand_grains *g, double r1, double r2, double gap,
                    double b);
/* n grains of radius r along +x from the origin, neighbours at the
 * equilibrium distance 2r - delta0. */
int sand_build_chain(sand_grains *g, const sand_material *m, double r,
                     size_t n);
/* Ballistic particle-cluster aggregate of n grains of radius r (PD08
 * sect. 3.1.1): grains arrive one by one on straight lines of uniformly
 * random direction (= a randomly oriented target) at an impact parameter
 * uniform over the disc that covers the aggregate, and stick where they
 * first reach the equilibrium distance of a grain (no restructuring).
 * The first grain sits at the origin. BPCA is the same aggregate. */
int sand_build_pca(sand_grains *g, const sand_material *m, double r,
                   size_t n, uint64_t seed);
#define sand_build_bpca sand_build_pca
/* Random ballistic deposition: n grains dropped along -z from (x, y)
 * uniform in the square [0, side)^2 (NOT periodic: the square has open
 * edges), each sticking at the equilibrium distance of the first grain
 * it reaches. substrate = 0: the first grain sits at (side/2, side/2, r)
 * and a drop that misses the cake is drawn again (one connected cake).
 * substrate = 1: a drop that misses sticks to the flat floor z = 0 at
 * its equilibrium height r - delta0(grain, flat). */
int sand_build_rbd(sand_grains *g, const sand_material *m, double r,
                   size_t n, double side, int substrate, uint64_t seed);
/* Cubic close packing (fcc) of nx*ny*nz cubic cells, 4 grains each,
 * nearest neighbours at 2r - delta0 (lattice constant sqrt(2)(2r-delta0)),
 * cell corner at the origin. seed != 0 turns the block by a uniformly
 * random rotation about its centre; seed = 0 keeps it axis-aligned. */
int sand_build_ccp(sand_grains *g, const sand_material *m, double r,
                   size_t nx, size_t ny, size_t nz, uint64_t seed);

/* A cylinder: centre c (mid-height), axis (any length, normalised on
 * use), diameter and height [cm]. */
typedef struct sand_cylinder {
    double c[3];
    double axis[3];
    double diameter, height;
} sand_cylinder;
/* Keep the grains whose centres lie inside the cylinder (PD08 3.1.1:
 * "removing all grains outside of the desired contour"). */
int sand_grains_cut_cylinder(sand_grains *g, const sand_cylinder *cyl);
/* Filling factor: grain volume inside / cylinder volume.
 * exact = 0: whole grains whose centres lie inside (the paper's count:
 *   291 grains of 0.6 um in its cake give 0.146);
 * exact = 1: the volume of each sphere that lies inside the cylinder,
 *   by quadrature over slices (partial grains counted in part).
 * In both the small lenses where grains overlap by delta0 count twice. */
int sand_grains_filling_factor(const sand_grains *g,
                               const sand_cylinder *cyl, int exact,
                               double *phi);
/* == end builders == */

/* ================================================================== */
/* Scenes and outputs (scene.c, output.c).                             */
/* == end scenes == */

/* The package version string. */
const char *sand_version(void);

#ifdef __cplusplus
}
#endif
#endif /* SAND_H */
