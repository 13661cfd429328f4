/* test-scene.c — scene files: values read as written, defaults, --set
 * overrides, the round trip through the printer, and one-line errors
 * that name file:line and the field for every kind of bad input. */
#include "config.h"
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "sand.h"
#include "tap.h"

static char srcdir[1024];

/* The text sand_scene_print writes, in a malloc'd string. */
static char *print_scene(const sand_scene *s)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *fp = open_memstream(&buf, &len);
    sand_scene_print(s, fp);
    fclose(fp);
    return buf;
}

/* The line of a test data file that carries the marker ERROR-HERE,
 * found by reading the file (independent of the parser). */
static int marked_line(const char *path)
{
    FILE *fp = fopen(path, "r");
    char line[512];
    int n = 0, found = 0;
    if (!fp) return -1;
    while (fgets(line, sizeof line, fp)) {
        n++;
        if (strstr(line, "ERROR-HERE")) { found = n; break; }
    }
    fclose(fp);
    return found;
}

static void data_path(char *buf, size_t len, const char *name)
{
    snprintf(buf, len, "%s/tests/data/%s", srcdir, name);
}

/* Every built-in scene parses, prints, and reads back to the same text. */
static void test_builtins_round_trip(void)
{
    int n = 0, ok_parse = 0, ok_trip = 0;
    for (const sand_scene_builtin *b = sand_scene_builtins; b->name; b++) {
        sand_scene s, t;
        n++;
        if (sand_scene_open(&s, b->name, NULL, 0)) {
            tap_diag("%s: %s", b->name, sand_errmsg());
            continue;
        }
        ok_parse += strcmp(s.name, b->name) == 0;
        char *text = print_scene(&s);
        if (sand_scene_parse(&t, text, "printed", NULL, 0) == SAND_OK) {
            char *again = print_scene(&t);
            /* The doubles are printed so that they read back exactly. */
            int same = strcmp(text, again) == 0 && memcmp(&s.mat, &t.mat, sizeof s.mat) == 0 &&
                       s.time.duration == t.time.duration && s.seed == t.seed &&
                       s.geometry.kind == t.geometry.kind && s.n_walls == t.n_walls;
            ok_trip += same;
            if (!same) tap_diag("%s: printed scene differs when read back", b->name);
            free(again);
        } else {
            tap_diag("%s: printed scene does not parse: %s", b->name, sand_errmsg());
        }
        free(text);
    }
    tap_ok(n >= 8, "at least 8 built-in scenes (%d)", n);
    tap_ok(ok_parse == n, "every built-in scene parses and keeps its name (%d of %d)", ok_parse, n);
    tap_ok(ok_trip == n, "every built-in scene round-trips through sand_scene_print (%d of %d)", ok_trip, n);
    static const char *const want[] = {"pair-flat", "pair-equal", "vibration", "chain50",
                                       "ice-chain100", "cake-compress", "sound-rbd-weak", "sound-rbd-strong",
                                       "sound-ccp", "sound-ccp-wallgrain"};
    int found = 0;
    for (size_t k = 0; k < sizeof want / sizeof *want; k++) found += sand_scene_builtin_find(want[k]) != NULL;
    tap_ok(found == 10, "the paper's experiments are built in by name (%d of 10)", found);
}

