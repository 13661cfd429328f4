/* cases_lammps_sand.c — sand's contact law inside LAMMPS (lammps/,
 * sand-lammps, issue 16) against sand itself: the same scene exported by
 * `sand export-lammps` and run under sand-lammps on 1 and 2 MPI ranks,
 * beside the same scene stepped by libsand as `sand run` does.
 *
 *   lammps-sand-vcrit        the stick/bounce threshold of a head-on 0.6 um
 *                            silica pair: sand's, by bisection; sand-lammps
 *                            sticks just below it and bounces just above;
 *   lammps-sand-restitution  e(v) of that pair at 20, 40 and 100 cm/s;
 *   lammps-sand-chain        the 50-grain chain pulse: every grain's final
 *                            position and velocity, the energies;
 *   lammps-sand-aggregate    a 2,000-grain PCA aggregate struck by two wall
 *                            spheres with every channel on (asperity loss,
 *                            rolling, sliding, twisting slips, damping,
 *                            breaks, the wall's work): every energy term
 *                            and the contact counts.
 *
 * Rows only where configure built sand-lammps (make validate names it:
 * SAND_LAMMPS_BIN; SAND_MPIRUN, default mpirun); otherwise skipped with
 * the reason. About 40 s of CPU, most of it the aggregate. */
#include "config.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <sys/wait.h>
#include "val.h"

#define LS_MAXCOL 64

/* One sand-lammps run: its last thermo row and last dump frame. */
typedef struct ls_run {
    int ok;
    char why[512];
    int ncol;
    double col[LS_MAXCOL];   /* step time f_sandc[1..] (v_w*) */
    size_t n;
    double (*x)[3], (*v)[3]; /* by atom id - 1 */
} ls_run;

static void ls_free(ls_run *r)
{
    free(r->x);
    free(r->v);
    memset(r, 0, sizeof *r);
}

/* The reason to skip, or NULL. */
static const char *ls_missing(void)
{
    const char *bin = getenv("SAND_LAMMPS_BIN");
    if (!bin || !*bin)
        return "sand-lammps not built (configure: liblammps-dev, libfmt-dev, openmpi-bin, libopenmpi-dev), or not "
               "run by make validate (SAND_LAMMPS_BIN)";
    if (access(bin, X_OK) != 0) return "SAND_LAMMPS_BIN is not an executable";
    return NULL;
}

static int ls_scene(sand_scene *sc, const char *name, const char *text, const char *const *sets, int n)
{
    return text ? sand_scene_parse(sc, text, name, sets, n) : sand_scene_open(sc, name, sets, n);
}

/* Export the scene into a fresh directory (dir, room for 256). */
static int ls_export(const sand_scene *sc, char *dir)
{
    const char *tmp = getenv("TMPDIR");
    snprintf(dir, 256, "%s/sand-lammps-val.XXXXXX", tmp && *tmp ? tmp : "/tmp");
    if (!mkdtemp(dir)) return sand_error(SAND_EIO, "%s: cannot create", dir);
    return sand_scene_export_lammps(sc, dir);
}

static void ls_rmdir(const char *dir)
{
    char cmd[400];
    if (strchr(dir, '\'')) return;
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0) fprintf(stderr, "sand-validate: cannot remove %s\n", dir);
}

/* The deck's step count ("run N"). */
static long ls_steps(const char *dir)
{
    char path[400], line[512];
    snprintf(path, sizeof path, "%s/in.sand", dir);
    FILE *f = fopen(path, "r");
    long n = -1;
    if (!f) return -1;
    while (fgets(line, sizeof line, f))
        if (sscanf(line, "run %ld", &n) == 1) break;
    fclose(f);
    return n;
}

