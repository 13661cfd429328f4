/* main.c — the sand command: list, show and run scenes. */
#include "config.h"
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "sand.h"

static void usage(FILE *fp)
{
    fprintf(fp,
            "Usage: sand list\n"
            "   or: sand fields\n"
            "   or: sand show SCENE|FILE [--set KEY=VALUE ...]\n"
            "   or: sand run SCENE|FILE [--set KEY=VALUE ...] [--out DIR] [--reuse] [--quiet]\n"
            "   or: sand run --resume DIR [--quiet]\n"
            "   or: sand export-lammps SCENE|FILE DIR [--set KEY=VALUE ...]\n"
            "   or: sand --help | --version\n"
            "\n"
            "Simulates micron-sized dust grains held by JKR adhesion, with rolling,\n"
            "sliding and twisting resistance, asperity dissipation and weak damping\n"
            "(Paszun & Dominik 2008). Units are cgs: cm, g, s, dyn, erg.\n"
            "\n"
            "Commands:\n"
            "  list              the built-in scenes, one line each\n"
            "  fields            every scene field: type, unit, range, default (Markdown)\n"
            "  show SCENE        print the resolved scene (every field, with units) in\n"
            "                    scene-file syntax: save it, edit it, run it\n"
            "  run SCENE         run a built-in scene or a scene file (a built-in name\n"
            "                    wins; write ./NAME for a file of the same name)\n"
            "  export-lammps SCENE DIR  the scene as a LAMMPS run of sand's contact law:\n"
            "                    DIR/in.sand, data.sand, scene.cfg, for\n"
            "                    [mpirun -np N] sand-lammps -in DIR/in.sand\n"
            "\n"
            "Options:\n"
            "  --set KEY=VALUE   override a field, KEY dotted as in the file\n"
            "                    (time.duration=1e-8, geometry.n=20, walls[1].speed=2.0,\n"
            "                    channels.damping.on=false; a bare word is a string);\n"
            "                    checked exactly like the file\n"
            "  --out DIR         where run writes (default ./sand-out/SCENE): scene.cfg,\n"
            "                    series.csv, events.csv, frames.xyz, response.csv, ...\n"
            "                    and manifest.txt naming them; all of them or none appear,\n"
            "                    replacing an earlier run's\n"
            "  --resume DIR      continue the unfinished run in DIR from its checkpoint\n"
            "                    (scene fields output.checkpoint_interval, checkpoint_wall)\n"
            "  --reuse           if DIR holds this very run, finished (the same resolved\n"
            "                    scene and version: its run id), do not repeat it\n"
            "  --quiet           no progress line (shown only when stderr is a terminal)\n"
            "  --help            this text\n"
            "  --version         the version\n"
            "\n"
            "Exit status: 0 done, 1 the run failed (e.g. went unstable), 2 bad input.\n");
}

/* The signals that would end the process stop a run at its next step
 * (or the builders' next grain), so that the library removes its partial
 * files, or keeps its checkpoint; a second one ends it at once (its
 * partial files are then removed by the next run into the directory). */
static volatile sig_atomic_t got_signal;
static void on_signal(int sig)
{
    if (got_signal) {
        signal(sig, SIG_DFL);
        raise(sig);
    }
    got_signal = sig;
}
static int signalled(void *ctx) { (void)ctx; return got_signal != 0; }

static void catch_signals(void)
{
    static const int sigs[] = {SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGUSR1, SIGUSR2, SIGALRM, SIGVTALRM, SIGPROF,
                               SIGXCPU};
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    for (size_t k = 0; k < sizeof sigs / sizeof *sigs; k++) sigaction(sigs[k], &sa, NULL);
    /* A file grown past its limit, a closed pipe: a write that fails and
     * says so, rather than a death that says nothing. */
    signal(SIGXFSZ, SIG_IGN);
    signal(SIGPIPE, SIG_IGN);
}