/* Values as written, and the defaults for what a file leaves out. */
static void test_values_and_defaults(void)
{
    const char *text = "geometry = { kind = \"pair\"; r1 = 0.6e-4; r2 = 1e-4; speed = 120; };\n"
                       "time = { duration = 2e-8; };\n";
    sand_scene s;
    int rc = sand_scene_parse(&s, text, "inline", NULL, 0);
    tap_ok(rc == SAND_OK, "a minimal pair scene parses (%s)", rc ? sand_errmsg() : "ok");
    tap_ok(s.geometry.r1 == 0.6e-4 && s.geometry.r2 == 1e-4 && s.geometry.speed == 120.0 &&
               s.time.duration == 2e-8,
           "numbers read as written (the integer 120 as the float 120.0)");
    /* Defaults stated in PD08 sect. 2.3 and in sand.h. */
    tap_ok(s.channels.damping && s.channels.damp_removed == 0.95 && s.channels.damp_periods == 100 &&
               s.channels.damp_c == 0,
           "default damping: 95 %% in 100 periods (PD08 sect. 2.3)");
    tap_ok(s.time.steps_per_period == SAND_STEPS_PER_PERIOD_DEFAULT && s.time.dt == 0 &&
               s.time.integrator == SAND_INT_VERLET,
           "default time step: SAND_STEPS_PER_PERIOD_DEFAULT per period, velocity Verlet");
    tap_ok(strcmp(s.mat.name, "silica") == 0 && s.mat.gamma == 25.0 && s.mat.E == 5.4e11,
           "default material: silica (gamma 25 erg/cm^2, E 5.4e11 dyn/cm^2, PD08 table 1)");
    tap_ok(s.output.csv_interval == 2e-8 / 1000 && s.output.events && s.output.xyz_interval == 0,
           "default output: 1000 rows over the duration, events on, no frames");
    tap_ok(s.geometry.gap == 1e-3 * 0.6e-4, "default pair gap: 1e-3 r1");

    /* A material field by field, without a preset. */
    const char *mat = "material = { name = \"rock\"; E = 1e11; nu = 0.2; gamma = 10.0; rho = 3.0; "
                      "xi_crit = 1e-7; };\n"
                      "geometry = { kind = \"chain\"; n = 5; radius = 1e-4; };\n"
                      "time = { duration = 1e-8; };\n";
    rc = sand_scene_parse(&s, mat, "inline", NULL, 0);
    tap_ok(rc == SAND_OK && strcmp(s.mat.name, "rock") == 0 && s.mat.E == 1e11 && s.mat.nu == 0.2 &&
               s.mat.gamma == 10.0 && s.mat.rho == 3.0 && s.mat.xi_crit == 1e-7 && s.mat.yield == 0 &&
               s.material_preset[0] == '\0' && s.geometry.n == 5 && s.geometry.displacement == 0.5,
           "a material given field by field; chain displacement defaults to 0.5 delta0 (PD08 3.2.2)");
    const char *partial = "material = { E = 1e11; nu = 0.2; gamma = 10.0; rho = 3.0; };\n"
                          "geometry = { kind = \"chain\"; n = 5; radius = 1e-4; };\n"
                          "time = { duration = 1e-8; };\n";
    rc = sand_scene_parse(&s, partial, "inline", NULL, 0);
    tap_ok(rc != SAND_OK && strstr(sand_errmsg(), "inline:1: field 'material.xi_crit': missing"),
           "a material without a preset needs every field: %s", sand_errmsg());
}

/* --set: applied, checked like the file, creating groups as needed. */
static void test_overrides(void)
{
    sand_scene s;
    const char *sets[] = {"time.duration=3e-9", "geometry.n=12", "channels.damping.on=false",
                          "material=ice", "walls[1].speed=2.5", "observers=[\"energies\",\"contacts\"]",
                          "name=short-cake"};
    int rc = sand_scene_open(&s, "cake-compress", sets, 7);
    tap_ok(rc == SAND_OK, "seven --set overrides on a built-in scene (%s)", rc ? sand_errmsg() : "ok");
    tap_ok(s.time.duration == 3e-9 && s.geometry.n == 12 && !s.channels.damping &&
               strcmp(s.mat.name, "ice") == 0 && s.mat.gamma == 370.0 && s.walls[1].speed == 2.5 &&
               s.walls[0].speed == 0 && s.observers == (SAND_OBS_ENERGIES | SAND_OBS_CONTACTS) &&
               strcmp(s.name, "short-cake") == 0,
           "each override took effect; the rest is the built-in's");
    const char *bad_type[] = {"time.duration=abc"};
    rc = sand_scene_open(&s, "pair-equal", bad_type, 1);
    tap_ok(rc != SAND_OK && strstr(sand_errmsg(), "--set time.duration=abc: field 'time.duration': expected a number in (0, 1e6] s, found \"abc\""),
           "--set with a wrong type: %s", sand_errmsg());
    const char *bad_key[] = {"time.dtt=1e-12"};
    rc = sand_scene_open(&s, "pair-equal", bad_key, 1);
    tap_ok(rc != SAND_OK && strstr(sand_errmsg(), "--set time.dtt=1e-12: field 'time.dtt': unknown key in time (known: steps_per_period, dt,"),
           "--set with an unknown key: %s", sand_errmsg());
    const char *bad_range[] = {"geometry.speed=-1"};
    rc = sand_scene_open(&s, "pair-equal", bad_range, 1);
    tap_ok(rc != SAND_OK && strstr(sand_errmsg(), "--set geometry.speed=-1: field 'geometry.speed': expected a number in [0, 3e6] cm/s, found -1"),
           "--set out of range: %s", sand_errmsg());
    const char *bad_form[] = {"time.duration"};
    rc = sand_scene_open(&s, "pair-equal", bad_form, 1);
    tap_ok(rc != SAND_OK && strstr(sand_errmsg(), "expected KEY=VALUE"), "--set without '=': %s",
           sand_errmsg());
    /* libconfig needs 5000000000L; --set adds the L, the printer writes it. */
    const char *big[] = {"seed=5000000000"};
    rc = sand_scene_open(&s, "pair-equal", big, 1);
    char *text = rc == SAND_OK ? print_scene(&s) : NULL;
    sand_scene t;
    int back = text && sand_scene_parse(&t, text, "printed", NULL, 0) == SAND_OK && t.seed == 5000000000ull;
    tap_ok(rc == SAND_OK && s.seed == 5000000000ull && back, "a 64-bit seed survives --set and the printer");
    free(text);
    /* A kind change keeps the other kind's keys, which are then unknown. */
    const char *kind[] = {"geometry.kind=chain"};
    rc = sand_scene_open(&s, "pair-equal", kind, 1);
    tap_ok(rc != SAND_OK && strstr(sand_errmsg(), "builtin:pair-equal:") &&
               strstr(sand_errmsg(), "unknown key for geometry kind \"chain\""),
           "keys of another geometry kind are rejected with their line: %s", sand_errmsg());
}

