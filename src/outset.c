/* outset.c — the output set of one run, committed all or nothing.
 *
 * A run into DIR writes its files into DIR/.sand-partial/ and, only when
 * every one is complete, moves them into DIR, writes DIR/manifest.txt
 * naming them and the run, and removes the files an earlier run's
 * manifest named that this run did not write. Before the first file moves
 * every target is checked (a directory where a file goes refuses the
 * commit with nothing moved). A failed run leaves DIR as it was. DIR is
 * locked (flock) while a run writes into it: a second run into it is
 * refused, and a partial directory whose run died (SIGKILL, a crash) is
 * known to be stale and removed by the next run; one that holds a
 * checkpoint is kept for sand run --resume, and a fresh run refuses it
 * rather than discard the work. */
#include "config.h"
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>
#include "output_internal.h"

#define PARTIAL SAND_OUTSET_STAGE
#define MANIFEST "manifest.txt"

static int path_join(char *buf, size_t len, const char *dir, const char *name)
{
    int n = snprintf(buf, len, "%s/%s", dir, name);
    if (n < 0 || (size_t)n >= len) return sand_error(SAND_EINVAL, "%s/%s: path too long", dir, name);
    return SAND_OK;
}

/* Remove the files in directory d (no subdirectories are made there),
 * then d itself. */
static void remove_tree(const char *d)
{
    DIR *dp = opendir(d);
    if (dp) {
        struct dirent *e;
        char p[SAND_SCENE_PATH_MAX + 300];
        while ((e = readdir(dp)) != NULL) {
            if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
            if (snprintf(p, sizeof p, "%s/%s", d, e->d_name) < (int)sizeof p) unlink(p);
        }
        closedir(dp);
    }
    rmdir(d);
}

/* A plain file name of DIR: no directory part, not hidden, not ours. */
static int plain_name(const char *s)
{
    return s[0] && s[0] != '.' && !strchr(s, '/') && strcmp(s, MANIFEST) != 0 && strlen(s) < 64;
}

/* The temporaries of the earlier writer (.NAME.tmpPID, sand_file) left in
 * DIR by a run that died: removed when their process is gone. */
static void remove_old_temporaries(const sand_outset *o)
{
    DIR *dp = opendir(o->dir);
    if (!dp) return;
    struct dirent *e;
    while ((e = readdir(dp)) != NULL) {
        const char *s = e->d_name, *t = strstr(s, ".tmp");
        if (s[0] != '.' || !t || t == s + 1) continue;
        char *end;
        long pid = strtol(t + 4, &end, 10);
        if (*end || pid <= 0) continue;
        if (kill((pid_t)pid, 0) == 0 || errno != ESRCH) continue;   /* its writer lives */
        char p[SAND_SCENE_PATH_MAX + 300];
        if (snprintf(p, sizeof p, "%s/%s", o->dir, s) < (int)sizeof p) unlink(p);
    }
    closedir(dp);
}

int sand_outset_begin(sand_outset *o, const char *dir, const char *run, int resume)
{
    memset(o, 0, sizeof *o);
    o->dir_fd = -1;
    int rc;
    if (strlen(dir) >= sizeof o->dir) return sand_error(SAND_EINVAL, "%s: output directory name too long", dir);
    strcpy(o->dir, dir);
    snprintf(o->run, sizeof o->run, "%s", run);
    if ((rc = path_join(o->stage, sizeof o->stage, dir, PARTIAL))) return rc;
    if (!resume && (rc = sand_dir_make(dir))) return rc;
    o->dir_fd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (o->dir_fd < 0) return sand_error(SAND_EIO, "%s: cannot open the output directory: %s", dir, strerror(errno));
    /* One run at a time writes into DIR; the lock dies with its process.
     * Where there is no locking (some network file systems) runs go on
     * unlocked. */
    if (flock(o->dir_fd, LOCK_EX | LOCK_NB) != 0 && errno == EWOULDBLOCK) {
        close(o->dir_fd);
        o->dir_fd = -1;
        return sand_error(SAND_EIO, "%s: another sand run is writing into this directory (its files in %s): "
                          "wait for it, or choose another --out", dir, o->stage);
    }
    char ck[SAND_SCENE_PATH_MAX + 64];
    struct stat st;
    path_join(ck, sizeof ck, o->stage, SAND_CHECKPOINT_NAME);
    int have_ck = stat(ck, &st) == 0;
    if (resume) {
        if (!have_ck) {
            sand_outset_abort(o, 1);
            return sand_error(SAND_EINVAL, "%s: no unfinished run to resume (no %s)", dir, ck);
        }
        o->staged = 1;
        return SAND_OK;
    }
    if (have_ck) {
        sand_outset_abort(o, 1);
        return sand_error(SAND_EINVAL, "%s: holds an unfinished run with a checkpoint (%s): continue it with 'sand "
                          "run --resume %s', or remove %s to start afresh", dir, ck, dir, o->stage);
    }
    /* What a run that died left: nothing to resume, nobody writing. */
    if (lstat(o->stage, &st) == 0) remove_tree(o->stage);
    remove_old_temporaries(o);
    if (mkdir(o->stage, 0777) != 0) {
        int e = errno;
        sand_outset_abort(o, 1);
        return sand_error(SAND_EIO, "%s: cannot create directory: %s", o->stage, strerror(e));
    }
    o->staged = 1;
    return SAND_OK;
}