static void ls_read_log(ls_run *r, const char *path)
{
    FILE *f = fopen(path, "r");
    char line[8192];
    int in = 0;
    if (!f) { snprintf(r->why, sizeof r->why, "%s: no log", path); return; }
    while (fgets(line, sizeof line, f)) {
        char *p = line;
        while (*p == ' ') p++;
        if (!strncmp(p, "Step ", 5)) { in = 1; continue; }
        if (!strncmp(p, "Loop time", 9)) { in = 0; r->ok = r->ncol > 0; continue; }
        if (!in) continue;
        double v[LS_MAXCOL];
        int n = 0;
        char *e;
        for (char *q = p; n < LS_MAXCOL; q = e) {
            v[n] = strtod(q, &e);
            if (e == q) break;
            n++;
        }
        if (n > 2) { memcpy(r->col, v, sizeof v); r->ncol = n; }
    }
    fclose(f);
    if (!r->ok) snprintf(r->why, sizeof r->why, "%s: no complete run in the log", path);
}

/* The last frame of the dump (id type radius x y z vx vy vz). */
static void ls_read_dump(ls_run *r, const char *path)
{
    FILE *f = fopen(path, "r");
    char line[512];
    if (!f) return;
    size_t n = 0;
    while (fgets(line, sizeof line, f)) {
        if (!strncmp(line, "ITEM: NUMBER OF ATOMS", 21)) {
            if (!fgets(line, sizeof line, f)) break;
            n = strtoul(line, NULL, 10);
            if (n != r->n) {
                free(r->x); free(r->v);
                r->x = calloc(n, sizeof *r->x);
                r->v = calloc(n, sizeof *r->v);
                r->n = r->x && r->v ? n : 0;
            }
        } else if (!strncmp(line, "ITEM: ATOMS", 11)) {
            for (size_t k = 0; k < n && fgets(line, sizeof line, f); k++) {
                long id;
                int t;
                double rad, x[3], v[3];
                if (sscanf(line, "%ld %d %lf %lf %lf %lf %lf %lf %lf", &id, &t, &rad, &x[0], &x[1], &x[2], &v[0],
                           &v[1], &v[2]) == 9 && id >= 1 && (size_t)id <= r->n) {
                    memcpy(r->x[id - 1], x, sizeof x);
                    memcpy(r->v[id - 1], v, sizeof v);
                }
            }
        }
    }
    fclose(f);
}

/* Run the exported deck in dir on np ranks. */
static void ls_exec(const char *dir, int np, ls_run *r)
{
    memset(r, 0, sizeof *r);
    const char *bin = getenv("SAND_LAMMPS_BIN"), *mpirun = getenv("SAND_MPIRUN");
    if (!mpirun || !*mpirun) mpirun = "mpirun";
    if (strchr(dir, '\'') || strchr(bin, '\'') || strchr(mpirun, '\'')) {
        snprintf(r->why, sizeof r->why, "a quote in a path");
        return;
    }
    char cmd[2048], path[400];
    snprintf(path, sizeof path, "%s/frames.lammpstrj", dir);
    remove(path);
    snprintf(cmd, sizeof cmd,
             "cd '%s' && '%s' --allow-run-as-root --oversubscribe -np %d '%s' -in in.sand -var dir . -log log.%d "
             "-screen none -nocite > run.%d.out 2>&1",
             dir, mpirun, np, bin, np, np);
    int st = system(cmd);
    if (!WIFEXITED(st) || WEXITSTATUS(st) != 0) {
        char out[400], line[512] = "";
        snprintf(out, sizeof out, "%s/log.%d", dir, np);
        FILE *f = fopen(out, "r");
        if (f) {
            char l[512];
            while (fgets(l, sizeof l, f))
                if (!strncmp(l, "ERROR", 5)) snprintf(line, sizeof line, "%s", l);
            fclose(f);
        }
        line[strcspn(line, "\n")] = 0;
        snprintf(r->why, sizeof r->why, "sand-lammps on %d ranks failed (exit %d)%s%s", np,
                 WIFEXITED(st) ? WEXITSTATUS(st) : -1, *line ? ": " : "", line);
        return;
    }
    snprintf(path, sizeof path, "%s/log.%d", dir, np);
    ls_read_log(r, path);
    snprintf(path, sizeof path, "%s/frames.lammpstrj", dir);
    ls_read_dump(r, path);
}