/* Each bad file: file:line of the offending setting, the field, one line. */
static void test_bad_files(void)
{
    static const struct {
        const char *file, *field, *what;
    } cases[] = {
        {"bad-syntax.cfg", NULL, "syntax error"},
        {"bad-unknown-key.cfg", "time.steps_per_periode", "unknown key"},
        {"bad-type.cfg", "geometry.radius", "expected a number in (0, 10] cm, found \"0.6 um\""},
        {"bad-range.cfg", "channels.damping.removed", "expected a number in (0, 1), found 1.5"},
        {"bad-missing-file.cfg", "geometry.path", "cannot open"},
    };
    for (size_t k = 0; k < sizeof cases / sizeof *cases; k++) {
        char path[1100], want[1200];
        data_path(path, sizeof path, cases[k].file);
        int line = marked_line(path);
        sand_scene s;
        int rc = sand_scene_load(&s, path, NULL, 0);
        const char *msg = sand_errmsg();
        snprintf(want, sizeof want, "%s:%d: ", path, line);
        int ok = rc != SAND_OK && line > 0 && strncmp(msg, want, strlen(want)) == 0 &&
                 strstr(msg, cases[k].what) && !strchr(msg, '\n');
        if (cases[k].field) {
            char f[128];
            snprintf(f, sizeof f, "field '%s'", cases[k].field);
            ok = ok && strstr(msg, f);
        }
        tap_ok(ok, "%s: error at line %d: %s", cases[k].file, line, msg);
    }
    char path[1100];
    data_path(path, sizeof path, "no-such-scene.cfg");
    sand_scene s;
    int rc = sand_scene_open(&s, path, NULL, 0);
    tap_ok(rc == SAND_EIO && strstr(sand_errmsg(), "no-such-scene.cfg: cannot open"),
           "a missing scene file: %s", sand_errmsg());
    rc = sand_scene_open(&s, "no-such-builtin", NULL, 0);
    tap_ok(rc != SAND_OK && strstr(sand_errmsg(), "no such built-in scene"), "an unknown scene name: %s",
           sand_errmsg());
    /* Structural checks that are not about one value. */
    const char *nowalls = "geometry = { kind = \"chain\"; n = 5; radius = 1e-4; };\n"
                          "time = { duration = 1e-8; };\nobservers = [ \"wall_force\" ];\n";
    rc = sand_scene_parse(&s, nowalls, "inline", NULL, 0);
    tap_ok(rc != SAND_OK && strstr(sand_errmsg(), "inline:3: field 'observers'"),
           "a wall observer without walls: %s", sand_errmsg());
    const char *cut = "geometry = { kind = \"pca\"; n = 50; radius = 1e-4;\n cut_diameter = 1e-3; };\n"
                      "time = { duration = 1e-8; };\n";
    rc = sand_scene_parse(&s, cut, "inline", NULL, 0);
    tap_ok(rc != SAND_OK && strstr(sand_errmsg(), "field 'geometry.cut_height'"),
           "half a cylinder cut: %s", sand_errmsg());
    const char *notime = "geometry = { kind = \"chain\"; n = 5; radius = 1e-4; };\n";
    rc = sand_scene_parse(&s, notime, "inline", NULL, 0);
    tap_ok(rc != SAND_OK && strstr(sand_errmsg(), "field 'time': missing"), "no time group: %s",
           sand_errmsg());
}