/* File k of the set, by name: a new slot. */
static int outset_slot(sand_outset *o, const char *name)
{
    if (o->n == SAND_OUTSET_MAX || !plain_name(name))
        return -sand_error(SAND_EINVAL, "output set: cannot add '%s'", name);
    int k = o->n++;
    snprintf(o->f[k].name, sizeof o->f[k].name, "%s", name);
    int rc = path_join(o->f[k].path, sizeof o->f[k].path, o->stage, name);
    return rc ? -rc : k;
}

FILE *sand_outset_open(sand_outset *o, const char *name)
{
    int k = outset_slot(o, name);
    if (k < 0) return NULL;
    o->f[k].fp = fopen(o->f[k].path, "w");
    if (!o->f[k].fp) sand_error(SAND_EIO, "%s: cannot write: %s", o->f[k].path, strerror(errno));
    return o->f[k].fp;
}

/* Record a whole file's name in the set. */
static int whole_add(sand_outset *o, const char *name)
{
    if (o->n_whole == o->cap_whole) {
        int cap = o->cap_whole ? 2 * o->cap_whole : 64;
        void *p = realloc(o->whole, (size_t)cap * sizeof *o->whole);
        if (!p) return sand_error(SAND_ENOMEM, "out of memory (output set)");
        o->whole = p;
        o->cap_whole = cap;
    }
    snprintf(o->whole[o->n_whole++], sizeof *o->whole, "%s", name);
    return SAND_OK;
}

FILE *sand_outset_open_whole(sand_outset *o, const char *name)
{
    char p[SAND_SCENE_PATH_MAX + 128];
    if (!plain_name(name)) {
        sand_error(SAND_EINVAL, "output set: cannot add '%s'", name);
        return NULL;
    }
    if (path_join(p, sizeof p, o->stage, name)) return NULL;
    FILE *fp = fopen(p, "w");
    if (!fp) sand_error(SAND_EIO, "%s: cannot write: %s", p, strerror(errno));
    return fp;
}

int sand_outset_close_whole(sand_outset *o, FILE *fp, const char *name)
{
    char p[SAND_SCENE_PATH_MAX + 128];
    path_join(p, sizeof p, o->stage, name);   /* it was opened by this name */
    int bad = fflush(fp) != 0 || ferror(fp) || fsync(fileno(fp)) != 0, e = errno;
    if (fclose(fp) != 0 && !bad) bad = 1, e = errno;
    if (bad) return sand_error(SAND_EIO, "%s: write failed: %s", p, strerror(e ? e : EIO));
    return whole_add(o, name);
}

int sand_outset_adopt_whole(sand_outset *o, const char *name)
{
    char p[SAND_SCENE_PATH_MAX + 128];
    struct stat st;
    int rc = path_join(p, sizeof p, o->stage, name);
    if (rc) return rc;
    if (!plain_name(name) || lstat(p, &st) != 0 || !S_ISREG(st.st_mode))
        return sand_error(SAND_EIO, "%s: missing from the unfinished run (written before its checkpoint)", p);
    return whole_add(o, name);
}

