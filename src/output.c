/* output.c — output files written whole or not at all, and the CSV writers
 * (time series, event log). */
#include "config.h"
#include <errno.h>
#include <inttypes.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include "sand.h"

int sand_dir_make(const char *dir)
{
    char buf[SAND_SCENE_PATH_MAX];
    if (strlen(dir) >= sizeof buf)
        return sand_error(SAND_EINVAL, "%s: output directory name too long", dir);
    strcpy(buf, dir);
    /* Create each parent in turn, as mkdir -p does. */
    for (char *p = buf + 1; ; p++) {
        if (*p == '/' || *p == '\0') {
            char c = *p;
            *p = '\0';
            if (mkdir(buf, 0777) != 0 && errno != EEXIST)
                return sand_error(SAND_EIO, "%s: cannot create directory: %s", buf, strerror(errno));
            *p = c;
            if (c == '\0') break;
        }
    }
    struct stat st;
    if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode))
        return sand_error(SAND_EIO, "%s: not a directory", dir);
    return SAND_OK;
}

int sand_file_open(sand_file *f, const char *dir, const char *name)
{
    memset(f, 0, sizeof *f);
    int n = snprintf(f->path, sizeof f->path, "%s/%s", dir, name);
    if (n < 0 || (size_t)n >= sizeof f->path)
        return sand_error(SAND_EINVAL, "%s/%s: path too long", dir, name);
    /* A hidden temporary in the same directory, so rename() is atomic. */
    snprintf(f->tmp, sizeof f->tmp, "%s/.%s.tmp%ld", dir, name, (long)getpid());
    f->fp = fopen(f->tmp, "w");
    if (!f->fp)
        return sand_error(SAND_EIO, "%s: cannot write: %s", f->tmp, strerror(errno));
    return SAND_OK;
}

int sand_file_commit(sand_file *f)
{
    if (!f->fp) return SAND_OK;
    int bad = ferror(f->fp);
    bad |= fclose(f->fp) != 0;
    f->fp = NULL;
    if (bad) {
        int e = errno;
        remove(f->tmp);
        return sand_error(SAND_EIO, "%s: write failed: %s", f->path, strerror(e));
    }
    if (rename(f->tmp, f->path) != 0) {
        int e = errno;
        remove(f->tmp);
        return sand_error(SAND_EIO, "%s: cannot rename into place: %s", f->path, strerror(e));
    }
    return SAND_OK;
}

void sand_file_abort(sand_file *f)
{
    if (!f->fp) return;
    fclose(f->fp);
    f->fp = NULL;
    remove(f->tmp);
}

/* The comment lines every CSV starts with. */
static int csv_preamble(FILE *fp, const sand_output_info *info, const char *what)
{
    fprintf(fp, "# sand %s: %s\n", sand_version(), what);
    fprintf(fp, "# scene: %s\n", info->scene ? info->scene : "");
    if (info->source) fprintf(fp, "# source: %s\n", info->source);
    fprintf(fp, "# seed: %" PRIu64 "\n", info->seed);
    fprintf(fp, "# units: cgs (time s, length cm, velocity cm/s, energy erg, force dyn)\n");
    return ferror(fp) ? SAND_EIO : SAND_OK;
}

int sand_csv_header(FILE *fp, const sand_output_info *info, const char *what,
                    int ncol, const char *const *columns)
{
    csv_preamble(fp, info, what);
    for (int k = 0; k < ncol; k++)
        fprintf(fp, "%s%s", k ? "," : "", columns[k]);
    fputc('\n', fp);
    return ferror(fp) ? sand_error(SAND_EIO, "write failed") : SAND_OK;
}

int sand_csv_row(FILE *fp, int ncol, const double *values)
{
    /* %.17g: every double read back exactly. */
    for (int k = 0; k < ncol; k++)
        fprintf(fp, "%s%.17g", k ? "," : "", values[k]);
    fputc('\n', fp);
    return ferror(fp) ? sand_error(SAND_EIO, "write failed") : SAND_OK;
}

int sand_events_header(FILE *fp, const sand_output_info *info)
{
    static const char *const cols[] = {"time_s", "kind", "i", "j", "energy_erg"};
    return sand_csv_header(fp, info, "event log (i: grain; j >= 0: grain, j < 0: wall number -1-j)", 5, cols);
}

int sand_events_row(FILE *fp, double t, const char *kind, long i, long j,
                    double energy)
{
    fprintf(fp, "%.17g,%s,%ld,%ld,%.17g\n", t, kind, i, j, energy);
    return ferror(fp) ? sand_error(SAND_EIO, "write failed") : SAND_OK;
}