/* A file geometry: the path is taken relative to the scene file. */
static void test_file_geometry(void)
{
    char path[1100];
    data_path(path, sizeof path, "good-file.cfg");
    sand_scene s;
    int rc = sand_scene_load(&s, path, NULL, 0);
    tap_ok(rc == SAND_OK && s.geometry.kind == SAND_GEOM_FILE && strstr(s.geometry.path, "tests/data/two-grains.xyz") &&
               s.seed == 7 && !s.channels.roll && !s.channels.damping && s.time.steps_per_period == 40,
           "good-file.cfg: file geometry resolved next to the scene (%s)", rc ? sand_errmsg() : s.geometry.path);
}

/* time.allow_coarse: off by default, so a step below the integrator's
 * floor (velocity Verlet: 20 steps per period, sand.h) is refused when
 * the simulation is prepared; on, it is accepted as asked. */
static void test_allow_coarse(void)
{
    sand_scene s;
    sand_sim *sim = NULL;
    const char *coarse[] = {"time.steps_per_period=10"};
    int rc = sand_scene_open(&s, "pair-equal", coarse, 1);
    int built = rc == SAND_OK && sand_scene_build(&s, &sim) == SAND_OK;
    rc = built ? sand_sim_prepare(sim) : -1;
    tap_ok(built && !s.time.allow_coarse && rc == SAND_EINVAL &&
               strstr(sand_errmsg(), "steps_per_period") && strstr(sand_errmsg(), "time.allow_coarse"),
           "10 steps per period without time.allow_coarse: refused at prepare: %s", sand_errmsg());
    sand_sim_free(sim);
    sim = NULL;
    const char *allowed[] = {"time.steps_per_period=10", "time.allow_coarse=true"};
    rc = sand_scene_open(&s, "pair-equal", allowed, 2);
    built = rc == SAND_OK && sand_scene_build(&s, &sim) == SAND_OK;
    rc = built ? sand_sim_prepare(sim) : -1;
    tap_ok(built && s.time.allow_coarse && rc == SAND_OK && sand_sim_steps_per_period(sim) == 10,
           "with time.allow_coarse = true: accepted at 10 steps per period (%s)", rc ? sand_errmsg() : "ok");
    sand_sim_free(sim);
    char *text = built ? print_scene(&s) : NULL;
    sand_scene t;
    tap_ok(text && strstr(text, "allow_coarse = true;") &&
               sand_scene_parse(&t, text, "printed", NULL, 0) == SAND_OK && t.time.allow_coarse,
           "the printer writes time.allow_coarse and it reads back");
    free(text);
    const char *bad[] = {"time.allow_coarse=1"};
    rc = sand_scene_open(&s, "pair-equal", bad, 1);
    tap_ok(rc != SAND_OK && strstr(sand_errmsg(), "field 'time.allow_coarse': expected true or false"),
           "time.allow_coarse must be a boolean: %s", sand_errmsg());
}

/* Inputs the fuzzers (tests/fuzz/) found, minimised: each is refused
 * with a one-line message naming file:line, never a crash. */
static void test_fuzz_regressions(void)
{
    static const struct {
        const char *file, *line, *what;
        double radius;
    } xyz[] = {
        /* a column count near LONG_MAX overflowed the int column total */
        {"fuzz-xyz-count.xyz", ":2: ", "count 1 to 1000", 6e-5},
        /* a count line claiming 1e8 grains allocated them all up front */
        {"fuzz-xyz-bigcount.xyz", ":4: ", "expected 100000000 grain lines", 6e-5},
        /* nan (and inf) positions were accepted */
        {"fuzz-xyz-nan.xyz", ":3: ", "column 'pos': expected a finite number", 0},
    };
    for (size_t k = 0; k < sizeof xyz / sizeof *xyz; k++) {
        char path[1100], want[1200];
        data_path(path, sizeof path, xyz[k].file);
        size_t n = 99;
        sand_xyz_grain *g = (sand_xyz_grain *)&n;
        int rc = sand_xyz_read(path, xyz[k].radius, &n, &g);
        const char *msg = sand_errmsg();
        snprintf(want, sizeof want, "%s%s", path, xyz[k].line);
        tap_ok(rc == SAND_EINVAL && n == 0 && g == NULL && strncmp(msg, want, strlen(want)) == 0 &&
                   strstr(msg, xyz[k].what) && !strchr(msg, '\n'),
               "%s: refused: %s", xyz[k].file, msg);
        if (rc == SAND_OK) free(g);
    }
    /* A newline inside a string value: the message escapes it. */
    char path[1100], want[1200];
    data_path(path, sizeof path, "fuzz-newline.cfg");
    sand_scene s;
    int rc = sand_scene_load(&s, path, NULL, 0);
    const char *msg = sand_errmsg();
    snprintf(want, sizeof want, "%s:%d: field 'geometry.path'", path, marked_line(path));
    tap_ok(rc == SAND_EINVAL && strncmp(msg, want, strlen(want)) == 0 && strstr(msg, "no\\nsuch.xyz") &&
               !strchr(msg, '\n'),
           "fuzz-newline.cfg: one line: %s", msg);
    const char *set[] = {"time.dur\nation=1"};
    rc = sand_scene_open(&s, "pair-equal", set, 1);
    msg = sand_errmsg();
    tap_ok(rc == SAND_EINVAL && strstr(msg, "--set time.dur\\nation=1") && !strchr(msg, '\n'),
           "a --set key with a newline: one line: %s", msg);
}