/* The scene stepped by libsand as sand run does, steps steps. */
static int ls_sand(const sand_scene *sc, long steps, sand_sim **out)
{
    sand_sim *sim = NULL;
    int rc = sand_scene_build(sc, &sim);
    if (!rc) rc = sand_sim_prepare(sim);
    for (long k = 0; !rc && k < steps; k++) rc = sand_sim_step(sim);
    if (rc) { sand_sim_free(sim); sim = NULL; }
    *out = sim;
    return rc;
}

/* Thermo columns: step time, then sand's energy terms, contacts, made, broken. */
static int ls_nterms(void)
{
    sand_energy e;
    memset(&e, 0, sizeof e);
    sand_energy_term t[SAND_ENERGY_TERMS_MAX];
    return sand_energy_terms(&e, t);
}
#define COL_TERM(k) (2 + (k))
#define COL_CONTACTS (2 + ls_nterms())
#define COL_MADE (3 + ls_nterms())
#define COL_BROKEN (4 + ls_nterms())

static const char *const pair_sets_fmt = "geometry.speed=%.17g";

/* A head-on pair-equal collision at v: sand-lammps on np ranks (*broke,
 * *ke the final translational kinetic energy); ok 0 with r->why. */
static int pair_lammps(double v, int np, int *broke, double *ke, char *why, size_t len)
{
    char set[64], dir[256];
    snprintf(set, sizeof set, pair_sets_fmt, v);
    const char *sets[] = {set};
    sand_scene sc;
    if (ls_scene(&sc, "pair-equal", NULL, sets, 1) || ls_export(&sc, dir)) {
        snprintf(why, len, "export: %s", sand_errmsg());
        return 0;
    }
    ls_run r;
    ls_exec(dir, np, &r);
    ls_rmdir(dir);
    if (!r.ok) { snprintf(why, len, "%s", r.why); ls_free(&r); return 0; }
    *broke = r.col[COL_BROKEN] > 0;
    *ke = r.col[COL_TERM(0)];
    ls_free(&r);
    return 1;
}

static int pair_sand(double v, int *broke, double *ke, long *steps)
{
    char set[64], dir[256];
    snprintf(set, sizeof set, pair_sets_fmt, v);
    const char *sets[] = {set};
    sand_scene sc;
    if (ls_scene(&sc, "pair-equal", NULL, sets, 1)) return 0;
    /* the deck's step count, from an export */
    if (ls_export(&sc, dir)) return 0;
    *steps = ls_steps(dir);
    ls_rmdir(dir);
    sand_sim *sim;
    if (ls_sand(&sc, *steps, &sim)) return 0;
    sand_counts c;
    sand_sim_counts(sim, &c);
    sand_energy e;
    sand_sim_energy(sim, &e);
    *broke = c.broken > 0;
    *ke = e.kin_trans;
    sand_sim_free(sim);
    return 1;
}

static int begin(val_row *r, const char *id, const char *q, const char *unit)
{
    val_row_init(r, id, q, unit);
    const char *why = ls_missing();
    if (why) {
        r->status = VAL_SKIP;
        val_note(r, "%s", why);
        return 0;
    }
    return 1;
}

