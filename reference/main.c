/* main.c — sand-ref: the command line of the reference solver. */
#include "config.h"
#include <errno.h>
#include <stdarg.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include "sandref.h"

static const char *usage_text =
"Usage: sand-ref MODE [OPTIONS]\n"
"   or: sand-ref --help | --version\n"
"\n"
"Reference solver: the head-on collision of two spheres (or a sphere and a\n"
"flat) along the line of centres, JKR contact, integrated with CVODE.\n"
"Units are cgs: cm, g, s, dyn, erg. Each option at most once.\n"
"\n"
"Modes:\n"
"  collide       one impact at --v: outcome, rebound, energies, events\n"
"  vcrit         critical sticking velocity by bisection on the outcome\n"
"  restitution   e(v) over --v-min..--v-max, CSV\n"
"  vibrate       release at rest from delta0 + amplitude: period, energy decay\n"
"\n"
"Material (preset, then field overrides):\n"
"  --material NAME      silica (default) or ice\n"
"  --E VALUE            Young's modulus [dyn/cm^2], in [1e4, 1e14]\n"
"  --nu VALUE           Poisson's ratio, in [-0.9, 0.5)\n"
"  --gamma VALUE        surface energy [erg/cm^2], in [1e-2, 1e4]\n"
"  --rho VALUE          density [g/cm^3], in [1e-3, 100]\n"
"Geometry:\n"
"  --r1 CM              radius of grain 1 [cm], in [1e-7, 10] (default 6e-5)\n"
"  --r2 CM              radius of grain 2 [cm], in [1e-7, 10] (default: equal to r1)\n"
"  --flat               grain 2 is a flat wall (R2, m2 -> infinity)\n"
"  The JKR model needs a contact small beside the reduced radius R: a pair\n"
"  whose contact at rest compresses it beyond R/4 is refused, and so is a run\n"
"  whose compression passes R/4 (the message gives the highest speed within).\n"
"Dissipation:\n"
"  --h-asp CM           asperity volume deformed per unit area [cm], in [0, 1e-3]\n"
"                       (default 0: off)\n"
"  --yield VALUE        yield strength for the asperities [dyn/cm^2], > 0, with\n"
"                       --h-asp (default: the material's, 1.04e9 for silica)\n"
"  --damp C             normal damping constant, F = -C v [g/s], from 0 (default:\n"
"                       off) up to the critical damping 2 sqrt(mu k_n) of the pair\n"
"  --damp-fraction F    or: remove the fraction F (0 < F < 1) of the vibration\n"
"  --damp-periods N       energy in N small-amplitude periods (default N = 100,\n"
"                         at most 1e9; only with --damp-fraction)\n"
"Integration:\n"
"  --rtol VALUE         CVODE relative tolerance, in [1e-14, 1e-3] (default 1e-10)\n"
"  --atol VALUE         absolute tolerance in units of the run's scales (overlap:\n"
"                       delta_c or the amplitude; speed: the largest speed the\n"
"                       run can reach or amplitude*omega; energy: the largest\n"
"                       kinetic one), in [0, 1e-3] (default 0: equal to rtol)\n"
"  --t-max S            time limit [s], 0 (default: automatic) or in [1e-20, 1e12]\n"
"  --gap CM             initial gap before touch [cm], at most 10 (default 0: delta0)\n"
"collide:\n"
"  --v CM/S             impact speed [cm/s], in [1e-10, 3e6] (required)\n"
"vcrit:\n"
"  --vtol VALUE         relative width of the final bracket, in [1e-12, 0.1]\n"
"                       (default 1e-6)\n"
"restitution:\n"
"  --v-min CM/S         lowest speed [cm/s], in [1e-10, 3e6] (default 0.1 x the\n"
"                       energy-balance v_crit)\n"
"  --v-max CM/S         highest speed [cm/s], in [1e-10, 3e6] (default 100 x the\n"
"                       energy-balance v_crit, or the JKR limit if lower)\n"
"  --n N                number of speeds, in [2, 100000] (default 20)\n"
"  --spacing KIND       log (default) or lin\n"
"vibrate:\n"
"  --amplitude CM       initial displacement from delta0 [cm], nonzero, with\n"
"                       -delta_c < delta0 + amplitude <= R/4\n"
"  --amp-rel X          or: the same as a fraction of delta0 (default 0.01)\n"
"  --periods N          periods to integrate, in [1, 1e7] (default 100)\n"
"  --csv FILE           write the energy series t,delta,v,E_kin,E_pot,E_damp,E_tot\n"
"                       (CSV) to FILE ('-' for standard output)\n"
"  --samples N          energy samples per small-amplitude period in the CSV,\n"
"                       in [1, 100000] (default 20; only with --csv)\n"
"Output:\n"
"  --format KIND        human (default), kv (key=value lines); not for\n"
"                       restitution, which writes CSV\n"
"  --out FILE           write the result to FILE (complete or not at all)\n"
"  --help               this text\n"
"  --version            the version\n"
"\n"
"Exit status: 0 success, 1 the integration or the output failed, 2 bad input.\n";

/* ------------------------------------------------------------------ */
/* Messages on one line: control characters from the input as \xHH.    */

static void put_escaped(const char *s)
{
    for (const char *q = s; *q; q++)
        fprintf(stderr, (unsigned char)*q < 0x20 || *q == 0x7f ? "\\x%02x" : "%c",
                (unsigned char)*q);
}