/* The message of parsing text (or "" when it parsed). */
static const char *parse_msg(const char *text, const char *const *sets, int n_sets, sand_scene *s)
{
    return sand_scene_parse(s, text, "inline", sets, n_sets) == SAND_OK ? "" : sand_errmsg();
}

/* Issue 13 item 2: libconfig 1.5 wraps integers beyond 32 bits written
 * without L (4294967298 became 2) and clamps those beyond 64 bits; the
 * scene sees the integer as written, or refuses it. */
static void test_wide_integers(void)
{
    static const char chain[] = "geometry = { kind = \"chain\"; n = %s; radius = 1e-4; };\n"
                                "time = { duration = 1e-8; };\nseed = %s;\n";
    char text[512];
    sand_scene s;
    snprintf(text, sizeof text, chain, "4294967298", "1");
    const char *msg = parse_msg(text, NULL, 0, &s);
    tap_ok(strstr(msg, "inline:1: field 'geometry.n': expected an integer in [2, 1e7], found 4294967298") != NULL,
           "n = 4294967298 is refused as itself (it read as 2): %s", msg);
    snprintf(text, sizeof text, chain, "5", "4294967297");
    msg = parse_msg(text, NULL, 0, &s);
    tap_ok(!msg[0] && s.seed == 4294967297ull, "seed = 4294967297 reads as written (it read as 1): %s",
           msg[0] ? msg : "ok");
    snprintf(text, sizeof text, chain, "5", "0xFFFFFFFF");
    msg = parse_msg(text, NULL, 0, &s);
    tap_ok(!msg[0] && s.seed == 4294967295ull, "seed = 0xFFFFFFFF is 4294967295 (it read as -1): %s",
           msg[0] ? msg : "ok");
    msg = parse_msg("geometry = { kind = \"pair\"; r1 = 1e-4; r2 = 1e-4; speed = 4294967306; };\n"
                    "time = { duration = 1e-8; };\n",
                    NULL, 0, &s);
    tap_ok(strstr(msg, "field 'geometry.speed': expected a number in [0, 3e6] cm/s, found 4294967306") != NULL,
           "speed = 4294967306 is refused (it read as 10.0 cm/s): %s", msg);
    static const char *const huge[] = {"9223372036854775808", "9223372036854775808L", "18446744073709551617",
                                       "0x10000000000000000", "-9223372036854775809"};
    int refused = 0;
    for (size_t k = 0; k < sizeof huge / sizeof *huge; k++) {
        snprintf(text, sizeof text, chain, "5", huge[k]);
        msg = parse_msg(text, NULL, 0, &s);
        refused += strstr(msg, "inline:3: field 'seed': integer") && strstr(msg, "does not fit in 64 bits");
    }
    tap_ok(refused == 5, "seeds beyond 64 bits are refused, not clamped to 2^63 - 1 (%d of 5): %s", refused, msg);
    snprintf(text, sizeof text, chain, "5", "1");
    const char *big[] = {"seed=9223372036854775808"}, *top[] = {"seed=9223372036854775807"};
    msg = parse_msg(text, big, 1, &s);
    int set_refused = strstr(msg, "--set seed=9223372036854775808: field 'seed': integer") != NULL;
    const char *msg2 = parse_msg(text, top, 1, &s);
    tap_ok(set_refused && !msg2[0] && s.seed == 9223372036854775807ull,
           "--set: 2^63 refused, 2^63 - 1 kept (%s)", msg);
    /* an integer in an included file, and the printer's L reads back */
    char path[1100], want[1300];
    data_path(path, sizeof path, "int-wrap.cfg");
    int rc = sand_scene_load(&s, path, NULL, 0);
    snprintf(want, sizeof want, "%s:%d: field 'geometry.n': expected an integer in [2, 1e7], found 4294967298", path,
             marked_line(path));
    tap_ok(rc == SAND_EINVAL && strcmp(sand_errmsg(), want) == 0, "int-wrap.cfg: %s", sand_errmsg());
    data_path(path, sizeof path, "int-seed.cfg");
    rc = sand_scene_load(&s, path, NULL, 0);
    snprintf(want, sizeof want, "%s:%d: field 'seed': integer 9223372036854775808 does not fit", path,
             marked_line(path));
    tap_ok(rc == SAND_EINVAL && strncmp(sand_errmsg(), want, strlen(want)) == 0, "int-seed.cfg: %s", sand_errmsg());
}

