/* test-output.c — the writers: files appear only when complete, CSV and
 * event logs with their header, extended XYZ parsed back field by field
 * by an independent reader written here, and the XYZ reader's errors. */
#include "config.h"
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>
#include "sand.h"
#include "tap.h"

static int exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}

static void test_atomic(const char *dir)
{
    sand_file f;
    char final[600], tmp[sizeof f.tmp];
    int rc = sand_file_open(&f, dir, "a.csv");
    snprintf(final, sizeof final, "%s/a.csv", dir);
    snprintf(tmp, sizeof tmp, "%s", f.tmp);
    fprintf(f.fp, "x\n");
    tap_ok(rc == SAND_OK && exists(tmp) && !exists(final),
           "while written, only the temporary exists (%s)", tmp);
    rc = sand_file_commit(&f);
    tap_ok(rc == SAND_OK && exists(final) && !exists(tmp), "commit renames the temporary into place");
    rc = sand_file_open(&f, dir, "b.csv");
    snprintf(tmp, sizeof tmp, "%s", f.tmp);
    fprintf(f.fp, "half a file");
    sand_file_abort(&f);
    snprintf(final, sizeof final, "%s/b.csv", dir);
    tap_ok(rc == SAND_OK && !exists(final) && !exists(tmp), "abort leaves neither file");
    rc = sand_file_open(&f, "/nonexistent-dir-for-sand", "c.csv");
    tap_ok(rc == SAND_EIO && strstr(sand_errmsg(), "cannot write"), "an unwritable directory: %s",
           sand_errmsg());
    char sub[600];
    snprintf(sub, sizeof sub, "%s/p/q/r", dir);
    rc = sand_dir_make(sub);
    tap_ok(rc == SAND_OK && exists(sub), "sand_dir_make creates parents");
}

/* Read a whole file into a string. */
static char *slurp(const char *path)
{
    FILE *fp = fopen(path, "r");
    if (!fp) return NULL;
    fseek(fp, 0, SEEK_END);
    long n = ftell(fp);
    rewind(fp);
    char *s = malloc((size_t)n + 1);
    size_t got = fread(s, 1, (size_t)n, fp);
    s[got] = '\0';
    fclose(fp);
    return s;
}