FILE *sand_outset_reopen(sand_outset *o, const char *name, long long length)
{
    int k = outset_slot(o, name);
    if (k < 0) return NULL;
    struct output_file *f = &o->f[k];
    f->fp = fopen(f->path, "r+");
    if (!f->fp) {
        sand_error(SAND_EIO, "%s: cannot reopen the unfinished run's file: %s", f->path, strerror(errno));
        return NULL;
    }
    /* What was written after the checkpoint is written again. */
    struct stat st;
    if (fstat(fileno(f->fp), &st) != 0 || st.st_size < length) {
        sand_error(SAND_EIO, "%s: shorter (%lld bytes) than at the checkpoint (%lld): the unfinished run's files "
                   "were changed", f->path, (long long)st.st_size, length);
        fclose(f->fp);
        f->fp = NULL;
        return NULL;
    }
    if (ftruncate(fileno(f->fp), (off_t)length) != 0 || fseeko(f->fp, (off_t)length, SEEK_SET) != 0) {
        sand_error(SAND_EIO, "%s: cannot truncate to the checkpoint: %s", f->path, strerror(errno));
        fclose(f->fp);
        f->fp = NULL;
        return NULL;
    }
    return f->fp;
}

const char *sand_outset_path(const sand_outset *o, const FILE *fp)
{
    for (int k = 0; k < o->n; k++)
        if (o->f[k].fp == fp) return o->f[k].path;
    return o->stage;
}

int sand_outset_sync(sand_outset *o, long long *lengths)
{
    for (int k = 0; k < o->n; k++) {
        struct output_file *f = &o->f[k];
        if (!f->fp) continue;
        if (fflush(f->fp) != 0 || ferror(f->fp) || fsync(fileno(f->fp)) != 0)
            return sand_error(SAND_EIO, "%s: write failed: %s", f->path, strerror(errno));
        off_t at = ftello(f->fp);
        if (at < 0) return sand_error(SAND_EIO, "%s: cannot tell its length: %s", f->path, strerror(errno));
        if (lengths) lengths[k] = (long long)at;
    }
    return SAND_OK;
}

/* The names the manifest in DIR lists (an earlier run's), into *names
 * (malloc'd; NULL and 0 when there is none or memory runs out: then the
 * earlier run's files stay), and the run it names into run[20] ("" if
 * none). */
static int manifest_read(const char *dir, char (**names)[64], char run[20])
{
    char p[SAND_SCENE_PATH_MAX + 64], line[256];
    *names = NULL;
    run[0] = '\0';
    if (path_join(p, sizeof p, dir, MANIFEST)) return 0;
    FILE *fp = fopen(p, "r");
    if (!fp) return 0;
    int n = 0, cap = 0;
    while (fgets(line, sizeof line, fp)) {
        line[strcspn(line, "\r\n")] = '\0';
        const char *at = line[0] == '#' ? strstr(line, ": the files of run ") : NULL;
        if (at && !run[0]) sscanf(at, ": the files of run %19[0-9a-f]", run);
        if (line[0] == '#' || !plain_name(line)) continue;
        if (n == cap) {
            void *q = realloc(*names, (size_t)(cap = cap ? 2 * cap : 32) * sizeof **names);
            if (!q) { n = 0; break; }
            *names = q;
        }
        memcpy((*names)[n++], line, strlen(line) + 1); /* < 64 */
    }
    if (!n) { free(*names); *names = NULL; }
    fclose(fp);
    return n;
}

/* Whether DIR holds the finished run `run`: its manifest names that run
 * and every file it lists is a regular file there. */
int sand_outset_done(const char *dir, const char *run)
{
    char (*names)[64], id[20], p[SAND_SCENE_PATH_MAX + 64];
    int n = manifest_read(dir, &names, id), ok = n > 0 && strcmp(id, run) == 0;
    for (int k = 0; ok && k < n; k++) {
        struct stat st;
        ok = !path_join(p, sizeof p, dir, names[k]) && stat(p, &st) == 0 && S_ISREG(st.st_mode);
    }
    free(names);
    return ok;
}

/* Whether the set holds a file of this name. */
static int outset_has(const sand_outset *o, const char *name)
{
    for (int k = 0; k < o->n; k++)
        if (!strcmp(name, o->f[k].name)) return 1;
    for (int k = 0; k < o->n_whole; k++)
        if (!strcmp(name, o->whole[k])) return 1;
    return 0;
}