/* Issue 13 item 8, the scene parts. */
static void test_set_edges(void)
{
    sand_scene s;
    const char *empty[] = {"time.=1"};
    int rc = sand_scene_open(&s, "pair-equal", empty, 1);
    tap_ok(rc == SAND_EINVAL && strstr(sand_errmsg(), "--set time.=1: '' is not a key name"),
           "--set time.=1 is refused (it was accepted): %s", sand_errmsg());
    const char *two[] = {"time.duration=1e-9; foo=1"};
    rc = sand_scene_open(&s, "pair-equal", two, 1);
    tap_ok(rc == SAND_EINVAL && strstr(sand_errmsg(), "--set time.duration=1e-9; foo=1: expected one value"),
           "--set with two settings in the value is refused (foo was accepted): %s", sand_errmsg());
    const char *bare[] = {"time.duration=1e-9 foo"};
    rc = sand_scene_open(&s, "pair-equal", bare, 1);
    tap_ok(rc == SAND_EINVAL && strstr(sand_errmsg(), "expected a number in (0, 1e6] s, found \"1e-9 foo\""),
           "a value with a stray word is a string, refused by the field: %s", sand_errmsg());
    const char *inc[] = {"time.duration=1\n@include \"/etc/passwd\""};
    rc = sand_scene_open(&s, "pair-equal", inc, 1);
    tap_ok(rc == SAND_EINVAL && strstr(sand_errmsg(), "@include is not allowed here"), "no @include in a --set: %s",
           sand_errmsg());
    /* material.E on a preset: the preset's values, E changed */
    const char *E[] = {"material.E=1e11"};
    rc = sand_scene_open(&s, "ice-chain100", E, 1);
    sand_material ice;
    sand_material_preset("ice", &ice);
    int ok = rc == SAND_OK && s.mat.E == 1e11 && s.mat.gamma == ice.gamma && strcmp(s.material_preset, "ice") == 0;
    rc = sand_scene_open(&s, "chain50", E, 1);
    ok = ok && rc == SAND_OK && s.mat.E == 1e11 && s.mat.gamma == 25.0 && strcmp(s.material_preset, "silica") == 0;
    char *text = rc == SAND_OK ? print_scene(&s) : NULL;
    sand_scene t;
    int back = text && sand_scene_parse(&t, text, "printed", NULL, 0) == SAND_OK && t.mat.E == 1e11 &&
               memcmp(&t.mat, &s.mat, sizeof t.mat) == 0;
    tap_ok(ok && back && strstr(text, "preset = \"silica\";"),
           "--set material.E on a preset material (ice-chain100) and on the default (chain50): the preset with E "
           "changed, shown and read back (it failed: 'material' is not a group): %s", rc ? sand_errmsg() : "ok");
    free(text);
    const char *Ebad[] = {"material.E=-1"};
    rc = sand_scene_open(&s, "ice-chain100", Ebad, 1);
    tap_ok(rc == SAND_EINVAL && strstr(sand_errmsg(), "--set material.E=-1: field 'material.E': expected a number > 0"),
           "a bad material.E names the --set: %s", sand_errmsg());
    /* a rule broken by a --set on a built-in names the --set, not the built-in's line */
    const char *cells[] = {"geometry.nx=1000", "geometry.ny=1000"};
    rc = sand_scene_open(&s, "sound-ccp", cells, 2);
    tap_ok(rc == SAND_EINVAL && strncmp(sand_errmsg(), "--set geometry.nx=1000: field 'geometry.nx': expected at most 1e7", 60) == 0,
           "a --set that breaks a rule on a built-in says --set KEY=VALUE (it said builtin:sound-ccp:9): %s",
           sand_errmsg());
    const char *chans[] = {"channels.normal=false", "channels.roll=false", "channels.slide=false",
                           "channels.twist=false"};
    rc = sand_scene_open(&s, "pair-equal", chans, 4);
    tap_ok(rc == SAND_EINVAL && strstr(sand_errmsg(), "--set channels.normal=false: field 'channels.normal': expected at least one of"),
           "all mechanical channels off by --set: %s", sand_errmsg());
    const char *nowalls[] = {"walls=()"};
    rc = sand_scene_open(&s, "sound-rbd-weak", nowalls, 1);
    tap_ok(rc == SAND_EINVAL && strstr(sand_errmsg(), "--set walls=(): field 'walls': \"wall_force\" and"),
           "walls removed by --set under a wall observer: the --set is named: %s", sand_errmsg());
    const char *pairobs[] = {"observers=[\"wall_force\"]"};
    rc = sand_scene_open(&s, "pair-equal", pairobs, 1);
    tap_ok(rc == SAND_EINVAL && strstr(sand_errmsg(), "field 'observers': \"wall_force\" and"),
           "a wall observer on a pair (which has no walls field): %s", sand_errmsg());
}