static int case_vcrit(val_ctx *c, val_row *r)
{
    (void)c;
    if (!begin(r, "lammps-sand-vcrit", "stick/bounce threshold, head-on 0.6 um silica pair (pair-equal): sand "
               "(simulated) and sand-lammps on 1 and 2 ranks (reference)", "cm/s"))
        return 0;
    /* sand's threshold by bisection to 1e-6 */
    double lo = 5, hi = 30;
    int b;
    double ke;
    long steps;
    for (int it = 0; it < 30 && hi - lo > 1e-6 * lo; it++) {
        double m = 0.5 * (lo + hi);
        if (!pair_sand(m, &b, &ke, &steps)) { r->status = VAL_FAIL; val_note(r, "sand: %s", sand_errmsg()); return 0; }
        if (b) hi = m; else lo = m;
    }
    double vc = 0.5 * (lo + hi), eps = 1e-4;
    r->simulated = vc;
    snprintf(r->formula, sizeof r->formula, "sand-lammps sticks at v_crit (1 - %g) and bounces at v_crit (1 + %g)",
             eps, eps);
    r->tol = eps;
    snprintf(r->tol_source, sizeof r->tol_source,
             "the bracket: the same law and step, so the same threshold to round-off; 1e-4 keeps it to four runs");
    int agree = 1;
    for (int np = 1; np <= 2; np++) {
        int b_lo, b_hi;
        char why[512];
        if (!pair_lammps(vc * (1 - eps), np, &b_lo, &ke, why, sizeof why) ||
            !pair_lammps(vc * (1 + eps), np, &b_hi, &ke, why, sizeof why)) {
            r->status = VAL_FAIL;
            val_note(r, "%s", why);
            return 0;
        }
        if (b_lo || !b_hi) {
            agree = 0;
            r->status = VAL_FAIL;
            val_note(r, "%d ranks: %s at v_crit (1 - 1e-4), %s at v_crit (1 + 1e-4)", np, b_lo ? "bounces" : "sticks",
                     b_hi ? "bounces" : "sticks");
        }
    }
    r->reference = agree ? vc : NAN;
    val_note(r, "sand's v_crit %.7f cm/s by bisection to 1e-6 (sand run pair-equal --set geometry.speed=V); "
             "sand-lammps on 1 and 2 ranks: %s", vc, agree ? "sticks below, bounces above" : "disagrees");
    return 0;
}

static int case_restitution(val_ctx *c, val_row *r)
{
    (void)c;
    if (!begin(r, "lammps-sand-restitution", "rebound energy of a head-on 0.6 um silica pair at 20, 40, 100 cm/s "
               "(pair-equal): sand (simulated) and sand-lammps on 1 and 2 ranks (reference), largest difference", "erg"))
        return 0;
    static const double speeds[] = {20, 40, 100};
    double worst = 0;
    r->tol = 1e-9;
    snprintf(r->tol_source, sizeof r->tol_source,
             "round-off: the same law in the same order, but LAMMPS kicks by (dt/2m) f, sand by (dt/2)(1/m) f, an "
             "ulp a step; measured <= 1e-13 (note)");
    snprintf(r->formula, sizeof r->formula, "e = sqrt(KE_out / KE_in) from the final translational kinetic energy");
    for (size_t k = 0; k < sizeof speeds / sizeof *speeds; k++) {
        int bs, bl;
        double kes, kel;
        long steps;
        if (!pair_sand(speeds[k], &bs, &kes, &steps)) { r->status = VAL_FAIL; val_note(r, "sand: %s", sand_errmsg()); return 0; }
        for (int np = 1; np <= 2; np++) {
            char why[512];
            if (!pair_lammps(speeds[k], np, &bl, &kel, why, sizeof why)) {
                r->status = VAL_FAIL;
                val_note(r, "%s", why);
                return 0;
            }
            double d = val_rel(kel, kes);
            if (d > worst) { worst = d; r->simulated = kes; r->reference = kel; }
            if (np == 1 && k == 0) { r->simulated = kes; r->reference = kel; }
            val_check(r, "sand-lammps vs sand, final kinetic energy", kel, kes, r->tol);
            if (bs != bl) { r->status = VAL_FAIL; val_note(r, "%g cm/s on %d ranks: the outcome differs", speeds[k], np); }
            if (np == 1) val_note(r, "%g cm/s: %s, KE %.10g erg (sand)", speeds[k], bs ? "bounces" : "sticks", kes);
        }
    }
    val_note(r, "largest relative difference %.2g over 3 speeds x 2 rank counts", worst);
    return 0;
}

/* The largest difference of the final positions and velocities, and of
 * the energy terms (relative to the energy scale), sand against a run. */
typedef struct ls_diff {
    double dx, dv, dE, scale;
    int dcontacts, dmade, dbroken;
} ls_diff;