static void test_csv(const char *dir)
{
    sand_output_info info = {"unit-test", 1234567890123ull, "builtin:unit-test", NULL};
    const char *cols[] = {"time_s", "E_kin_trans_erg", "contacts"};
    /* Values with all 17 digits, a tiny, a huge and a negative one. */
    double rows[2][3] = {{0.0, 1.0 / 3.0, 2}, {1.2345678901234567e-9, -6.02214076e-23, 1e300}};
    sand_file f;
    sand_file_open(&f, dir, "series.csv");
    sand_csv_header(f.fp, &info, "time series", 3, cols);
    sand_csv_row(f.fp, 3, rows[0]);
    sand_csv_row(f.fp, 3, rows[1]);
    sand_file_commit(&f);
    char path[600];
    snprintf(path, sizeof path, "%s/series.csv", dir);
    char *s = slurp(path);
    tap_ok(s && strstr(s, "# scene: unit-test\n") && strstr(s, "# seed: 1234567890123\n") &&
               strstr(s, "# units: cgs") && strstr(s, "# sand " PACKAGE_VERSION),
           "CSV header names scene, seed, units and version");
    /* Parse back: skip '#' lines, one header row, then numbers. */
    FILE *fp = fopen(path, "r");
    char line[512];
    int nrow = -1, exact = 1, header_ok = 0;
    while (fp && fgets(line, sizeof line, fp)) {
        if (line[0] == '#') continue;
        if (nrow < 0) {
            header_ok = strcmp(line, "time_s,E_kin_trans_erg,contacts\n") == 0;
            nrow = 0;
            continue;
        }
        char *p = line;
        for (int c = 0; c < 3; c++) {
            double v = strtod(p, &p);
            if (nrow < 2 && v != rows[nrow][c]) exact = 0;
            if (*p == ',') p++;
        }
        nrow++;
    }
    if (fp) fclose(fp);
    tap_ok(header_ok && nrow == 2 && exact, "CSV rows read back exactly (%d rows)", nrow);
    free(s);

    sand_file_open(&f, dir, "events.csv");
    sand_events_header(f.fp, &info);
    sand_events_row(f.fp, 1.5e-9, "made", 3, -1, 0.0, 0.0, 1);
    sand_events_row(f.fp, 2.5e-9, "roll", 3, 7, 4.25e-12, 3e-10, 3);
    sand_file_commit(&f);
    snprintf(path, sizeof path, "%s/events.csv", dir);
    s = slurp(path);
    static const char hdr[] = "\ntime_s,kind,i,j,energy_erg,duration_s,steps\n";
    const char *body = s ? strstr(s, hdr) : NULL;
    int ev_ok = body && strstr(s, "# seed: 1234567890123\n");
    if (ev_ok) {
        /* Two rows: time, kind, i, j, energy, duration, steps, read back exactly. */
        double t1, t2, e1, e2, d1, d2;
        long i1, j1, i2, j2, n1, n2;
        char k1[16], k2[16];
        int got = sscanf(body + strlen(hdr), "%lf,%15[^,],%ld,%ld,%lf,%lf,%ld\n%lf,%15[^,],%ld,%ld,%lf,%lf,%ld",
                         &t1, k1, &i1, &j1, &e1, &d1, &n1, &t2, k2, &i2, &j2, &e2, &d2, &n2);
        ev_ok = got == 14 && t1 == 1.5e-9 && strcmp(k1, "made") == 0 && i1 == 3 && j1 == -1 && e1 == 0 &&
                d1 == 0 && n1 == 1 && t2 == 2.5e-9 && strcmp(k2, "roll") == 0 && i2 == 3 && j2 == 7 &&
                e2 == 4.25e-12 && d2 == 3e-10 && n2 == 3;
    }
    tap_ok(ev_ok, "event log: header row and one row per event, values exact");
    free(s);
}

/* Read an event log's rows after its header row; returns the count. */
typedef struct ev_row { double t, e, d; char kind[16]; long i, j, n; } ev_row;
static int read_events(const char *path, ev_row *row, int max)
{
    FILE *fp = fopen(path, "r");
    if (!fp) return -1;
    char line[1024];
    int n = 0, body = 0;
    while (fgets(line, sizeof line, fp)) {
        if (line[0] == '#') continue;
        if (!body) { body = strcmp(line, "time_s,kind,i,j,energy_erg,duration_s,steps\n") == 0 ? 1 : -1; continue; }
        if (body < 0 || n == max) { n = -1; break; }
        ev_row *r = &row[n];
        if (sscanf(line, "%lf,%15[^,],%ld,%ld,%lf,%lf,%ld", &r->t, r->kind, &r->i, &r->j, &r->e, &r->d, &r->n) != 7) {
            n = -1;
            break;
        }
        n++;
    }
    fclose(fp);
    return n;
}

/* The log writer joins a contact's slips of consecutive steps into one
 * row; everything else stays one row per event. Expected rows written out
 * by hand from the rule (energies dyadic: the sums are exact). */