/* Issue 13 item 8: where errors in files point. */
static void test_file_edges(void)
{
    char path[1100], inc[1100], want[1400];
    sand_scene s;
    data_path(path, sizeof path, "include-main.cfg");
    data_path(inc, sizeof inc, "include-time.cfg");
    int rc = sand_scene_load(&s, path, NULL, 0);
    snprintf(want, sizeof want, "%s:%d: field 'time.duration': expected", inc, marked_line(inc));
    tap_ok(rc == SAND_EINVAL && strncmp(sand_errmsg(), want, strlen(want)) == 0,
           "an error in an @include'd file names that file and its line (it named the includer): %s", sand_errmsg());
    rc = sand_scene_load(&s, srcdir, NULL, 0);
    tap_ok(rc == SAND_EINVAL && strstr(sand_errmsg(), "is a directory"),
           "a directory as the scene file (it said 'input in flex scanner failed'): %s", sand_errmsg());
    const char *msg = parse_msg("@include \"no-such-file.cfg\"\n", NULL, 0, &s);
    tap_ok(strstr(msg, "inline:1: @include \"no-such-file.cfg\": cannot open") != NULL, "a missing include: %s", msg);
    msg = parse_msg("\xef\xbb\xbfgeometry = { kind = \"chain\"; n = 5; radius = 1e-4; };\ntime = { duration = 1e-8; };\n",
                    NULL, 0, &s);
    tap_ok(!msg[0], "a UTF-8 byte order mark is skipped: %s", msg[0] ? msg : "ok");
    msg = parse_msg("geometry = { kind = \"chain\"; n = 5; radius = 1e-4; };\ndescription = \"open\n\n", NULL, 0, &s);
    tap_ok(strstr(msg, "inline:2: unterminated string") != NULL, "an unterminated string says where it began: %s", msg);
    /* a NUL byte would hide the rest of the file from libconfig */
    FILE *fp = fopen("test-scene-nul.cfg", "wb");
    fwrite("time = { duration = 1e-8; };\n\0foo = 1;\n", 1, 40, fp);
    fclose(fp);
    rc = sand_scene_load(&s, "test-scene-nul.cfg", NULL, 0);
    tap_ok(rc == SAND_EINVAL && strstr(sand_errmsg(), "test-scene-nul.cfg:2: a NUL byte"), "a NUL byte: %s",
           sand_errmsg());
    remove("test-scene-nul.cfg");
}

/* Issue 13 item 12: the first unknown key is reported in one pass over
 * the text, before libconfig (whose parse of a group is quadratic in its
 * keys) sees it; so a syntax error after it does not hide it. */
static void test_unknown_keys_first(void)
{
    sand_scene s;
    const char *msg = parse_msg("geometry = { kind = \"chain\"; n = 5; radius = 1e-4; };\n"
                                "time = { duration = 1e-8; };\nfoo = 1;\nbar = = ;\n",
                                NULL, 0, &s);
    tap_ok(strstr(msg, "inline:3: field 'foo': unknown key (known: name, description, seed,") != NULL,
           "the first unknown key is reported before a later syntax error (libconfig parsed the whole file "
           "first): %s", msg);
    size_t n = 200000, len = 0;
    char *text = malloc(n * 16 + 256);
    len += (size_t)sprintf(text, "geometry = { kind = \"chain\"; n = 5; radius = 1e-4; };\ntime = { duration = 1e-8;\n");
    for (size_t k = 0; k < n; k++) len += (size_t)sprintf(text + len, "k%zu = 1;\n", k);
    strcpy(text + len, "};\n");
    msg = parse_msg(text, NULL, 0, &s);
    tap_ok(strstr(msg, "inline:3: field 'time.k0': unknown key in time (known: steps_per_period,") != NULL,
           "200000 unknown keys in a group: the first one, at once (80000 took 28 s): %s", msg);
    free(text);
    msg = parse_msg("geometry = { kind = \"chain\"; n = 5; radius = 1e-4;\n  r1 = 1e-4; };\ntime = { duration = 1e-8; };\n",
                    NULL, 0, &s);
    tap_ok(strstr(msg, "inline:2: field 'geometry.r1': unknown key for geometry kind \"chain\" (known: kind, n, "
                       "radius, displacement)") != NULL,
           "a key of another geometry kind: %s", msg);
}