static ls_diff ls_compare(const sand_sim *sim, const ls_run *r)
{
    ls_diff d = {0};
    size_t n = sand_sim_grain_count(sim);
    double vmax = 0;
    for (size_t i = 0; i < n; i++) {
        const sand_grain *g = sand_sim_grain(sim, i);
        for (int k = 0; k < 3; k++) vmax = fmax(vmax, fabs(g->v[k]));
    }
    for (size_t i = 0; i < n && i < r->n; i++) {
        const sand_grain *g = sand_sim_grain(sim, i);
        for (int k = 0; k < 3; k++) {
            d.dx = fmax(d.dx, fabs(r->x[i][k] - g->x[k]));
            d.dv = fmax(d.dv, fabs(r->v[i][k] - g->v[k]) / vmax);
        }
    }
    if (r->n < n) d.dx = d.dv = INFINITY;
    sand_energy e;
    sand_sim_energy(sim, &e);
    sand_energy_term t[SAND_ENERGY_TERMS_MAX];
    int nt = sand_energy_terms(&e, t);
    d.scale = e.scale;
    for (int k = 0; k < nt; k++) {
        double x = fabs(r->col[COL_TERM(k)] - t[k].value) / e.scale;
        if (x > d.dE) d.dE = x;
    }
    sand_counts c;
    sand_sim_counts(sim, &c);
    d.dcontacts = (int)(r->col[COL_CONTACTS] - (double)sand_sim_contact_count(sim));
    d.dmade = (int)(r->col[COL_MADE] - (double)c.made);
    d.dbroken = (int)(r->col[COL_BROKEN] - (double)c.broken);
    return d;
}

/* A scene under sand and under sand-lammps on 1 and 2 ranks; the checks
 * of positions (dx relative to xscale), velocities, energies. */
static int scene_case(val_row *r, const char *name, const char *text, const char *const *sets, int nsets,
                      double xscale, double tol_x, double tol_v, double tol_E, int counts_exact)
{
    sand_scene sc;
    char dir[256];
    if (ls_scene(&sc, name, text, sets, nsets) || ls_export(&sc, dir)) {
        r->status = VAL_FAIL;
        val_note(r, "export: %s", sand_errmsg());
        return 0;
    }
    long steps = ls_steps(dir);
    double t0 = val_cpu_now();
    sand_sim *sim;
    if (ls_sand(&sc, steps, &sim)) {
        r->status = VAL_FAIL;
        val_note(r, "sand: %s", sand_errmsg());
        ls_rmdir(dir);
        return 0;
    }
    double cpu_sand = val_cpu_now() - t0;
    sand_counts cnt;
    sand_sim_counts(sim, &cnt);
    for (int np = 1; np <= 2; np++) {
        ls_run run;
        ls_exec(dir, np, &run);
        if (!run.ok) {
            r->status = VAL_FAIL;
            val_note(r, "%s", run.why);
            ls_free(&run);
            break;
        }
        ls_diff d = ls_compare(sim, &run);
        char what[96];
        snprintf(what, sizeof what, "%d rank%s: positions", np, np > 1 ? "s" : "");
        val_check(r, what, d.dx / xscale + 1.0, 1.0, tol_x);
        snprintf(what, sizeof what, "%d rank%s: velocities", np, np > 1 ? "s" : "");
        val_check(r, what, d.dv + 1.0, 1.0, tol_v);
        snprintf(what, sizeof what, "%d rank%s: energy terms", np, np > 1 ? "s" : "");
        val_check(r, what, d.dE + 1.0, 1.0, tol_E);
        if (counts_exact && (d.dcontacts || d.dmade || d.dbroken)) {
            r->status = VAL_FAIL;
            val_note(r, "%d ranks: contacts %+d, made %+d, broken %+d against sand", np, d.dcontacts, d.dmade,
                     d.dbroken);
        }
        if (np == 1) { r->simulated = d.dx / xscale; }
        else r->reference = d.dx / xscale;
        val_note(r, "%d rank%s: max |dx| %.2g of the scale, |dv| %.2g of max |v|, energy terms %.2g of the energy "
                 "scale %.3g erg", np, np > 1 ? "s" : "", d.dx / xscale, d.dv, d.dE, d.scale);
        ls_free(&run);
    }
    val_note(r, "%ld steps; %llu made, %llu broken, %zu live contacts, events roll %llu slide %llu twist %llu "
             "asperity %llu (sand, %.2g s CPU)", steps, (unsigned long long)cnt.made, (unsigned long long)cnt.broken,
             sand_sim_contact_count(sim), (unsigned long long)cnt.events[SAND_CHANNEL_ROLL],
             (unsigned long long)cnt.events[SAND_CHANNEL_SLIDE], (unsigned long long)cnt.events[SAND_CHANNEL_TWIST],
             (unsigned long long)cnt.events[SAND_CHANNEL_ASPERITY], cpu_sand);
    sand_sim_free(sim);
    ls_rmdir(dir);
    return 0;
}