/* Bad input: one line naming the option, exit 2. */
static void die_input(const char *opt, const char *fmt, ...)
    __attribute__((format(printf, 2, 3), noreturn));
static void die_input(const char *opt, const char *fmt, ...)
{
    char msg[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    fprintf(stderr, "sand-ref: ");
    put_escaped(opt);
    fprintf(stderr, ": ");
    put_escaped(msg);
    fprintf(stderr, " (see sand-ref --help)\n");
    exit(2);
}

/* A failed run: the library's message and the command line that led to it. */
static int run_failed(int argc, char **argv, const char *msg)
{
    fprintf(stderr, "sand-ref: ");
    put_escaped(msg);
    fprintf(stderr, " [sand-ref");
    for (int i = 1; i < argc; i++) {
        fputc(' ', stderr);
        put_escaped(argv[i]);
    }
    fprintf(stderr, "]\n");
    return 1;
}

/* Output lost to a full disk or a closed pipe is a failure, not exit 0. */
static int close_stdout(int rc)
{
    int bad = ferror(stdout);
    errno = 0;
    if (fclose(stdout) != 0) bad = 1;
    if (bad) {
        fprintf(stderr, "sand-ref: cannot write standard output: %s\n",
                errno ? strerror(errno) : "write error");
        return rc ? rc : 1;
    }
    return rc;
}

/* ------------------------------------------------------------------ */
/* Options: which modes take each, and its bounds.                     */

typedef enum { MODE_COLLIDE, MODE_VCRIT, MODE_RESTITUTION, MODE_VIBRATE } run_mode;
static const char *const mode_names[] = {"collide", "vcrit", "restitution", "vibrate"};

enum { M_COLLIDE = 1, M_VCRIT = 2, M_REST = 4, M_VIB = 8, M_IMPACT = 7, M_ALL = 15 };

typedef enum {
    O_MATERIAL, O_E, O_NU, O_GAMMA, O_RHO, O_YIELD, O_R1, O_R2, O_FLAT, O_HASP,
    O_DAMP, O_DFRAC, O_DPERIODS, O_RTOL, O_ATOL, O_TMAX, O_GAP, O_V, O_VTOL,
    O_VMIN, O_VMAX, O_N, O_SPACING, O_AMP, O_AMPREL, O_PERIODS, O_SAMPLES, O_CSV,
    O_FORMAT, O_OUT, O_COUNT
} opt_id;

static const struct opt_spec {
    const char *name;
    unsigned modes;   /* M_*: where it has an effect; elsewhere it is refused */
    int takes_value;
} opt_specs[O_COUNT] = {
    [O_MATERIAL] = {"--material", M_ALL, 1},  [O_E] = {"--E", M_ALL, 1},
    [O_NU] = {"--nu", M_ALL, 1},              [O_GAMMA] = {"--gamma", M_ALL, 1},
    [O_RHO] = {"--rho", M_ALL, 1},            [O_YIELD] = {"--yield", M_IMPACT, 1},
    [O_R1] = {"--r1", M_ALL, 1},              [O_R2] = {"--r2", M_ALL, 1},
    [O_FLAT] = {"--flat", M_ALL, 0},          [O_HASP] = {"--h-asp", M_IMPACT, 1},
    [O_DAMP] = {"--damp", M_ALL, 1},          [O_DFRAC] = {"--damp-fraction", M_ALL, 1},
    [O_DPERIODS] = {"--damp-periods", M_ALL, 1},
    [O_RTOL] = {"--rtol", M_ALL, 1},          [O_ATOL] = {"--atol", M_ALL, 1},
    [O_TMAX] = {"--t-max", M_ALL, 1},         [O_GAP] = {"--gap", M_IMPACT, 1},
    [O_V] = {"--v", M_COLLIDE, 1},            [O_VTOL] = {"--vtol", M_VCRIT, 1},
    [O_VMIN] = {"--v-min", M_REST, 1},        [O_VMAX] = {"--v-max", M_REST, 1},
    [O_N] = {"--n", M_REST, 1},               [O_SPACING] = {"--spacing", M_REST, 1},
    [O_AMP] = {"--amplitude", M_VIB, 1},      [O_AMPREL] = {"--amp-rel", M_VIB, 1},
    [O_PERIODS] = {"--periods", M_VIB, 1},    [O_SAMPLES] = {"--samples", M_VIB, 1},
    [O_CSV] = {"--csv", M_VIB, 1},            [O_FORMAT] = {"--format", M_COLLIDE | M_VCRIT | M_VIB, 1},
    [O_OUT] = {"--out", M_ALL, 1},
};

/* Bounds. The material and the radii: what dust, ice and any solid grain
 * span (E from soft gels, 1e4, to above diamond's 1.2e13; gamma from
 * 1e-2 to metals' ~3e3; rho from aerogel to osmium; radii from 1 nm, where
 * continuum contact mechanics ends, to 10 cm, the scene files' limit),
 * which keeps every time and length scale of the pair (periods 1e-13 to
 * 1e2 s) far inside what CVODE resolves: at E = 1e300 the automatic time
 * limit, 4e-201 s, was "behind" CVODE's t = 0, and a radius of 1e-300 cm
 * failed the pair's quadrature. Speeds: up to 3e6 cm/s as in scene files
 * (the JKR limit, R/4, comes far earlier); down to 1e-10 cm/s, below which
 * nothing changes (the outcome at 1e-6, 1e-10 and 1e-20 cm/s agrees to
 * 1e-10) and CVODE fails on the flight (1e-100 cm/s). */
/* Poisson's ratio: its thermodynamic range is (-1, 0.5), but toward -1 the
 * reduced modulus E/(2 (1 - nu^2)) diverges (at -1 + 1e-10 it was 5e9 E,
 * far past the E bound); at -0.9, beyond measured auxetic foams, it is
 * 2.6 E. */
#define NU_MIN (-0.9)
#define E_MIN 1e4
#define E_MAX 1e14
#define GAMMA_MIN 1e-2
#define GAMMA_MAX 1e4
#define RHO_MIN 1e-3
#define RHO_MAX 1e2
#define R_MIN 1e-7
#define R_MAX 10.0
#define V_MIN 1e-10
#define V_MAX 3e6
#define H_ASP_MAX 1e-3      /* as in scene files */
#define DAMP_PERIODS_MAX 1e9 /* as in scene files */
/* A time limit: below 1e-20 s (1e-7 of the shortest contact period these
 * bounds allow) nothing can happen, and at 1e-300 s CVODE's first step
 * underflowed ("tstop is behind t = 0"); 1e12 s (30,000 years) is beyond
 * any flight at >= V_MIN over <= 10 cm. */
#define CSV_ROWS_MAX 1e7     /* vibrate --csv: ~100 bytes a row */
#define T_MAX_MIN 1e-20
#define T_MAX_MAX 1e12

typedef struct options {
    run_mode mode;
    int given[O_COUNT];
    const char *material;
    double E, nu, gamma, rho, yield; /* NAN: keep the preset's */
    double r1, r2;
    double h_asp, damp, damp_fraction, damp_periods;
    double rtol, atol, t_max, gap;
    double v;
    double vtol;
    double v_min, v_max;
    int n, log_spacing;
    double amplitude, amp_rel;
    int periods, samples;
    const char *csv;
    int kv;
    const char *out;
} options;

static double parse_num(const char *opt, const char *s)
{
    char *end;
    errno = 0;
    double x = strtod(s, &end);
    if (end == s || *end != '\0' || errno == ERANGE || !isfinite(x))
        die_input(opt, "'%s' is not a finite number", s);
    return x;
}

/* A number in [lo, hi] ((lo, hi] if lo_open) in unit. */
static double num_in(const char *opt, const char *s, double lo, int lo_open, double hi,
                     const char *unit)
{
    double x = parse_num(opt, s);
    if (!(lo_open ? x > lo : x >= lo) || !(x <= hi))
        die_input(opt, "must lie in %c%g, %g] %s (got %g)", lo_open ? '(' : '[', lo, hi, unit, x);
    return x;
}

static int parse_int(const char *opt, const char *s, long lo, long hi)
{
    char *end;
    errno = 0;
    long x = strtol(s, &end, 10);
    if (end == s || *end != '\0' || errno == ERANGE)
        die_input(opt, "'%s' is not an integer", s);
    if (x < lo || x > hi)
        die_input(opt, "must lie in [%ld, %ld] (got %ld)", lo, hi, x);
    return (int)x;
}

static opt_id find_option(const char *name)
{
    for (int k = 0; k < O_COUNT; k++)
        if (strcmp(opt_specs[k].name, name) == 0) return (opt_id)k;
    die_input(name, "unknown option");
}

static void parse_value(options *o, opt_id id, const char *name, const char *s)
{
    switch (id) {
    case O_MATERIAL: o->material = s; break;
    case O_E: o->E = num_in(name, s, E_MIN, 0, E_MAX, "dyn/cm^2"); break;
    case O_NU:
        o->nu = parse_num(name, s);
        if (!(o->nu >= NU_MIN && o->nu < 0.5)) die_input(name, "must lie in [%g, 0.5) (got %g)", NU_MIN, o->nu);
        break;
    case O_GAMMA: o->gamma = num_in(name, s, GAMMA_MIN, 0, GAMMA_MAX, "erg/cm^2"); break;
    case O_RHO: o->rho = num_in(name, s, RHO_MIN, 0, RHO_MAX, "g/cm^3"); break;
    case O_YIELD:
        o->yield = parse_num(name, s);
        if (!(o->yield > 0)) die_input(name, "must be > 0 dyn/cm^2 (got %g)", o->yield);
        break;
    case O_R1: o->r1 = num_in(name, s, R_MIN, 0, R_MAX, "cm"); break;
    case O_R2: o->r2 = num_in(name, s, R_MIN, 0, R_MAX, "cm"); break;
    case O_FLAT: break;
    case O_HASP: o->h_asp = num_in(name, s, 0, 0, H_ASP_MAX, "cm"); break;
    case O_DAMP:
        o->damp = parse_num(name, s);
        if (!(o->damp >= 0)) die_input(name, "must be >= 0 g/s (got %g)", o->damp);
        break;
    case O_DFRAC:
        o->damp_fraction = parse_num(name, s);
        if (!(o->damp_fraction > 0 && o->damp_fraction < 1))
            die_input(name, "must lie in (0, 1) (got %g)", o->damp_fraction);
        break;
    case O_DPERIODS: o->damp_periods = num_in(name, s, 0, 1, DAMP_PERIODS_MAX, "periods"); break;
    case O_RTOL: o->rtol = num_in(name, s, 1e-14, 0, 1e-3, ""); break;
    case O_ATOL: o->atol = num_in(name, s, 0, 0, 1e-3, ""); break;
    case O_TMAX:
        o->t_max = parse_num(name, s);
        if (!(o->t_max == 0 || (o->t_max >= T_MAX_MIN && o->t_max <= T_MAX_MAX)))
            die_input(name, "must be 0 (automatic) or lie in [%g, %g] s (got %g)", T_MAX_MIN, T_MAX_MAX,
                      o->t_max);
        break;
    /* At most 10 cm (as in scene files): a gap of 1e300 cm is never crossed
     * in floating point (-gap + v t == -gap) and the run never ends. */
    case O_GAP: o->gap = num_in(name, s, 0, 0, 10, "cm"); break;
    case O_V: o->v = num_in(name, s, V_MIN, 0, V_MAX, "cm/s"); break;
    case O_VTOL: o->vtol = num_in(name, s, 1e-12, 0, 0.1, ""); break;
    case O_VMIN: o->v_min = num_in(name, s, V_MIN, 0, V_MAX, "cm/s"); break;
    case O_VMAX: o->v_max = num_in(name, s, V_MIN, 0, V_MAX, "cm/s"); break;
    case O_N: o->n = parse_int(name, s, 2, 100000); break;
    case O_SPACING:
        if (strcmp(s, "log") == 0) o->log_spacing = 1;
        else if (strcmp(s, "lin") == 0) o->log_spacing = 0;
        else die_input(name, "unknown spacing '%s' (known: log, lin)", s);
        break;
    case O_AMP:
        o->amplitude = parse_num(name, s);
        if (o->amplitude == 0) die_input(name, "must be nonzero cm");
        break;
    case O_AMPREL:
        o->amp_rel = parse_num(name, s);
        if (o->amp_rel == 0) die_input(name, "must be nonzero");
        break;
    case O_PERIODS: o->periods = parse_int(name, s, 1, 10000000); break;
    case O_SAMPLES: o->samples = parse_int(name, s, 1, 100000); break;
    case O_CSV: o->csv = s; break;
    case O_FORMAT:
        if (strcmp(s, "human") == 0) o->kv = 0;
        else if (strcmp(s, "kv") == 0) o->kv = 1;
        else die_input(name, "unknown format '%s' (known: human, kv)", s);
        break;
    case O_OUT: o->out = s; break;
    case O_COUNT: break;
    }
}

static int is_stdout(const char *path) { return !path || strcmp(path, "-") == 0; }

/* Refuse early what can name no file (nothing is written yet). */
static void check_output_path(const char *opt, const char *path)
{
    if (is_stdout(path)) return;
    size_t n = strlen(path);
    if (n == 0 || path[n - 1] == '/') die_input(opt, "'%s' names a directory, not a file", path);
    if (n + 2 >= SAND_SCENE_PATH_MAX) die_input(opt, "'%s': path too long", path);
}

/* An option that only qualifies another is refused alone (it would be
 * ignored); so are two ways of saying one thing. */
static void check_combinations(const options *o)
{
    const int *g = o->given;
    if (g[O_DAMP] && g[O_DFRAC])
        die_input("--damp", "give either --damp or --damp-fraction, not both");
    if (g[O_DPERIODS] && !g[O_DFRAC])
        die_input("--damp-periods", "only with --damp-fraction (the periods over which that fraction "
                  "is removed)");
    if (g[O_YIELD] && !g[O_HASP])
        die_input("--yield", "only with --h-asp (the yield strength enters only the asperity loss)");
    if (g[O_AMP] && g[O_AMPREL])
        die_input("--amplitude", "give either --amplitude or --amp-rel, not both");
    if (g[O_SAMPLES] && !g[O_CSV])
        die_input("--samples", "only with --csv (the samples are the CSV's rows)");
    /* The CSV is built in memory before it is written whole. */
    if (g[O_CSV] && (double)o->periods * o->samples > CSV_ROWS_MAX)
        die_input(g[O_SAMPLES] ? "--samples" : "--periods", "the CSV would have %g rows "
                  "(--periods x --samples), more than %g (~1 GB)", (double)o->periods * o->samples,
                  CSV_ROWS_MAX);
    if (g[O_FLAT] && g[O_R2])
        die_input("--flat", "give either --r2 or --flat, not both");
    if (g[O_CSV] && g[O_OUT] && strcmp(o->csv, "-") != 0 && strcmp(o->csv, o->out) == 0)
        die_input("--csv", "'%s' is also the --out file", o->csv);
    check_output_path("--csv", o->csv);
    check_output_path("--out", o->out);
    if (o->mode == MODE_COLLIDE && !g[O_V])
        die_input("--v", "required in mode collide (impact speed in cm/s)");
    if (g[O_VMIN] && g[O_VMAX] && !(o->v_max > o->v_min))
        die_input("--v-max", "must exceed --v-min (got %g <= %g)", o->v_max, o->v_min);
}

static void parse(int argc, char **argv, options *o)
{
    *o = (options){.material = "silica", .E = NAN, .nu = NAN, .gamma = NAN, .rho = NAN,
                   .yield = NAN, .r1 = 6e-5, .r2 = NAN, .damp_periods = 100, .rtol = 1e-10,
                   .v = NAN, .vtol = 1e-6, .v_min = NAN, .v_max = NAN, .n = 20,
                   .log_spacing = 1, .amp_rel = 1e-2, .periods = 100, .samples = 20};
    for (int i = 1; i < argc; i++)
        if (strcmp(argv[i], "--help") == 0 || (i == 1 && strcmp(argv[i], "-h") == 0)) {
            fputs(usage_text, stdout);
            exit(close_stdout(0));
        } else if (i == 1 && strcmp(argv[i], "--version") == 0) {
            printf("sand-ref (sand) %s\n", sand_version());
            exit(close_stdout(0));
        }
    if (argc < 2) die_input("MODE", "missing (collide, vcrit, restitution or vibrate)");
    const char *m = argv[1];
    int found = 0;
    for (int k = 0; k < 4; k++)
        if (strcmp(m, mode_names[k]) == 0) { o->mode = (run_mode)k; found = 1; }
    if (!found) die_input("MODE", "unknown mode '%s' (known: collide, vcrit, restitution, vibrate)", m);
    for (int i = 2; i < argc; i++) {
        char name[64];
        const char *arg = argv[i], *val = NULL, *eq = strchr(arg, '=');
        if (strncmp(arg, "--", 2) != 0)
            die_input(arg, "unexpected argument (options start with --)");
        size_t len = eq ? (size_t)(eq - arg) : strlen(arg);
        if (len >= sizeof name) die_input(arg, "unknown option");
        memcpy(name, arg, len);
        name[len] = '\0';
        if (eq) val = eq + 1;
        opt_id id = find_option(name);
        const struct opt_spec *sp = &opt_specs[id];
        /* The last would silently win: say so instead. */
        if (o->given[id]) die_input(name, "given twice");
        o->given[id] = 1;
        if (!(sp->modes & (1u << o->mode)))
            die_input(name, "has no effect in mode %s", mode_names[o->mode]);
        if (!sp->takes_value) {
            if (val) die_input(name, "takes no value");
        } else if (!val) {
            if (i + 1 >= argc) die_input(name, "missing value");
            val = argv[++i];
        }
        parse_value(o, id, name, val);
    }
    check_combinations(o);
}

/* ------------------------------------------------------------------ */
/* The pair and the run settings from the options.                     */

static void setup(const options *o, sandref_config *cfg)
{
    sand_material mat;
    if (sand_material_preset(o->material, &mat))
        die_input("--material", "%s", sand_errmsg());
    if (!isnan(o->E)) mat.E = o->E;
    if (!isnan(o->nu)) mat.nu = o->nu;
    if (!isnan(o->gamma)) mat.gamma = o->gamma;
    if (!isnan(o->rho)) mat.rho = o->rho;
    if (!isnan(o->yield)) mat.yield = o->yield;
    if (sand_material_check(&mat)) die_input("--material", "%s", sand_errmsg());
    double r2 = o->given[O_FLAT] ? SAND_FLAT : isnan(o->r2) ? o->r1 : o->r2;
    sand_pair p;
    const char *pair_opts = o->given[O_FLAT] ? "--E, --gamma, --r1" : "--E, --gamma, --r1, --r2";
    if (sand_pair_init(&p, &mat, o->r1, r2)) die_input(pair_opts, "%s", sand_errmsg());
    if (sandref_config_init(cfg, &p)) die_input(pair_opts, "%s", sand_errmsg());
    cfg->h_asp = o->h_asp;
    cfg->yield = mat.yield;
    if (o->h_asp > 0 && !(mat.yield > 0))
        die_input("--yield", "must be > 0 dyn/cm^2 with --h-asp (material '%s' has none)", mat.name);
    double c_max = sandref_damp_max(&p);
    if (o->given[O_DFRAC]) {
        cfg->damp_c = sand_pair_damping(&p, o->damp_fraction, o->damp_periods);
        if (!(cfg->damp_c <= c_max))
            die_input(o->given[O_DPERIODS] ? "--damp-periods" : "--damp-fraction",
                      "removing %g in %g periods needs c = %g g/s, beyond the critical damping "
                      "%g g/s of the pair: give at least %.3g periods", o->damp_fraction,
                      o->damp_periods, cfg->damp_c, c_max,
                      o->damp_periods * cfg->damp_c / c_max);
    } else {
        cfg->damp_c = o->damp;
        if (!(cfg->damp_c <= c_max))
            die_input("--damp", "must lie in [0, %g] g/s, up to the critical damping 2 sqrt(mu k_n) "
                      "of this pair (got %g)", c_max, o->damp);
    }
    cfg->rtol = o->rtol;
    cfg->atol = o->atol;
    cfg->t_max = o->t_max;
    cfg->gap = o->gap;
    if (sandref_config_check(cfg)) die_input(mode_names[o->mode], "%s", sand_errmsg());
}

/* ------------------------------------------------------------------ */
/* Output: to memory first, then to the file whole (libsand's sand_file:
 * a temporary beside it, renamed into place), or to standard output.
 * Renaming over what is not a regular file would replace it: a fuzzing
 * run's "--out /dev/full" turned the device into a file. A device or a
 * FIFO is written in place; a symbolic link, at its target. */

typedef struct sink {
    const char *opt, *path;
    char *real;        /* the resolved path of a symbolic link (malloc'd) */
    int direct;        /* not a regular file: written in place */
    sand_file f;
} sink;

/* The temporary beside path, unless path is not a regular file. */
static int sink_open(sink *k)
{
    struct stat st;
    if (lstat(k->path, &st) == 0 && S_ISLNK(st.st_mode)) {
        k->real = realpath(k->path, NULL);
        if (!k->real || stat(k->real, &st) != 0 || !S_ISREG(st.st_mode)) {
            k->direct = 1;
            return SAND_OK;
        }
    } else if (lstat(k->path, &st) == 0 && !S_ISREG(st.st_mode)) {
        k->direct = 1;
        return SAND_OK;
    }
    const char *path = k->real ? k->real : k->path;
    char dir[SAND_SCENE_PATH_MAX];
    const char *slash = strrchr(path, '/');
    size_t n = slash ? (size_t)(slash - path) : 1;
    if (n == 0) n = 1;                          /* "/x": the root */
    if (n >= sizeof dir) return sand_error(SAND_EINVAL, "'%s': path too long", path);
    memcpy(dir, slash ? path : ".", n);
    dir[n] = '\0';
    return sand_file_open(&k->f, dir, slash ? slash + 1 : path);
}

static int write_direct(const sink *k, const char *buf, size_t len)
{
    FILE *fp = fopen(k->path, "w");
    int ok = fp && fwrite(buf, 1, len, fp) == len;
    if (fp && fclose(fp) != 0) ok = 0;
    if (!ok) fprintf(stderr, "sand-ref: %s: cannot write '%s': %s\n", k->opt, k->path, strerror(errno));
    return ok ? 0 : 1;
}

/* Write each buffer to its path; the regular files appear only all complete. */
static int write_outputs(int n, const char *const opt[], const char *const path[],
                         char *const buf[], const size_t len[])
{
    sink k[2] = {{0}};
    int rc = 0, opened = 0;
    for (int i = 0; i < n && !rc; i++, opened++) {
        k[i].opt = opt[i];
        k[i].path = path[i];
        if (is_stdout(path[i])) continue;
        if (sink_open(&k[i])) {
            fprintf(stderr, "sand-ref: %s: %s\n", opt[i], sand_errmsg());
            rc = 1;
        } else if (!k[i].direct &&
                   (fwrite(buf[i], 1, len[i], k[i].f.fp) != len[i] || fflush(k[i].f.fp) != 0)) {
            fprintf(stderr, "sand-ref: %s: cannot write '%s': %s\n", opt[i], path[i], strerror(errno));
            rc = 1;
        }
    }
    for (int i = 0; i < opened; i++) {
        if (is_stdout(path[i])) continue;
        if (k[i].direct) {
            if (!rc) rc = write_direct(&k[i], buf[i], len[i]);
        } else if (!rc && sand_file_commit(&k[i].f)) {
            fprintf(stderr, "sand-ref: %s: %s\n", opt[i], sand_errmsg());
            rc = 1;
        } else {
            sand_file_abort(&k[i].f);           /* nothing when committed */
        }
        free(k[i].real);
    }
    if (rc) return 1;
    for (int i = 0; i < n; i++)
        if (is_stdout(path[i])) fwrite(buf[i], 1, len[i], stdout); /* checked at exit */
    return 0;
}

static void describe(FILE *f, const options *o, const sandref_config *cfg)
{
    const sand_pair *p = &cfg->pair;
    if (o->kv) {
        fprintf(f, "material=%s\nE=%.10g\nnu=%.10g\ngamma=%.10g\nrho=%.10g\n", p->mat.name,
                p->mat.E, p->mat.nu, p->mat.gamma, p->mat.rho);
        fprintf(f, "r1=%.10g\nr2=%.10g\nR=%.10g\nmu=%.10g\nh_asp=%.10g\nyield=%.10g\n"
                "damp_c=%.10g\nrtol=%.3g\natol=%.3g\n", p->r1, p->r2, p->R, p->mu, cfg->h_asp, cfg->yield, cfg->damp_c, cfg->rtol,
                cfg->atol > 0 ? cfg->atol : cfg->rtol);
    } else {
        fprintf(f, "pair: %s, r1 = %.4g cm, r2 = %s%.4g cm (R = %.4g cm, mu = %.4g g)\n",
                p->mat.name, p->r1, isinf(p->r2) ? "flat " : "", isinf(p->r2) ? 0.0 : p->r2,
                p->R, p->mu);
        fprintf(f, "asperities: h_asp = %.4g cm, yield = %.4g dyn/cm^2; damping c = %.4g g/s; rtol = %.3g\n",
                cfg->h_asp, cfg->yield, cfg->damp_c, cfg->rtol);
    }
}

static void print_collision(FILE *f, const options *o, const sandref_result *r)
{
    const char *outcome = r->outcome == SANDREF_BOUNCE ? "bounce" : "stick";
    if (o->kv) {
        fprintf(f, "outcome=%s\nv_in=%.15g\nv_out=%.15g\ne=%.15g\nt_touch=%.15g\nt_contact=%.15g\n"
                "delta_max=%.15g\ndelta_turn=%.15g\nE_in=%.15g\nE_kin=%.15g\nE_el=%.15g\n"
                "E_asp=%.15g\nE_damp=%.15g\nE_break=%.15g\nE_err=%.6g\nE_scale=%.15g\n"
                "n_steps=%ld\nn_rhs=%ld\nn_events=%d\n", outcome, r->v_in, r->v_out, r->e,
                r->t_touch, r->t_contact, r->delta_max, r->delta_turn, r->E_in, r->E_kin,
                r->E_el, r->E_asp, r->E_damp, r->E_break, r->E_err, r->E_scale, r->n_steps,
                r->n_rhs, r->n_events);
        for (int k = 0; k < r->n_events; k++)
            fprintf(f, "event%d=%s t=%.15g delta=%.15g v=%.15g\n", k + 1,
                    sandref_event_name(r->events[k].kind), r->events[k].t,
                    r->events[k].delta, r->events[k].v);
        return;
    }
    fprintf(f, "impact speed       %.10g cm/s\n", r->v_in);
    fprintf(f, "outcome            %s\n", outcome);
    if (r->outcome == SANDREF_BOUNCE) {
        fprintf(f, "rebound speed      %.10g cm/s\n", r->v_out);
        fprintf(f, "restitution e      %.10g\n", r->e);
        fprintf(f, "contact time       %.10g s (touch to pull-off)\n", r->t_contact);
    } else {
        fprintf(f, "time to turn       %.10g s (touch to the tension turning point at delta = %.6g cm)\n",
                r->t_contact, r->delta_turn);
    }
    fprintf(f, "max compression    %.10g cm\n", r->delta_max);
    fprintf(f, "energy [erg]       in %.10g = kinetic %.6g + elastic %.6g + asperities %.6g\n"
               "                   + damping %.6g + breaking %.6g + residual %.3g\n"
               "                   (%.2g of the largest kinetic energy, %.4g)\n",
            r->E_in, r->E_kin, r->E_el, r->E_asp, r->E_damp, r->E_break, r->E_err,
            r->E_err / r->E_scale, r->E_scale);
    fprintf(f, "CVODE              %ld steps, %ld right-hand sides\n", r->n_steps, r->n_rhs);
    fprintf(f, "events:\n");
    for (int k = 0; k < r->n_events; k++)
        fprintf(f, "  %-16s t = %.12g s  delta = %.10g cm  v = %.10g cm/s\n",
                sandref_event_name(r->events[k].kind), r->events[k].t, r->events[k].delta,
                r->events[k].v);
}

static int run_collide(FILE *f, const options *o, const sandref_config *cfg)
{
    sandref_result r;
    int rc = sandref_collide(cfg, o->v, &r);
    if (rc) return rc;
    print_collision(f, o, &r);
    return 0;
}

static int run_vcrit(FILE *f, const options *o, const sandref_config *cfg)
{
    sandref_vcrit_result r;
    int rc = sandref_vcrit(cfg, o->vtol, &r);
    if (rc) return rc;
    const sand_pair *p = &cfg->pair;
    double v_asp = NAN;
    if (cfg->h_asp > 0 && sand_pair_vcrit_asperity(p, cfg->h_asp, cfg->yield, &v_asp)) v_asp = NAN;
    if (o->kv) {
        fprintf(f, "v_crit=%.15g\nv_stick=%.15g\nv_bounce=%.15g\nvtol=%.3g\nn_collisions=%d\n"
                "v_crit_energy_balance=%.15g\nv_crit_eq3=%.15g\n", r.v_crit, r.v_stick,
                r.v_bounce, o->vtol, r.n_collisions, p->v_crit, p->v_crit_eq3);
        if (cfg->h_asp > 0) fprintf(f, "v_crit_energy_balance_asperity=%.15g\n", v_asp);
        return 0;
    }
    fprintf(f, "critical sticking velocity  %.10g cm/s (%.6g m/s)\n", r.v_crit, r.v_crit / 100);
    fprintf(f, "bracket                     stick at %.12g, bounce at %.12g cm/s (vtol %.2g, %d collisions)\n",
            r.v_stick, r.v_bounce, o->vtol, r.n_collisions);
    if (cfg->h_asp > 0)
        fprintf(f, "energy balance (asperities) %.10g cm/s (libsand, no damping)\n", v_asp);
    else
        fprintf(f, "energy balance              %.10g cm/s (libsand sqrt(2 E_hyst/mu), no damping)\n", p->v_crit);
    fprintf(f, "PD08 eq. 3 as printed       %.10g cm/s\n", p->v_crit_eq3);
    return 0;
}

static int run_restitution(FILE *f, const options *o, const sandref_config *cfg)
{
    const sand_pair *p = &cfg->pair;
    double lo = isnan(o->v_min) ? 0.1 * p->v_crit : o->v_min;
    double hi = isnan(o->v_max) ? fmin(100.0 * p->v_crit, sandref_speed_max(p)) : o->v_max;
    if (!(hi > lo)) die_input("--v-max", "must exceed --v-min (got %g <= %g)", hi, lo);
    fprintf(f, "# sand-ref restitution: %s r1=%g cm r2=%g cm h_asp=%g cm yield=%g dyn/cm^2 damp_c=%g g/s rtol=%g\n"
               "# units: cm/s, s, cm, erg\n", p->mat.name, p->r1, p->r2, cfg->h_asp, cfg->yield,
            cfg->damp_c, cfg->rtol);
    fprintf(f, "v_in,outcome,v_out,e,t_contact,delta_max,E_in,E_asp,E_damp,E_break,E_err\n");
    for (int k = 0; k < o->n; k++) {
        double u = (double)k / (o->n - 1);
        double v = o->log_spacing ? lo * pow(hi / lo, u) : lo + (hi - lo) * u;
        sandref_result r;
        int rc = sandref_collide(cfg, v, &r);
        if (rc) return rc;
        fprintf(f, "%.12g,%s,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.4g\n", v,
                r.outcome == SANDREF_BOUNCE ? "bounce" : "stick", r.v_out, r.e, r.t_contact,
                r.delta_max, r.E_in, r.E_asp, r.E_damp, r.E_break, r.E_err);
    }
    return 0;
}

static void sample_csv(void *ctx, const sandref_sample *s)
{
    fprintf(ctx, "%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g\n", s->t, s->delta, s->v, s->E_kin,
            s->E_pot, s->E_damp, s->E_kin + s->E_pot);
}

static const char *amp_option(const options *o)
{
    return o->given[O_AMP] ? "--amplitude" : "--amp-rel";
}

static int run_vibrate(FILE *f, FILE *csv, const options *o, const sandref_config *cfg)
{
    const sand_pair *p = &cfg->pair;
    double A = o->given[O_AMP] ? o->amplitude : o->amp_rel * p->delta0;
    if (!(p->delta0 + A > -p->delta_c && p->delta0 + A <= SANDREF_COMPRESSION_MAX * p->R))
        die_input(amp_option(o), "delta0 + amplitude must lie in (-delta_c, R/4] = (%g, %g] cm, where "
                  "the contact holds and the JKR model too (got %g cm)", -p->delta_c,
                  SANDREF_COMPRESSION_MAX * p->R, p->delta0 + A);
    if (csv)
        fprintf(csv, "# sand-ref vibrate: %s r1=%g cm r2=%g cm amplitude=%g cm damp_c=%g g/s rtol=%g\n"
                     "# units: s, cm, cm/s, erg; E_pot = V(delta) - V(delta0)\n"
                     "t,delta,v,E_kin,E_pot,E_damp,E_tot\n", p->mat.name, p->r1, p->r2, A,
                cfg->damp_c, cfg->rtol);
    sandref_vibration r;
    int rc = sandref_vibrate(cfg, A, o->periods, o->samples, csv ? sample_csv : NULL, csv, &r);
    if (rc) return rc;
    if (o->kv) {
        fprintf(f, "amplitude=%.15g\nbroken=%d\nperiod=%.15g\nperiod_first=%.15g\nperiod_small=%.15g\n"
                "period_rel_diff=%.6g\nn_periods=%d\nE0=%.15g\nE_end=%.15g\nt_end=%.15g\n"
                "fraction_left=%.15g\nE_damp=%.15g\nE_err=%.6g\nn_steps=%ld\n", A, r.broken,
                r.period, r.period_first, r.period_small, r.period / r.period_small - 1,
                r.n_periods, r.E0, r.E_end, r.t_end, r.fraction_left, r.E_damp, r.E_err, r.n_steps);
        return 0;
    }
    if (r.broken) {
        fprintf(f, "the contact broke after %d periods: the amplitude %.4g cm is too large\n",
                r.n_periods, A);
        return 0;
    }
    fprintf(f, "amplitude          %.6g cm (%.4g delta0)\n", A, A / p->delta0);
    fprintf(f, "period             %.12g s (mean of %d), first %.12g s\n", r.period, r.n_periods, r.period_first);
    fprintf(f, "small-amplitude    %.12g s = 2 pi sqrt(mu/k_n); relative difference %.4g\n",
            r.period_small, r.period / r.period_small - 1);
    fprintf(f, "energy left        %.10g of %.6g erg after %d periods (t = %.6g s)\n",
            r.fraction_left, r.E0, r.n_periods, r.t_end);
    fprintf(f, "damping removed    %.6g erg; balance residual %.3g relative\n", r.E_damp, r.E_err / r.E0);
    return 0;
}

/* The option a run's refusal (SAND_EINVAL: beyond the JKR limit) is about. */
static const char *run_option(const options *o)
{
    switch (o->mode) {
    case MODE_COLLIDE: return "--v";
    case MODE_RESTITUTION: return "--v-max";
    case MODE_VIBRATE: return amp_option(o);
    case MODE_VCRIT: break;
    }
    return "vcrit";
}

int main(int argc, char **argv)
{
    options o;
    parse(argc, argv, &o);
    sandref_config cfg;
    setup(&o, &cfg);
    char *buf[2] = {NULL, NULL};
    size_t len[2] = {0, 0};
    FILE *f = open_memstream(&buf[0], &len[0]);
    FILE *csv = o.csv ? open_memstream(&buf[1], &len[1]) : NULL;
    if (!f || (o.csv && !csv)) { fprintf(stderr, "sand-ref: out of memory\n"); return 1; }
    if (o.mode != MODE_RESTITUTION) {
        if (!o.kv) fprintf(f, "sand-ref %s (%s)\n", argv[1], sand_version());
        describe(f, &o, &cfg);
    }
    int rc = SAND_OK;
    switch (o.mode) {
    case MODE_COLLIDE: rc = run_collide(f, &o, &cfg); break;
    case MODE_VCRIT: rc = run_vcrit(f, &o, &cfg); break;
    case MODE_RESTITUTION: rc = run_restitution(f, &o, &cfg); break;
    case MODE_VIBRATE: rc = run_vibrate(f, csv, &o, &cfg); break;
    }
    fclose(f);
    if (csv) fclose(csv);
    if (rc == SAND_EINVAL) die_input(run_option(&o), "%s", sand_errmsg());
    if (rc) rc = run_failed(argc, argv, sand_errmsg());
    else {
        /* The CSV first, as before: on standard output it precedes the summary. */
        int k = o.csv ? 0 : 1;
        const char *opt[2] = {"--csv", "--out"}, *path[2] = {o.csv, o.out};
        char *b[2] = {buf[1], buf[0]};
        size_t l[2] = {len[1], len[0]};
        rc = write_outputs(2 - k, opt + k, path + k, b + k, l + k);
    }
    free(buf[0]);
    free(buf[1]);
    return close_stdout(rc);
}
