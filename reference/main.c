/* main.c — sand-ref: the command line of the reference solver. */
#include "config.h"
#include <errno.h>
#include <stdarg.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "sandref.h"

static const char *usage_text =
"Usage: sand-ref MODE [OPTIONS]\n"
"Reference solver: the head-on collision of two spheres (or a sphere and a\n"
"flat) along the line of centres, JKR contact, integrated with CVODE.\n"
"Units are cgs: cm, g, s, dyn, erg.\n"
"\n"
"Modes:\n"
"  collide       one impact at --v: outcome, rebound, energies, events\n"
"  vcrit         critical sticking velocity by bisection on the outcome\n"
"  restitution   e(v) over --v-min..--v-max, CSV\n"
"  vibrate       release at rest from delta0 + amplitude: period, energy decay\n"
"\n"
"Material (preset, then field overrides):\n"
"  --material NAME      silica (default) or ice\n"
"  --E VALUE            Young's modulus [dyn/cm^2]\n"
"  --nu VALUE           Poisson's ratio, in (-1, 0.5)\n"
"  --gamma VALUE        surface energy [erg/cm^2]\n"
"  --rho VALUE          density [g/cm^3]\n"
"Geometry:\n"
"  --r1 CM              radius of grain 1 [cm] (default 6e-5)\n"
"  --r2 CM              radius of grain 2 [cm] (default: equal to r1)\n"
"  --flat               grain 2 is a flat wall (R2, m2 -> infinity)\n"
"Dissipation:\n"
"  --h-asp CM           asperity volume deformed per unit area [cm] (default 0: off)\n"
"  --yield VALUE        yield strength for the asperities [dyn/cm^2]\n"
"                       (default: the material's, 1.04e9 for silica)\n"
"  --damp C             normal damping constant, F = -C v [g/s] (default 0: off)\n"
"  --damp-fraction F    or: remove the fraction F (0 < F < 1) of the vibration\n"
"  --damp-periods N       energy in N small-amplitude periods (default N = 100)\n"
"Integration:\n"
"  --rtol VALUE         CVODE relative tolerance, in [1e-14, 1e-3] (default 1e-10)\n"
"  --atol VALUE         absolute tolerance in units of the run's scales (overlap:\n"
"                       delta_c or the amplitude; speed: the impact speed or\n"
"                       amplitude*omega; energy: the initial one), in [0, 1e-3]\n"
"                       (default 0: equal to rtol)\n"
"  --t-max S            time limit [s] (default 0: automatic)\n"
"  --gap CM             initial gap before touch [cm], at most 10 (default 0: delta0)\n"
"collide:\n"
"  --v CM/S             impact speed [cm/s] (required)\n"
"vcrit:\n"
"  --vtol VALUE         relative width of the final bracket, in [1e-12, 0.1]\n"
"                       (default 1e-6)\n"
"restitution:\n"
"  --v-min CM/S         lowest speed [cm/s] (default 0.1 x the energy-balance v_crit)\n"
"  --v-max CM/S         highest speed [cm/s] (default 100 x the energy-balance v_crit)\n"
"  --n N                number of speeds, >= 2 (default 20)\n"
"  --spacing KIND       log (default) or lin\n"
"vibrate:\n"
"  --amplitude CM       initial displacement from delta0 [cm]\n"
"  --amp-rel X          the same as a fraction of delta0 (default 0.01)\n"
"  --periods N          periods to integrate, >= 1 (default 100)\n"
"  --samples N          energy samples per small-amplitude period (default 20)\n"
"  --csv FILE           write the energy series t,delta,v,E_kin,E_pot,E_damp,E_tot\n"
"                       (CSV) to FILE ('-' for standard output)\n"
"Output:\n"
"  --format KIND        human (default), kv (key=value lines); restitution\n"
"                       always writes CSV\n"
"  --out FILE           write the result to FILE (complete or not at all)\n"
"  --help               this text\n"
"\n"
"Exit status: 0 success, 1 the integration failed, 2 bad input.\n";

/* ------------------------------------------------------------------ */
/* Bad input: one line naming the option, exit 2.                      */

