/* checkpoint.c — the checkpoint file: header, named sections, hash
 * (checkpoint.h). Written to a temporary, flushed to disk and renamed, so
 * that a checkpoint is whole or absent. */
#include "config.h"
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "checkpoint.h"

#define MAGIC "SANDCKPT"
#define FORMAT 1u

/* FNV-1a, 64 bits. */
static uint64_t fnv(uint64_t h, const void *p, size_t n)
{
    const unsigned char *c = p;
    for (size_t i = 0; i < n; i++) h = (h ^ c[i]) * 0x100000001b3ULL;
    return h;
}
#define FNV0 0xcbf29ce484222325ULL

static int put(sand_ckpt *k, const void *p, size_t n)
{
    if (n && fwrite(p, 1, n, k->fp) != n)
        return sand_error(SAND_EIO, "%s: write failed: %s", k->path, strerror(errno));
    k->hash = fnv(k->hash, p, n);
    return SAND_OK;
}

static int get(sand_ckpt *k, void *p, size_t n)
{
    if (n > k->len - k->pos)
        return sand_error(SAND_EINVAL, "%s: ends early: not a whole checkpoint", k->path);
    if (n) memcpy(p, k->buf + k->pos, n);   /* an empty array may be NULL (no walls) */
    k->pos += n;
    return SAND_OK;
}

static int put_str(sand_ckpt *k, const char *s)
{
    uint32_t n = (uint32_t)strlen(s);
    int rc = put(k, &n, sizeof n);
    return rc ? rc : put(k, s, n);
}

static int get_str(sand_ckpt *k, char *s, size_t cap)
{
    uint32_t n = 0;
    int rc = get(k, &n, sizeof n);
    if (rc) return rc;
    if (n >= cap) return sand_error(SAND_EINVAL, "%s: a name of %u bytes: not a checkpoint", k->path, n);
    if ((rc = get(k, s, n))) return rc;
    s[n] = '\0';
    return SAND_OK;
}

int sand_ckpt_create(sand_ckpt *k, const char *path, const char *run)
{
    memset(k, 0, sizeof *k);
    snprintf(k->path, sizeof k->path, "%s", path);
    k->hash = FNV0;
    k->fp = fopen(path, "wb");
    if (!k->fp) return sand_error(SAND_EIO, "%s: cannot write: %s", path, strerror(errno));
    uint32_t fmt = FORMAT;
    int rc = put(k, MAGIC, 8);
    if (!rc) rc = put(k, &fmt, sizeof fmt);
    if (!rc) rc = put_str(k, sand_version());
    if (!rc) rc = put_str(k, run);
    return rc;
}

int sand_ckpt_finish(sand_ckpt *k, const char *final)
{
    uint64_t h = k->hash;
    int rc = put(k, &h, sizeof h);
    if (!rc && (fflush(k->fp) != 0 || fsync(fileno(k->fp)) != 0))
        rc = sand_error(SAND_EIO, "%s: write failed: %s", k->path, strerror(errno));
    if (fclose(k->fp) != 0 && !rc) rc = sand_error(SAND_EIO, "%s: write failed: %s", k->path, strerror(errno));
    k->fp = NULL;
    if (!rc && rename(k->path, final) != 0)
        rc = sand_error(SAND_EIO, "%s: cannot move into place: %s", final, strerror(errno));
    if (rc) remove(k->path);
    return rc;
}