int sand_outset_commit(sand_outset *o, const char *scene)
{
    int rc = SAND_OK;
    char dst[SAND_SCENE_PATH_MAX + 128], tmp[SAND_SCENE_PATH_MAX + 128];
    struct stat st;
    /* 1. Every file complete on disk, or none moves. */
    for (int k = 0; k < o->n; k++) {
        struct output_file *f = &o->f[k];
        if (!f->fp) continue;
        int bad = fflush(f->fp) != 0 || ferror(f->fp) || fsync(fileno(f->fp)) != 0, e = errno;
        bad |= fclose(f->fp) != 0;
        if (bad && !e) e = errno;
        f->fp = NULL;
        if (bad && !rc) rc = sand_error(SAND_EIO, "%s: write failed: %s", f->path, strerror(e));
    }
    /* 2. Every target a file (or nothing): else nothing moves. */
    for (int k = 0; k < o->n + o->n_whole && !rc; k++) {
        if ((rc = path_join(dst, sizeof dst, o->dir, k < o->n ? o->f[k].name : o->whole[k - o->n]))) break;
        if (lstat(dst, &st) == 0 && !S_ISREG(st.st_mode) && !S_ISLNK(st.st_mode))
            rc = sand_error(SAND_EIO, "%s: %s, not a file: nothing of this run was written into %s", dst,
                            S_ISDIR(st.st_mode) ? "is a directory" : "is a device, FIFO or socket", o->dir);
    }
    if (rc) {
        sand_outset_abort(o, 0);
        return rc;
    }
    /* 3. The manifest, staged, naming the run and its files. */
    char (*old)[64];
    char old_run[20];
    int n_old = manifest_read(o->dir, &old, old_run);
    FILE *m = NULL;
    if (!(rc = path_join(tmp, sizeof tmp, o->stage, MANIFEST)) && !(m = fopen(tmp, "w")))
        rc = sand_error(SAND_EIO, "%s: cannot write: %s", tmp, strerror(errno));
    if (m) {
        fprintf(m, "# sand %s: the files of run %s (scene ", sand_version(), o->run);
        sand_put_escaped(m, scene, 0);
        fprintf(m, "), each complete; each names the run in its header (scene.cfg: the run is a hash of it)\n");
        for (int k = 0; k < o->n; k++) fprintf(m, "%s\n", o->f[k].name);
        for (int k = 0; k < o->n_whole; k++) fprintf(m, "%s\n", o->whole[k]);
        int bad = fflush(m) != 0 || ferror(m) || fsync(fileno(m)) != 0, e = errno;
        if (fclose(m) != 0 || bad) rc = sand_error(SAND_EIO, "%s: write failed: %s", tmp, strerror(bad ? e : errno));
    }
    if (rc) {
        free(old);
        sand_outset_abort(o, 0);
        return rc;
    }
    /* 4. Move the files, then the manifest; remove the earlier run's rest. */
    for (int k = 0; k < o->n + o->n_whole && !rc; k++) {
        const char *name = k < o->n ? o->f[k].name : o->whole[k - o->n];
        path_join(dst, sizeof dst, o->dir, name);
        if (k < o->n) snprintf(tmp, sizeof tmp, "%s", o->f[k].path);
        else path_join(tmp, sizeof tmp, o->stage, name);
        if (rename(tmp, dst) != 0)
            rc = sand_error(SAND_EIO, "%s: cannot move into place: %s (the files before it were moved; %s still "
                            "names the earlier run)", dst, strerror(errno), MANIFEST);
    }
    if (!rc) {
        path_join(tmp, sizeof tmp, o->stage, MANIFEST);
        path_join(dst, sizeof dst, o->dir, MANIFEST);
        if (rename(tmp, dst) != 0) rc = sand_error(SAND_EIO, "%s: cannot move into place: %s", dst, strerror(errno));
    }
    for (int i = 0; i < n_old && !rc; i++) {
        int mine = outset_has(o, old[i]);
        if (!mine && !path_join(dst, sizeof dst, o->dir, old[i]) && lstat(dst, &st) == 0 && S_ISREG(st.st_mode))
            unlink(dst);
    }
    free(old);
    if (!rc) fsync(o->dir_fd);
    sand_outset_abort(o, 0);
    return rc;
}

void sand_outset_abort(sand_outset *o, int keep)
{
    for (int k = 0; k < o->n; k++)
        if (o->f[k].fp) {
            fclose(o->f[k].fp);
            o->f[k].fp = NULL;
        }
    if (!keep && o->staged) remove_tree(o->stage);
    o->staged = 0;
    free(o->whole);
    o->whole = NULL;
    o->n_whole = o->cap_whole = 0;
    if (o->dir_fd >= 0) close(o->dir_fd);   /* and the lock with it */
    o->dir_fd = -1;
}