static void die_input(const char *opt, const char *fmt, ...)
    __attribute__((format(printf, 2, 3), noreturn));
static void die_input(const char *opt, const char *fmt, ...)
{
    char msg[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    /* One line even when a value holds a newline: control characters as \xHH. */
    fprintf(stderr, "sand-ref: ");
    for (const char *q = opt; *q; q++)
        fprintf(stderr, (unsigned char)*q < 0x20 ? "\\x%02x" : "%c", (unsigned char)*q);
    fprintf(stderr, ": ");
    for (const char *q = msg; *q; q++)
        fprintf(stderr, (unsigned char)*q < 0x20 ? "\\x%02x" : "%c", (unsigned char)*q);
    fprintf(stderr, " (see sand-ref --help)\n");
    exit(2);
}

static double parse_num(const char *opt, const char *s)
{
    char *end;
    errno = 0;
    double x = strtod(s, &end);
    if (end == s || *end != '\0' || errno == ERANGE || !isfinite(x))
        die_input(opt, "'%s' is not a finite number", s);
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

static double positive(const char *opt, double x, const char *unit)
{
    if (!(x > 0)) die_input(opt, "must be > 0 %s (got %g)", unit, x);
    return x;
}

static double nonneg(const char *opt, double x, const char *unit)
{
    if (!(x >= 0)) die_input(opt, "must be >= 0 %s (got %g)", unit, x);
    return x;
}

/* ------------------------------------------------------------------ */
/* Options.                                                            */

typedef enum { MODE_COLLIDE, MODE_VCRIT, MODE_RESTITUTION, MODE_VIBRATE } run_mode;

typedef struct options {
    run_mode mode;
    const char *material;
    double E, nu, gamma, rho, yield; /* NAN: keep the preset's */
    double r1, r2;
    int flat;
    double h_asp, damp, damp_fraction, damp_periods;
    int damp_given, damp_rule;
    double rtol, atol, t_max, gap;
    double v;
    double vtol;
    double v_min, v_max;
    int n, log_spacing;
    double amplitude, amp_rel;
    int amp_abs, periods, samples;
    const char *csv;
    int kv;
    const char *out;
} options;

static const char *need_value(int argc, char **argv, int *i, const char *opt,
                              const char *inline_val)
{
    if (inline_val) return inline_val;
    if (*i + 1 >= argc) die_input(opt, "missing value");
    return argv[++*i];
}

static void parse(int argc, char **argv, options *o)
{
    *o = (options){.material = "silica", .E = NAN, .nu = NAN, .gamma = NAN, .rho = NAN,
                   .yield = NAN, .r1 = 6e-5, .r2 = NAN, .damp_periods = 100, .rtol = 1e-10,
                   .v = NAN, .vtol = 1e-6, .v_min = NAN, .v_max = NAN, .n = 20,
                   .log_spacing = 1, .amp_rel = 1e-2, .periods = 100, .samples = 20};
    if (argc < 2) die_input("MODE", "missing (collide, vcrit, restitution or vibrate)");
    int first = 1;
    if (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0) {
        fputs(usage_text, stdout);
        exit(0);
    }
    const char *m = argv[1];
    if (strcmp(m, "collide") == 0) o->mode = MODE_COLLIDE;
    else if (strcmp(m, "vcrit") == 0) o->mode = MODE_VCRIT;
    else if (strcmp(m, "restitution") == 0) o->mode = MODE_RESTITUTION;
    else if (strcmp(m, "vibrate") == 0) o->mode = MODE_VIBRATE;
    else die_input("MODE", "unknown mode '%s' (known: collide, vcrit, restitution, vibrate)", m);
    for (int i = first + 1; i < argc; i++) {
        char name[64];
        const char *arg = argv[i], *val = NULL, *eq = strchr(arg, '=');
        if (strncmp(arg, "--", 2) != 0)
            die_input(arg, "unexpected argument (options start with --)");
        size_t len = eq ? (size_t)(eq - arg) : strlen(arg);
        if (len >= sizeof name) die_input(arg, "unknown option");
        memcpy(name, arg, len);
        name[len] = '\0';
        if (eq) val = eq + 1;
#define IS(s) (strcmp(name, s) == 0)
#define VAL() need_value(argc, argv, &i, name, val)
#define NUM() parse_num(name, VAL())
        if (IS("--help")) { fputs(usage_text, stdout); exit(0); }
        else if (IS("--material")) o->material = VAL();
        else if (IS("--E")) o->E = positive(name, NUM(), "dyn/cm^2");
        else if (IS("--nu")) {
            o->nu = NUM();
            if (!(o->nu > -1 && o->nu < 0.5)) die_input(name, "must lie in (-1, 0.5) (got %g)", o->nu);
        }
        else if (IS("--gamma")) o->gamma = positive(name, NUM(), "erg/cm^2");
        else if (IS("--rho")) o->rho = positive(name, NUM(), "g/cm^3");
        else if (IS("--yield")) o->yield = positive(name, NUM(), "dyn/cm^2");
        else if (IS("--r1")) o->r1 = positive(name, NUM(), "cm");
        else if (IS("--r2")) o->r2 = positive(name, NUM(), "cm");
        else if (IS("--flat")) { if (val) die_input(name, "takes no value"); o->flat = 1; }
        else if (IS("--h-asp")) o->h_asp = nonneg(name, NUM(), "cm");
        else if (IS("--damp")) { o->damp = nonneg(name, NUM(), "g/s"); o->damp_given = 1; }
        else if (IS("--damp-fraction")) {
            o->damp_fraction = NUM();
            if (!(o->damp_fraction > 0 && o->damp_fraction < 1))
                die_input(name, "must lie in (0, 1) (got %g)", o->damp_fraction);
            o->damp_rule = 1;
        }
        else if (IS("--damp-periods")) o->damp_periods = positive(name, NUM(), "periods");
        else if (IS("--rtol")) {
            o->rtol = NUM();
            if (!(o->rtol >= 1e-14 && o->rtol <= 1e-3)) die_input(name, "must lie in [1e-14, 1e-3] (got %g)", o->rtol);
        }
        else if (IS("--atol")) {
            o->atol = NUM();
            if (!(o->atol >= 0 && o->atol <= 1e-3)) die_input(name, "must lie in [0, 1e-3] (got %g)", o->atol);
        }
        else if (IS("--t-max")) o->t_max = nonneg(name, NUM(), "s");
        else if (IS("--gap")) {
            /* At most 10 cm (as in scene files): a gap of 1e300 cm is never crossed
             * in floating point (-gap + v t == -gap) and the run never ends. */
            o->gap = nonneg(name, NUM(), "cm");
            if (o->gap > 10) die_input(name, "must be at most 10 cm (got %g)", o->gap);
        }
        else if (IS("--v")) o->v = positive(name, NUM(), "cm/s");
        else if (IS("--vtol")) {
            o->vtol = NUM();
            if (!(o->vtol >= 1e-12 && o->vtol <= 0.1)) die_input(name, "must lie in [1e-12, 0.1] (got %g)", o->vtol);
        }
        else if (IS("--v-min")) o->v_min = positive(name, NUM(), "cm/s");
        else if (IS("--v-max")) o->v_max = positive(name, NUM(), "cm/s");
        else if (IS("--n")) o->n = parse_int(name, VAL(), 2, 100000);
        else if (IS("--spacing")) {
            const char *s = VAL();
            if (strcmp(s, "log") == 0) o->log_spacing = 1;
            else if (strcmp(s, "lin") == 0) o->log_spacing = 0;
            else die_input(name, "unknown spacing '%s' (known: log, lin)", s);
        }
        else if (IS("--amplitude")) {
            o->amplitude = NUM();
            if (o->amplitude == 0) die_input(name, "must be nonzero cm");
            o->amp_abs = 1;
        }
        else if (IS("--amp-rel")) {
            o->amp_rel = NUM();
            if (o->amp_rel == 0) die_input(name, "must be nonzero");
        }
        else if (IS("--periods")) o->periods = parse_int(name, VAL(), 1, 10000000);
        else if (IS("--samples")) o->samples = parse_int(name, VAL(), 1, 100000);
        else if (IS("--csv")) o->csv = VAL();
        else if (IS("--format")) {
            const char *s = VAL();
            if (strcmp(s, "human") == 0) o->kv = 0;
            else if (strcmp(s, "kv") == 0) o->kv = 1;
            else die_input(name, "unknown format '%s' (known: human, kv)", s);
        }
        else if (IS("--out")) o->out = VAL();
        else die_input(name, "unknown option");
#undef IS
#undef VAL
#undef NUM
    }
    if (o->damp_given && o->damp_rule)
        die_input("--damp", "give either --damp or --damp-fraction, not both");
    if (o->mode == MODE_COLLIDE && isnan(o->v))
        die_input("--v", "required in mode collide (impact speed in cm/s)");
    if (o->mode != MODE_COLLIDE && !isnan(o->v))
        die_input("--v", "only for mode collide");
    if (o->flat && !isnan(o->r2))
        die_input("--flat", "give either --r2 or --flat, not both");
    if (o->mode == MODE_RESTITUTION && !isnan(o->v_min) && !isnan(o->v_max) && !(o->v_max > o->v_min))
        die_input("--v-max", "must exceed --v-min (got %g <= %g)", o->v_max, o->v_min);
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
    double r2 = o->flat ? SAND_FLAT : isnan(o->r2) ? o->r1 : o->r2;
    sand_pair p;
    if (sand_pair_init(&p, &mat, o->r1, r2)) die_input("--r1", "%s", sand_errmsg());
    if (sandref_config_init(cfg, &p)) die_input("--material", "%s", sand_errmsg());
    cfg->h_asp = o->h_asp;
    cfg->yield = mat.yield;
    if (o->h_asp > 0 && !(mat.yield > 0))
        die_input("--yield", "must be > 0 dyn/cm^2 with --h-asp (material '%s' has none)", mat.name);
    cfg->damp_c = o->damp_rule ? sand_pair_damping(&p, o->damp_fraction, o->damp_periods) : o->damp;
    cfg->rtol = o->rtol;
    cfg->atol = o->atol;
    cfg->t_max = o->t_max;
    cfg->gap = o->gap;
    if (sandref_config_check(cfg)) die_input("--rtol", "%s", sand_errmsg());
}

/* ------------------------------------------------------------------ */
/* Output: to memory first, then to the file in one rename.            */

static int write_whole(const char *path, const char *buf, size_t len)
{
    if (!path || strcmp(path, "-") == 0)
        return fwrite(buf, 1, len, stdout) == len && fflush(stdout) == 0 ? 0 : -1;
    size_t n = strlen(path) + 32;
    char *tmp = malloc(n);
    if (!tmp) return -1;
    snprintf(tmp, n, "%s.tmp.%ld", path, (long)getpid());
    FILE *f = fopen(tmp, "w");
    int ok = f && fwrite(buf, 1, len, f) == len;
    if (f && fclose(f) != 0) ok = 0;
    if (ok && rename(tmp, path) != 0) ok = 0;
    if (!ok) remove(tmp);
    free(tmp);
    return ok ? 0 : -1;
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
                "E_asp=%.15g\nE_damp=%.15g\nE_break=%.15g\nE_err=%.6g\nn_steps=%ld\nn_rhs=%ld\n"
                "n_events=%d\n", outcome, r->v_in, r->v_out, r->e, r->t_touch, r->t_contact,
                r->delta_max, r->delta_turn, r->E_in, r->E_kin, r->E_el, r->E_asp, r->E_damp,
                r->E_break, r->E_err, r->n_steps, r->n_rhs, r->n_events);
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
               "                   + damping %.6g + breaking %.6g + residual %.3g (%.2g relative)\n",
            r->E_in, r->E_kin, r->E_el, r->E_asp, r->E_damp, r->E_break, r->E_err, r->E_err / r->E_in);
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
    if (sandref_collide(cfg, o->v, &r)) return 1;
    print_collision(f, o, &r);
    return 0;
}