int sand_ckpt_load(sand_ckpt *k, const char *path, const char *run)
{
    memset(k, 0, sizeof *k);
    k->reading = 1;
    snprintf(k->path, sizeof k->path, "%s", path);
    FILE *fp = fopen(path, "rb");
    if (!fp) return sand_error(SAND_EIO, "%s: cannot open: %s", path, strerror(errno));
    size_t cap = 1 << 16;
    k->buf = malloc(cap);
    while (k->buf) {
        k->len += fread(k->buf + k->len, 1, cap - k->len, fp);
        if (k->len < cap) break;
        unsigned char *b = cap <= SIZE_MAX / 2 ? realloc(k->buf, 2 * cap) : NULL;
        if (!b) { free(k->buf); k->buf = NULL; break; }
        k->buf = b;
        cap *= 2;
    }
    int bad = ferror(fp);
    fclose(fp);
    if (!k->buf) return sand_error(SAND_ENOMEM, "%s: out of memory reading it", path);
    if (bad) return sand_error(SAND_EIO, "%s: cannot read: %s", path, strerror(errno));
    char magic[8];
    uint32_t fmt = 0;
    uint64_t h;
    if (k->len < 8 + sizeof fmt + sizeof h || memcmp(k->buf, MAGIC, 8) != 0)
        return sand_error(SAND_EINVAL, "%s: not a sand checkpoint", path);
    memcpy(&h, k->buf + k->len - sizeof h, sizeof h);
    if (fnv(FNV0, k->buf, k->len - sizeof h) != h)
        return sand_error(SAND_EINVAL, "%s: damaged (its hash does not match its contents): not resumable", path);
    k->len -= sizeof h;
    int rc = get(k, magic, 8);
    if (!rc) rc = get(k, &fmt, sizeof fmt);
    if (!rc && fmt != FORMAT)
        return sand_error(SAND_EINVAL, "%s: checkpoint format %u, this sand reads format %u", path, fmt, FORMAT);
    if (!rc) rc = get_str(k, k->version, sizeof k->version);
    if (!rc) rc = get_str(k, k->run, sizeof k->run);
    if (rc) return rc;
    if (strcmp(k->version, sand_version()) != 0)
        return sand_error(SAND_EINVAL, "%s: written by sand %s, this is sand %s: a checkpoint resumes only in the "
                          "version that wrote it (run the scene afresh)", path, k->version, sand_version());
    if (run && strcmp(k->run, run) != 0)
        return sand_error(SAND_EINVAL, "%s: the checkpoint of run %s, not of this scene (run %s): the scene, or "
                          "its grains file, changed since", path, k->run, run);
    return SAND_OK;
}

void sand_ckpt_close(sand_ckpt *k)
{
    if (k->fp) {
        fclose(k->fp);
        remove(k->path);
    }
    k->fp = NULL;
    free(k->buf);
    k->buf = NULL;
}

/* The section header: tag, element size, count. */
static int section(sand_ckpt *k, const char *tag, size_t size, size_t count)
{
    uint64_t sz = size, n = count;
    if (!k->reading) {
        int rc = put_str(k, tag);
        if (!rc) rc = put(k, &sz, sizeof sz);
        return rc ? rc : put(k, &n, sizeof n);
    }
    char t[128];
    uint64_t fsz = 0, fn = 0;
    int rc = get_str(k, t, sizeof t);
    if (!rc) rc = get(k, &fsz, sizeof fsz);
    if (!rc) rc = get(k, &fn, sizeof fn);
    if (rc) return rc;
    if (strcmp(t, tag) != 0 || fsz != sz || fn != n)
        return sand_error(SAND_EINVAL, "%s: section '%s' (%llu x %llu bytes) where this build reads '%s' (%llu x "
                          "%llu): written by another build or for another scene", k->path, t,
                          (unsigned long long)fn, (unsigned long long)fsz, tag, (unsigned long long)n,
                          (unsigned long long)sz);
    return SAND_OK;
}

int sand_ckpt_io(sand_ckpt *k, const char *tag, void *p, size_t size, size_t count)
{
    if (count && size > SIZE_MAX / count) return sand_error(SAND_EINVAL, "%s: section '%s' too large", k->path, tag);
    int rc = section(k, tag, size, count);
    if (rc) return rc;
    return k->reading ? get(k, p, size * count) : put(k, p, size * count);
}

int sand_ckpt_same(sand_ckpt *k, const char *tag, const void *p, size_t size, size_t count, const char *what)
{
    if (!k->reading) return sand_ckpt_io(k, tag, (void *)p, size, count);
    int rc = section(k, tag, size, count);
    if (rc) return rc;
    if (size * count > k->len - k->pos) return sand_error(SAND_EINVAL, "%s: ends early: not a whole checkpoint", k->path);
    if (memcmp(k->buf + k->pos, p, size * count) != 0)
        return sand_error(SAND_EINVAL, "%s: %s differs from this scene's: not this scene's checkpoint", k->path, what);
    k->pos += size * count;
    return SAND_OK;
}

int sand_ckpt_array(sand_ckpt *k, const char *tag, void **p, size_t *cap, size_t size, size_t n)
{
    if (k->reading && n > *cap) {
        /* Bounded by what the file holds: a damaged count allocates nothing large. */
        if (size && n > (k->len - k->pos) / size)
            return sand_error(SAND_EINVAL, "%s: section '%s' longer than the file", k->path, tag);
        void *q = realloc(*p, n * size);
        if (!q) return sand_error(SAND_ENOMEM, "out of memory (%zu x %zu bytes)", n, size);
        *p = q;
        *cap = n;
    }
    return sand_ckpt_io(k, tag, *p, size, n);
}