/* Issue 13 item 6: the name becomes ./sand-out/NAME, so it must be one
 * safe file name component. */
static void test_safe_names(void)
{
    static const char *const unsafe[] = {"name=../../../ESCAPED", "name=x\nE_kin,1,2", "name=.hidden", "name=-rf",
                                         "name=a/b", "name=a..b", "name=tab\there",
                                         "name=aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa"};
    int refused = 0;
    sand_scene s;
    for (size_t k = 0; k < sizeof unsafe / sizeof *unsafe; k++) {
        const char *set[] = {unsafe[k]};
        int rc = sand_scene_open(&s, "pair-equal", set, 1);
        const char *msg = sand_errmsg();
        int ok = rc == SAND_EINVAL && strstr(msg, "field 'name': expected") && !strchr(msg, '\n');
        if (!ok) tap_diag("%s: %s", unsafe[k], rc ? msg : s.name);
        refused += ok;
    }
    tap_ok(refused == (int)(sizeof unsafe / sizeof *unsafe), "unsafe scene names are refused (%d of %zu; they were "
           "accepted and ../ wrote outside ./sand-out)", refused, sizeof unsafe / sizeof *unsafe);
    const char *fine[] = {"name=run_2.5-b"};
    int rc = sand_scene_open(&s, "pair-equal", fine, 1);
    tap_ok(rc == SAND_OK && strcmp(s.name, "run_2.5-b") == 0, "a name with '.', '_' and '-' inside is kept");
    const char *msg = parse_msg("name = \"../x\";\ngeometry = { kind = \"chain\"; n = 5; radius = 1e-4; };\n"
                                "time = { duration = 1e-8; };\n",
                                NULL, 0, &s);
    tap_ok(strstr(msg, "inline:1: field 'name': expected a safe file name") != NULL, "in a file: %s", msg);
    rc = sand_scene_parse(&s, "geometry = { kind = \"chain\"; n = 5; radius = 1e-4; };\ntime = { duration = 1e-8; };\n",
                          "/tmp/.hidden.cfg", NULL, 0);
    tap_ok(rc == SAND_EINVAL && strstr(sand_errmsg(), "field 'name': missing, and the file's name gives \"\""),
           "a file name that gives no safe name asks for name: %s", sand_errmsg());
}

/* sand_scene_done: a finished run of the very scene, and only that. */
static void test_scene_done(void)
{
    char dir[] = "/tmp/sand-test-done-XXXXXX";
    if (!mkdtemp(dir)) tap_bail("mkdtemp: %s", strerror(errno));
    sand_scene s, t;
    const char *a[] = {"time.duration=2e-8"}, *b[] = {"time.duration=3e-8"};
    int rc = sand_scene_open(&s, "pair-flat", a, 1);
    if (!rc) rc = sand_scene_open(&t, "pair-flat", b, 1);
    tap_ok(rc == SAND_OK && !sand_scene_done(&s, dir), "an empty directory holds no finished run");
    rc = sand_scene_run(&s, dir, NULL);
    tap_ok(rc == SAND_OK && sand_scene_done(&s, dir) && !sand_scene_done(&t, dir),
           "after the run: done for its scene, not for another duration");
    char p[128];
    snprintf(p, sizeof p, "%s/series.csv", dir);
    tap_ok(remove(p) == 0 && !sand_scene_done(&s, dir), "a file the manifest names gone: not done");
    static const char *const files[] = {"scene.cfg", "events.csv", "manifest.txt", "frames.xyz"};
    for (size_t k = 0; k < sizeof files / sizeof *files; k++) {
        snprintf(p, sizeof p, "%s/%s", dir, files[k]);
        remove(p);
    }
    rmdir(dir);
}

int main(void)
{
    const char *top = getenv("top_srcdir");
    snprintf(srcdir, sizeof srcdir, "%s", top ? top : ".");
    tap_plan(4 + 9 + 8 + 10 + 1 + 4 + 5 + 8 + 10 + 6 + 3 + 4 + 3);
    test_builtins_round_trip();
    test_values_and_defaults();
    test_overrides();
    test_bad_files();
    test_file_geometry();
    test_allow_coarse();
    test_fuzz_regressions();
    test_wide_integers();
    test_set_edges();
    test_file_edges();
    test_unknown_keys_first();
    test_safe_names();
    test_scene_done();
    return tap_done();
}