static void test_event_log(const char *dir)
{
    sand_output_info info = {"unit-test", 1, NULL, NULL};
    const double dt = 1e-10;
    sand_file f;
    sand_event_log *log;
    char path[600];
    int rc = sand_file_open(&f, dir, "ev1.csv");
    rc = rc ? rc : sand_event_log_open(&log, f.fp, &info, dt);
    /* step: event */
    rc = rc ? rc : sand_event_log_add(log, 10, 10 * dt, "roll", 3, 7, 0.25, 1);
    rc = rc ? rc : sand_event_log_add(log, 11, 11 * dt, "roll", 3, 7, 0.5, 1);
    rc = rc ? rc : sand_event_log_add(log, 11, 11 * dt, "roll", 3, 8, 1.0, 1);
    rc = rc ? rc : sand_event_log_add(log, 11, 11 * dt, "slide", 3, 7, 2.0, 1);
    rc = rc ? rc : sand_event_log_add(log, 12, 12 * dt, "roll", 3, 7, 0.125, 1);
    rc = rc ? rc : sand_event_log_add(log, 12, 12 * dt, "slide", 3, 7, 4.0, 1);
    rc = rc ? rc : sand_event_log_add(log, 12, 12 * dt, "made", 5, -2, 0.0, 0);
    rc = rc ? rc : sand_event_log_add(log, 13, 13 * dt, "made", 5, -2, 0.0, 0);
    rc = rc ? rc : sand_event_log_add(log, 15, 15 * dt, "roll", 3, 7, 8.0, 1);  /* a gap: a new episode */
    rc = rc ? rc : sand_event_log_close(log);
    rc = rc ? rc : sand_file_commit(&f);
    snprintf(path, sizeof path, "%s/ev1.csv", dir);
    ev_row r[16];
    int n = rc ? -1 : read_events(path, r, 16);
    /* In the order written: made rows at once; an episode when the first
     * event of a step shows that it missed the step before (3-8 ended at
     * step 11: written at step 13; 3-7 roll and slide ended at 12: at 15);
     * at close the last one. */
    static const ev_row want[] = {
        {12e-10, 0.0, 0, "made", 5, -2, 1},       {11e-10, 1.0, 1e-10, "roll", 3, 8, 1},
        {13e-10, 0.0, 0, "made", 5, -2, 1},       {10e-10, 0.875, 3e-10, "roll", 3, 7, 3},
        {11e-10, 6.0, 2e-10, "slide", 3, 7, 2},   {15e-10, 8.0, 1e-10, "roll", 3, 7, 1}};
    int nw = (int)(sizeof want / sizeof *want), same = n == nw;
    for (int k = 0; same && k < nw; k++)
        same = fabs(r[k].t - want[k].t) <= 1e-15 * want[k].t && r[k].e == want[k].e &&
               fabs(r[k].d - want[k].d) <= 1e-15 * want[k].d && strcmp(r[k].kind, want[k].kind) == 0 &&
               r[k].i == want[k].i && r[k].j == want[k].j && r[k].n == want[k].n;
    tap_ok(same, "slip episodes: one row each (first time, summed energy, steps x dt), others one row per "
           "event (%d rows, want %d) %s", n, nw, rc ? sand_errmsg() : "");

    /* Many contacts at once (the hash grows past its first size): 3000
     * contacts, contact c slipping on steps c % 7 .. c % 7 + c % 5, energy
     * 2^-(c % 4) each step. */
    enum { NC = 3000 };
    rc = sand_file_open(&f, dir, "ev2.csv");
    rc = rc ? rc : sand_event_log_open(&log, f.fp, &info, dt);
    for (uint64_t st = 0; st < 12 && !rc; st++)
        for (long c = 0; c < NC && !rc; c++)
            if (st >= (uint64_t)(c % 7) && st <= (uint64_t)(c % 7 + c % 5))
                rc = sand_event_log_add(log, st, (double)st * dt, "twist", c, c + 1, ldexp(1, -(int)(c % 4)), 1);
    rc = rc ? rc : sand_event_log_close(log);
    rc = rc ? rc : sand_file_commit(&f);
    snprintf(path, sizeof path, "%s/ev2.csv", dir);
    ev_row *big = malloc(2 * NC * sizeof *big);
    n = rc || !big ? -1 : read_events(path, big, 2 * NC);
    int seen_ok = n == NC;
    char *seen = calloc(NC, 1);
    for (int k = 0; seen_ok && seen && k < n; k++) {
        long c = big[k].i;
        long steps = c % 5 + 1;
        seen_ok = c >= 0 && c < NC && !seen[c] && big[k].j == c + 1 && big[k].n == steps &&
                  big[k].e == steps * ldexp(1, -(int)(c % 4)) && fabs(big[k].t - (double)(c % 7) * dt) <= 1e-15 * dt &&
                  fabs(big[k].d - (double)steps * dt) <= 1e-15 * (double)steps * dt;
        if (seen) seen[c] = 1;
    }
    tap_ok(seen_ok && seen, "%d contacts slipping together: one row each, steps and energy exact (%d rows)", NC, n);
    free(seen);
    free(big);
}