static int case_chain(val_ctx *c, val_row *r)
{
    (void)c;
    if (!begin(r, "lammps-sand-chain", "chain of 50 x 0.6 um silica carrying a pulse (chain50): largest position "
               "difference, sand-lammps on 1 (simulated) and 2 ranks (reference) against sand", "delta0/2"))
        return 0;
    sand_scene sc0;
    sand_pair p;
    if (ls_scene(&sc0, "chain50", NULL, NULL, 0) || sand_pair_init(&p, &sc0.mat, 0.6e-4, 0.6e-4)) {
        r->status = VAL_FAIL;
        val_note(r, "%s", sand_errmsg());
        return 0;
    }
    const char *sets[] = {"output.xyz_interval=2.5e-7"};
    r->analytic = 0;
    snprintf(r->formula, sizeof r->formula, "0: the same trajectories (sand run chain50)");
    r->tol = 1e-9;
    snprintf(r->tol_source, sizeof r->tol_source, "round-off: the same law in the same order but for LAMMPS's "
             "kick (dt/2m) f against sand's (dt/2)(1/m) f; measured (note)");
    return scene_case(r, "chain50", NULL, sets, 1, 0.5 * p.delta0, 1e-9, 1e-9, 1e-12, 1);
}

/* A 2,000-grain PCA aggregate of 0.6 um silica struck at 2 m/s by two
 * 100 um wall spheres 0.1 um away on either side, every channel on
 * (asperities at the calibrated h): it forms contacts with an asperity
 * loss, slips in every mode, breaks contacts, and the walls work on it.
 * The walls face each other so that two ranks, cutting the box (wall
 * centres included) in the middle, share the grains and their contacts. */
static const char agg_scene[] =
    "description = \"2000-grain PCA aggregate struck by two wall spheres, every channel on\";\n"
    "geometry = { kind = \"pca\"; n = 2000; radius = 0.6e-4; };\n"
    "channels = { asperity = { on = true; h = 3.3e-7; }; };\n"
    "walls = ( { radius = 1e-2; at = \"-z\"; speed = 200.0; gap = 1e-5; },\n"
    "          { radius = 1e-2; at = \"+z\"; speed = 200.0; gap = 1e-5; } );\n"
    "time = { duration = 3e-7; };\n"
    "output = { csv_interval = 3e-8; xyz_interval = 3e-7; };\n";

static int case_aggregate(val_ctx *c, val_row *r)
{
    (void)c;
    if (!begin(r, "lammps-sand-aggregate", "2,000-grain PCA aggregate struck by two wall spheres, every channel on: "
               "largest position difference, sand-lammps on 1 (simulated) and 2 ranks (reference) against sand",
               "radius"))
        return 0;
    r->analytic = 0;
    snprintf(r->formula, sizeof r->formula, "0: the same trajectories (the scene in validation/cases_lammps_sand.c)");
    r->tol = 1e-6;
    snprintf(r->tol_source, sizeof r->tol_source,
             "round-off grown over 3,326 steps of a many-body (chaotic) run: measured (note); positions 1e-6 of a "
             "radius, energies 1e-9 of the energy scale, contact counts exact");
    return scene_case(r, "agg2000", agg_scene, NULL, 0, 0.6e-4, 1e-6, 1e-6, 1e-9, 1);
}

const val_case val_cases_lammps_sand[] = {
    {"lammps-sand-vcrit", 0, case_vcrit},
    {"lammps-sand-restitution", 0, case_restitution},
    {"lammps-sand-chain", 0, case_chain},
    {"lammps-sand-aggregate", 0, case_aggregate},
    {NULL, 0, NULL},
};