static int cmd_list(void)
{
    int w = 0;
    for (const sand_scene_builtin *b = sand_scene_builtins; b->name; b++)
        if ((int)strlen(b->name) > w) w = (int)strlen(b->name);
    for (const sand_scene_builtin *b = sand_scene_builtins; b->name; b++)
        printf("%-*s  %s\n", w, b->name, b->description);
    return 0;
}

/* A write that fails is reported by main, as for list. */
static int cmd_fields(void)
{
    sand_scene_fields_print(stdout);
    return 0;
}

/* sand export-lammps SCENE DIR [--set KEY=VALUE ...] */
static int cmd_export(int argc, char **argv)
{
    const char *pos[2] = {NULL, NULL};
    const char **sets = calloc((size_t)argc, sizeof *sets);
    int n_sets = 0, npos = 0;
    if (!sets) return 1;
    for (int k = 2; k < argc; k++) {
        if (strcmp(argv[k], "--set") == 0 && k + 1 < argc) sets[n_sets++] = argv[++k];
        else if (strncmp(argv[k], "--set=", 6) == 0) sets[n_sets++] = argv[k] + 6;
        else if (argv[k][0] != '-' && npos < 2) pos[npos++] = argv[k];
        else {
            fprintf(stderr, "sand export-lammps: unexpected argument '%s' (SCENE DIR [--set KEY=VALUE ...])\n", argv[k]);
            free(sets);
            return 2;
        }
    }
    if (npos != 2) {
        fprintf(stderr, "sand export-lammps: a scene and a directory are needed (SCENE DIR)\n");
        free(sets);
        return 2;
    }
    sand_scene s;
    int rc = sand_scene_open(&s, pos[0], sets, n_sets);
    free(sets);
    if (rc) {
        fprintf(stderr, "%s\n", sand_errmsg());
        return 2;
    }
    if ((rc = sand_scene_export_lammps(&s, pos[1]))) {
        fprintf(stderr, "sand export-lammps %s: %s\n", s.name, sand_errmsg());
        return rc == SAND_EIO || rc == SAND_ENOMEM ? 1 : 2;
    }
    return 0;
}