/* An independent reader of the frame: the count, the exact Properties
 * string, Time=, and 11 numeric columns per grain. */
static void test_xyz(const char *dir)
{
    sand_output_info info = {"xyz \"test\"", 42, NULL, NULL};
    sand_xyz_grain g[3];
    for (int k = 0; k < 3; k++) {
        g[k].id = 10 + k;
        g[k].radius = 0.6e-4 * (1 + k);
        for (int d = 0; d < 3; d++) {
            g[k].pos[d] = (k + 1) * 1e-4 / 3.0 + d;
            g[k].vel[d] = -(k + d) * 0.1 / 7.0;
            g[k].omega[d] = 1e6 * (k - d) / 3.0;
        }
    }
    sand_file f;
    sand_file_open(&f, dir, "frames.xyz");
    sand_xyz_write(f.fp, &info, 0.0, 3, g);
    sand_xyz_write(f.fp, &info, 2.5e-9, 3, g);
    sand_file_commit(&f);
    char path[600];
    snprintf(path, sizeof path, "%s/frames.xyz", dir);
    FILE *fp = fopen(path, "r");
    char line[1024];
    int frames = 0, good = 1;
    double times[2] = {-1, -1};
    while (fp && fgets(line, sizeof line, fp)) {
        int n = atoi(line);
        if (n != 3) { good = 0; break; }
        if (!fgets(line, sizeof line, fp)) { good = 0; break; }
        const char *props = "Properties=id:I:1:radius:R:1:pos:R:3:velo:R:3:omega:R:3 ";
        if (strncmp(line, props, strlen(props)) != 0) good = 0;
        const char *t = strstr(line, " Time=");
        if (!t || frames >= 2) { good = 0; break; }
        times[frames] = strtod(t + 6, NULL);
        if (!strstr(line, "seed=42") || !strstr(line, "scene=\"xyz \\\"test\\\"\"")) good = 0;
        for (int k = 0; k < 3; k++) {
            if (!fgets(line, sizeof line, fp)) { good = 0; break; }
            char *p = line;
            long id = strtol(p, &p, 10);
            double v[10];
            for (int c = 0; c < 10; c++) v[c] = strtod(p, &p);
            while (*p == ' ' || *p == '\n') p++;
            if (*p || id != g[k].id || v[0] != g[k].radius) good = 0;
            for (int d = 0; d < 3; d++)
                if (v[1 + d] != g[k].pos[d] || v[4 + d] != g[k].vel[d] || v[7 + d] != g[k].omega[d]) good = 0;
        }
        frames++;
    }
    if (fp) fclose(fp);
    tap_ok(good && frames == 2 && times[0] == 0.0 && times[1] == 2.5e-9,
           "extended XYZ: 2 frames, Properties as OVITO/ASE expect, Time=, every value exact");

    /* The library's reader gives the first frame back. */
    size_t n;
    sand_xyz_grain *q;
    int rc = sand_xyz_read(path, 0, &n, &q);
    int same = rc == SAND_OK && n == 3;
    for (size_t k = 0; same && k < n; k++) same = memcmp(&q[k], &g[k], sizeof g[k]) == 0;
    tap_ok(same, "sand_xyz_read returns the written grains exactly");
    if (rc == SAND_OK) free(q);

    /* Frame by frame: both frames, their times, then the end. */
    fp = fopen(path, "r");
    long line_no = 1;
    double tf[2] = {NAN, NAN}, t_end = 0;
    int fr_ok = fp != NULL;
    for (int fi = 0; fr_ok && fi < 2; fi++) {
        rc = sand_xyz_read_frame(fp, path, &line_no, 0, &n, &q, &tf[fi]);
        fr_ok = rc == SAND_OK && n == 3 && line_no == 1 + 5 * (fi + 1);
        for (size_t k = 0; fr_ok && k < n; k++) fr_ok = memcmp(&q[k], &g[k], sizeof g[k]) == 0;
        if (rc == SAND_OK) free(q);
    }
    if (fr_ok) fr_ok = sand_xyz_read_frame(fp, path, &line_no, 0, &n, &q, &t_end) == SAND_OK && n == 0 && isnan(t_end);
    if (fp) fclose(fp);
    tap_ok(fr_ok && tf[0] == 0.0 && tf[1] == 2.5e-9,
           "sand_xyz_read_frame: both frames exact, Time= 0 and 2.5e-9, then the end (n = 0)");
    /* A periodic box: Lattice, Origin and pbc in the header (x and y
     * periodic; z open: the grains' span and 2 r_max either side), the
     * frame read back the same. */
    {
        sand_file fb;
        sand_file_open(&fb, dir, "box.xyz");
        const double L[3] = {2e-3, 3e-3, 0}, O[3] = {-1e-3, 0, 0};
        sand_xyz_write_box(fb.fp, &info, 1e-9, 3, g, 3, L, O);
        sand_file_commit(&fb);
        char pb[600], head[1024] = "", want[400];
        snprintf(pb, sizeof pb, "%s/box.xyz", dir);
        FILE *fq = fopen(pb, "r");
        int ok = fq && fgets(head, sizeof head, fq) && fgets(head, sizeof head, fq);
        if (fq) fclose(fq);
        double zlo = g[0].pos[2] - 2 * g[2].radius, zl = g[2].pos[2] - g[0].pos[2] + 4 * g[2].radius;
        snprintf(want, sizeof want, "Lattice=\"%.17g 0 0 0 %.17g 0 0 0 %.17g\" Origin=\"%.17g %.17g %.17g\" pbc=\"T T F\"",
                 L[0], L[1], zl, O[0], O[1], zlo);
        rc = sand_xyz_read(pb, 0, &n, &q);
        int back = rc == SAND_OK && n == 3;
        for (size_t k = 0; back && k < n; k++) back = memcmp(&q[k], &g[k], sizeof g[k]) == 0;
        if (rc == SAND_OK) free(q);
        tap_ok(ok && strstr(head, want) && back, "extended XYZ in a periodic box: %s; read back exactly", want);
    }
    char path2[600];
    snprintf(path2, sizeof path2, "%s/two.xyz", dir);
    fp = fopen(path2, "w");
    fprintf(fp, "1\nProperties=pos:R:3\n0 0 0\n1\nProperties=pos:R:3\n0 zero 0\n");
    fclose(fp);
    fp = fopen(path2, "r");
    line_no = 1;
    int rc1 = sand_xyz_read_frame(fp, path2, &line_no, 0.6e-4, &n, &q, NULL);
    if (rc1 == SAND_OK) free(q);
    int rc2 = sand_xyz_read_frame(fp, path2, &line_no, 0.6e-4, &n, &q, NULL);
    fclose(fp);
    char want2[700];
    snprintf(want2, sizeof want2, "%s:6: column 'pos'", path2);
    tap_ok(rc1 == SAND_OK && rc2 == SAND_EINVAL && strncmp(sand_errmsg(), want2, strlen(want2)) == 0,
           "a bad second frame: its error names the file's line 6 (%s)", rc2 ? sand_errmsg() : "no error");

    /* A plain XYZ (species x y z) with a default radius. */
    snprintf(path, sizeof path, "%s/plain.xyz", dir);
    fp = fopen(path, "w");
    fprintf(fp, "2\nplain\nSi 0 0 0\nSi 1.2e-4 0 0\n");
    fclose(fp);
    rc = sand_xyz_read(path, 0.6e-4, &n, &q);
    tap_ok(rc == SAND_OK && n == 2 && q[1].pos[0] == 1.2e-4 && q[1].radius == 0.6e-4 && q[1].id == 1,
           "plain XYZ read with the default radius");
    if (rc == SAND_OK) free(q);

    static const struct {
        const char *text, *want;
    } bad[] = {
        {"x\n", ":1: expected the number of grains"},
        {"2\nProperties=id:I:1:pos:R:3\n0 0 0 0\n", ":4: expected 2 grain lines"},
        {"1\nProperties=id:I:1:pos:R:3\n0 0 zero 0\n", ":3: column 'pos': expected a finite number, found 'zero'"},
        {"1\nProperties=id:I:1:pos:R:3\n0 0 0\n", ":3: expected 4 columns, found 3"},
        {"1\nProperties=id:I:1:radius:R:1\n0 1e-4\n", ":2: Properties: expected a column group pos:R:3"},
        {"1\nProperties=pos:R:3:radius:R:1\n0 0 0 -1\n", ":3: column 'radius': expected a radius > 0"},
    };
    int nbad = 0;
    for (size_t k = 0; k < sizeof bad / sizeof *bad; k++) {
        fp = fopen(path, "w");
        fputs(bad[k].text, fp);
        fclose(fp);
        rc = sand_xyz_read(path, 0.6e-4, &n, &q);
        char want[700];
        snprintf(want, sizeof want, "%s%s", path, bad[k].want);
        if (rc != SAND_OK && strncmp(sand_errmsg(), want, strlen(want)) == 0) nbad++;
        else tap_diag("bad XYZ %zu: got '%s'", k, rc ? sand_errmsg() : "no error");
        if (rc == SAND_OK) free(q);
    }
    tap_ok(nbad == 6, "bad XYZ files: each error names file:line and the column (%d of 6)", nbad);
    rc = sand_xyz_read("/nonexistent/grains.xyz", 1e-4, &n, &q);
    tap_ok(rc == SAND_EIO && strstr(sand_errmsg(), "/nonexistent/grains.xyz: cannot open"),
           "a missing XYZ file: %s", sand_errmsg());
}