static int run_vcrit(FILE *f, const options *o, const sandref_config *cfg)
{
    sandref_vcrit_result r;
    if (sandref_vcrit(cfg, o->vtol, &r)) return 1;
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
    double hi = isnan(o->v_max) ? 100.0 * p->v_crit : o->v_max;
    if (!(hi > lo)) die_input("--v-max", "must exceed --v-min (got %g <= %g)", hi, lo);
    fprintf(f, "# sand-ref restitution: %s r1=%g cm r2=%g cm h_asp=%g cm yield=%g dyn/cm^2 damp_c=%g g/s rtol=%g\n"
               "# units: cm/s, s, cm, erg\n", p->mat.name, p->r1, p->r2, cfg->h_asp, cfg->yield,
            cfg->damp_c, cfg->rtol);
    fprintf(f, "v_in,outcome,v_out,e,t_contact,delta_max,E_in,E_asp,E_damp,E_break,E_err\n");
    for (int k = 0; k < o->n; k++) {
        double u = (double)k / (o->n - 1);
        double v = o->log_spacing ? lo * pow(hi / lo, u) : lo + (hi - lo) * u;
        sandref_result r;
        if (sandref_collide(cfg, v, &r)) return 1;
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

static int run_vibrate(FILE *f, const options *o, const sandref_config *cfg)
{
    const sand_pair *p = &cfg->pair;
    double A = o->amp_abs ? o->amplitude : o->amp_rel * p->delta0;
    if (!(p->delta0 + A > -p->delta_c))
        die_input(o->amp_abs ? "--amplitude" : "--amp-rel",
                  "delta0 + amplitude must exceed -delta_c = %g cm (got %g cm)", -p->delta_c, p->delta0 + A);
    char *sbuf = NULL;
    size_t slen = 0;
    FILE *s = NULL;
    if (o->csv) {
        s = open_memstream(&sbuf, &slen);
        if (!s) { fprintf(stderr, "sand-ref: --csv: out of memory\n"); return 1; }
        fprintf(s, "# sand-ref vibrate: %s r1=%g cm r2=%g cm amplitude=%g cm damp_c=%g g/s rtol=%g\n"
                   "# units: s, cm, cm/s, erg; E_pot = V(delta) - V(delta0)\n"
                   "t,delta,v,E_kin,E_pot,E_damp,E_tot\n", p->mat.name, p->r1, p->r2, A,
                cfg->damp_c, cfg->rtol);
    }
    sandref_vibration r;
    int rc = sandref_vibrate(cfg, A, o->periods, o->samples, s ? sample_csv : NULL, s, &r);
    if (s) fclose(s);
    if (rc) { free(sbuf); return 1; }
    if (o->csv && write_whole(o->csv, sbuf, slen)) {
        fprintf(stderr, "sand-ref: --csv: cannot write '%s': %s\n", o->csv, strerror(errno));
        free(sbuf);
        return 1;
    }
    free(sbuf);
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

int main(int argc, char **argv)
{
    options o;
    parse(argc, argv, &o);
    sandref_config cfg;
    setup(&o, &cfg);
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    if (!f) { fprintf(stderr, "sand-ref: out of memory\n"); return 1; }
    if (o.mode != MODE_RESTITUTION) {
        if (!o.kv) fprintf(f, "sand-ref %s (%s)\n", argv[1], sand_version());
        describe(f, &o, &cfg);
    }
    int rc = 1;
    switch (o.mode) {
    case MODE_COLLIDE: rc = run_collide(f, &o, &cfg); break;
    case MODE_VCRIT: rc = run_vcrit(f, &o, &cfg); break;
    case MODE_RESTITUTION: rc = run_restitution(f, &o, &cfg); break;
    case MODE_VIBRATE: rc = run_vibrate(f, &o, &cfg); break;
    }
    fclose(f);
    if (rc) {
        fprintf(stderr, "sand-ref: %s\n", sand_errmsg());
        free(buf);
        return 1;
    }
    if (write_whole(o.out, buf, len)) {
        fprintf(stderr, "sand-ref: --out: cannot write '%s': %s\n", o.out ? o.out : "-", strerror(errno));
        free(buf);
        return 1;
    }
    free(buf);
    return 0;
}