static int sand_main(int argc, char **argv)
{
    if (argc < 2) {
        usage(stderr);
        return 2;
    }
    const char *cmd = argv[1];
    if (strcmp(cmd, "--help") == 0 || strcmp(cmd, "-h") == 0) {
        usage(stdout);
        return 0;
    }
    if (strcmp(cmd, "--version") == 0) {
        printf("sand %s\n", sand_version());
        return 0;
    }
    if (strcmp(cmd, "list") == 0 || strcmp(cmd, "fields") == 0) {
        if (argc > 2) {
            fprintf(stderr, "sand %s: unexpected argument '%s'\n", cmd, argv[2]);
            return 2;
        }
        return cmd[0] == 'l' ? cmd_list() : cmd_fields();
    }
    if (strcmp(cmd, "export-lammps") == 0) return cmd_export(argc, argv);
    int run = strcmp(cmd, "run") == 0;
    if (!run && strcmp(cmd, "show") != 0) {
        fprintf(stderr, "sand: unknown command '%s' (list, fields, show, run, export-lammps; see sand --help)\n", cmd);
        return 2;
    }
    const char *scene = NULL, *out = NULL, *resume = NULL;
    const char **sets = calloc((size_t)argc, sizeof *sets);
    int n_sets = 0, quiet = 0, reuse = 0;
    if (!sets) return 1;
    for (int k = 2; k < argc; k++) {
        const char *a = argv[k];
        if (strcmp(a, "--set") == 0 || strcmp(a, "--out") == 0 || strcmp(a, "--resume") == 0) {
            if (k + 1 >= argc) {
                fprintf(stderr, "sand %s: option %s needs a value\n", cmd, a);
                free(sets);
                return 2;
            }
            if (a[2] == 's') sets[n_sets++] = argv[++k];
            else if (a[2] == 'o') out = argv[++k];
            else resume = argv[++k];
            if (!run && a[2] != 's') {
                fprintf(stderr, "sand show: option %s belongs to run\n", a);
                free(sets);
                return 2;
            }
        } else if (strncmp(a, "--set=", 6) == 0) {
            sets[n_sets++] = a + 6;
        } else if (strncmp(a, "--out=", 6) == 0 && run) {
            out = a + 6;
        } else if (strcmp(a, "--quiet") == 0 && run) {
            quiet = 1;
        } else if (strcmp(a, "--reuse") == 0 && run) {
            reuse = 1;
        } else if (strcmp(a, "--help") == 0) {
            usage(stdout);
            free(sets);
            return 0;
        } else if (a[0] == '-' && a[1] != '\0') {
            fprintf(stderr, "sand %s: unknown option '%s' (see sand --help)\n", cmd, a);
            free(sets);
            return 2;
        } else if (!scene) {
            scene = a;
        } else {
            fprintf(stderr, "sand %s: unexpected argument '%s' (one scene at a time)\n", cmd, a);
            free(sets);
            return 2;
        }
    }
    if (resume && (out || reuse || (n_sets && !scene))) {
        fprintf(stderr, "sand run: --resume DIR continues the run in DIR as it was set up: %s\n",
                out ? "no --out with it" : reuse ? "no --reuse with it" : "no --set without its scene");
        free(sets);
        return 2;
    }
    if (!scene && !resume) {
        fprintf(stderr, "sand %s: which scene? (a scene file, or one of 'sand list')\n", cmd);
        free(sets);
        return 2;
    }
    sand_scene s;
    /* A resumed run is its checkpoint's scene (or, given, must be it). */
    int rc = scene ? sand_scene_open(&s, scene, sets, n_sets) : sand_scene_open_unfinished(&s, resume);
    free(sets);
    if (rc) {
        fprintf(stderr, "%s\n", sand_errmsg());
        return 2;
    }
    if (!run) {
        if (sand_scene_print(&s, stdout) || fflush(stdout)) {
            fprintf(stderr, "sand show: cannot write the scene\n");
            return 1;
        }
        return 0;
    }
    char dir[SAND_SCENE_PATH_MAX];
    if (resume) snprintf(dir, sizeof dir, "%s", resume);
    else if (out) snprintf(dir, sizeof dir, "%s", out);
    else snprintf(dir, sizeof dir, "sand-out/%s", s.name);
    if (reuse && sand_scene_done(&s, dir)) {
        if (!quiet) fprintf(stderr, "sand run %s: %s holds this run, finished; not repeated (--reuse)\n", s.name, dir);
        return 0;
    }
    catch_signals();
    sand_run_opts opt = {!quiet && isatty(STDERR_FILENO), signalled, NULL, resume != NULL};
    rc = sand_scene_run(&s, dir, &opt);
    if (rc == SAND_ECANCELED) {
        fprintf(stderr, "sand run %s: interrupted by signal %d: %s\n", s.name, (int)got_signal, sand_errmsg());
        return 1;
    }
    if (rc) {
        fprintf(stderr, "sand run %s: %s\n", s.name, sand_errmsg());
        /* A scene that cannot be built is bad input; a run that fails is not. */
        return rc == SAND_EUNSTABLE || rc == SAND_EIO || rc == SAND_ENOMEM ? 1 : 2;
    }
    return 0;
}

/* Output lost to a full disk or a closed pipe is a failure, not exit 0. */
int main(int argc, char **argv)
{
    int rc = sand_main(argc, argv), bad = ferror(stdout);
    if (fclose(stdout) != 0) bad = 1;
    if (bad) fprintf(stderr, "sand: cannot write standard output: %s\n", strerror(errno));
    return bad && !rc ? 1 : rc;
}