/* Targets that are not regular files (issue 13): renaming over them
 * would replace them (as root a fuzzing run once turned /dev/full into a
 * file). A FIFO and a device are written in place and stay what they
 * are; a link's target is replaced, the link kept; a directory refused. */
static void test_targets(const char *dir)
{
    char fifo[600], link[600], target[600];
    struct stat st;
    sand_file f;
    snprintf(fifo, sizeof fifo, "%s/fifo", dir);
    int made = mkfifo(fifo, 0600) == 0;
    /* Open the FIFO's other end, so that opening it for writing does not block. */
    FILE *rd = made ? fopen(fifo, "r+") : NULL;
    int rc = rd ? sand_file_open(&f, dir, "fifo") : SAND_EIO;
    if (rc == SAND_OK) {
        fputs("through\n", f.fp);
        rc = sand_file_commit(&f);
    }
    char got[32] = "";
    if (rd && fgets(got, sizeof got, rd) == NULL) got[0] = '\0';
    tap_ok(rc == SAND_OK && lstat(fifo, &st) == 0 && S_ISFIFO(st.st_mode) && !strcmp(got, "through\n"),
           "a FIFO is written in place and stays a FIFO (%s)", rc ? sand_errmsg() : "ok");
    if (rd) fclose(rd);
    /* A device of our own (the null device's numbers; root only), never
     * the system's: a regression would replace it. */
    char dev[600];
    snprintf(dev, sizeof dev, "%s/null", dir);
    if (mknod(dev, S_IFCHR | 0600, makedev(1, 3)) == 0) {
        rc = sand_file_open(&f, dir, "null");
        if (rc == SAND_OK) {
            fputs("nothing\n", f.fp);
            rc = sand_file_commit(&f);
        }
        tap_ok(rc == SAND_OK && lstat(dev, &st) == 0 && S_ISCHR(st.st_mode),
               "a device is written in place and stays a device");
    } else
        tap_ok(1, "# SKIP a device node needs root (mknod)");
    snprintf(target, sizeof target, "%s/real.csv", dir);
    snprintf(link, sizeof link, "%s/link.csv", dir);
    FILE *t = fopen(target, "w");
    if (t) fclose(t);
    rc = symlink("real.csv", link);
    if (rc == 0 && (rc = sand_file_open(&f, dir, "link.csv")) == SAND_OK) {
        fputs("new\n", f.fp);
        rc = sand_file_commit(&f);
    }
    char *txt = slurp(target);
    tap_ok(rc == SAND_OK && lstat(link, &st) == 0 && S_ISLNK(st.st_mode) && txt && !strcmp(txt, "new\n"),
           "a symbolic link stays a link, its target replaced whole");
    free(txt);
    char sub[600];
    snprintf(sub, sizeof sub, "%s/adir", dir);
    mkdir(sub, 0700);
    rc = sand_file_open(&f, dir, "adir");
    tap_ok(rc == SAND_EIO && strstr(sand_errmsg(), "is a directory"), "a directory is refused: %s", sand_errmsg());
}

/* Header text from the input (a source path, a name) is escaped: a
 * newline in it starts no line of its own. */
static void test_header_escape(const char *dir)
{
    sand_output_info info = {"x\nE_kin,1,2", 1, "d\nE_kin,1,2/p.cfg\\", "0123456789abcdef"};
    const char *cols[] = {"time_s"};
    sand_file f;
    sand_file_open(&f, dir, "esc.csv");
    sand_csv_header(f.fp, &info, "t", 1, cols);
    sand_xyz_grain g = {0, 1e-4, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
    sand_xyz_write(f.fp, &info, 0, 1, &g);
    sand_file_commit(&f);
    char path[600];
    snprintf(path, sizeof path, "%s/esc.csv", dir);
    char *txt = slurp(path);
    int lines = 0, bad = 0;
    for (char *p = txt; p && *p; p = strchr(p, '\n') ? strchr(p, '\n') + 1 : p + strlen(p)) {
        lines++;
        if (!strncmp(p, "E_kin", 5)) bad = 1;
    }
    tap_ok(txt && !bad && strstr(txt, "# source: d\\nE_kin,1,2/p.cfg\\\\\n") &&
               strstr(txt, "# scene: x\\nE_kin,1,2\n") && strstr(txt, "# run: 0123456789abcdef\n") &&
               strstr(txt, "scene=\"x\\nE_kin,1,2\" run=\"0123456789abcdef\""),
           "newlines and backslashes in the scene's name and source are escaped in CSV and XYZ headers "
           "(%d lines, none injected); the run id is in both", lines);
    free(txt);
}

int main(void)
{
    char dir[] = "/tmp/sand-test-output-XXXXXX";
    if (!mkdtemp(dir)) {
        printf("Bail out! cannot create a temporary directory\n");
        return 1;
    }
    tap_plan(5 + 3 + 2 + 5 + 4 + 1 + 2 + 1);
    test_atomic(dir);
    test_targets(dir);
    test_header_escape(dir);
    test_csv(dir);
    test_event_log(dir);
    test_xyz(dir);
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0) tap_diag("could not remove %s", dir);
    return tap_done();
}
