/* scene.c — a scene from its text: the text layer (scene_text.c), then
 * libconfig's tree, the --set overrides (scene_set.c), then one pass of
 * the field table (scene_fields.c) that checks and stores every field,
 * then the few rules that tie fields together and the defaults computed
 * from other fields. */
#include "config.h"
#include <errno.h>
#include <inttypes.h>
#include <libconfig.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include "sand.h"
#include "scene_internal.h"

/* ------------------------------------------------------------------ */
/* Messages: "SOURCE:LINE: field 'a.b[2].c': what was expected".       */

typedef struct reader {
    const char *source;       /* the file, or builtin:NAME */
    const scene_text *text;   /* its lines, back to the files */
    const char *dir;          /* for a relative geometry.path */
    int kind;                 /* geometry.kind; -1 before it is known */
    const config_setting_t *root;
    const config_setting_t **seen; /* per row: where its value came from */
} reader;

/* The dotted path of a setting: geometry.r1, walls[0].radius. */
static void setting_path(const config_setting_t *s, char *buf, size_t len)
{
    const config_setting_t *chain[32];
    int n = 0;
    for (const config_setting_t *p = s; p && config_setting_parent(p) && n < 32; p = config_setting_parent(p))
        chain[n++] = p;
    size_t k = 0;
    buf[0] = '\0';
    for (int q = n - 1; q >= 0; q--) {
        const char *name = config_setting_name(chain[q]);
        int w;
        if (name) w = snprintf(buf + k, len - k, "%s%s", k ? "." : "", name);
        else w = snprintf(buf + k, len - k, "[%d]", config_setting_index(chain[q]));
        if (w < 0 || (size_t)w >= len - k) break;
        k += (size_t)w;
    }
}

/* Where a setting came from: the --set that made it, or its file:line. */
static void locate(const reader *r, const config_setting_t *s, char *buf, size_t len)
{
    for (const config_setting_t *p = s; p; p = config_setting_parent(p))
        if (config_setting_get_hook(p)) {
            snprintf(buf, len, "--set %s", (const char *)config_setting_get_hook(p));
            return;
        }
    int line = s ? (int)config_setting_source_line(s) : 0;
    if (line > 0 && r->text) {
        const char *file;
        int fl;
        sand_scene_text_where(r->text, line, &file, &fl);
        snprintf(buf, len, "%s:%d", file, fl);
    } else {
        snprintf(buf, len, "%s", r->source);
    }
}

/* An error about setting s, or about its missing member `key`. */
static int bad(const reader *r, const config_setting_t *s, const char *key, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
static int bad(const reader *r, const config_setting_t *s, const char *key, const char *fmt, ...)
{
    char loc[SAND_SCENE_PATH_MAX + 600], path[256], full[300], what[1024];
    locate(r, s, loc, sizeof loc);
    setting_path(s, path, sizeof path);
    snprintf(full, sizeof full, "%s%s%s", path, path[0] && key ? "." : "", key ? key : "");
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(what, sizeof what, fmt, ap);
    va_end(ap);
    return sand_scene_error(SAND_EINVAL, "%s: field '%s': %s", loc, full, what);
}

/* What a setting holds, for "found ...". */
static void found(const config_setting_t *s, char *buf, size_t len)
{
    switch (config_setting_type(s)) {
    case CONFIG_TYPE_INT: snprintf(buf, len, "%d", config_setting_get_int(s)); break;
    case CONFIG_TYPE_INT64: snprintf(buf, len, "%lld", config_setting_get_int64(s)); break;
    case CONFIG_TYPE_FLOAT: snprintf(buf, len, "%g", config_setting_get_float(s)); break;
    case CONFIG_TYPE_BOOL: snprintf(buf, len, "%s", config_setting_get_bool(s) ? "true" : "false"); break;
    case CONFIG_TYPE_STRING: snprintf(buf, len, "\"%.40s\"", config_setting_get_string(s)); break;
    case CONFIG_TYPE_GROUP: snprintf(buf, len, "a group"); break;
    case CONFIG_TYPE_ARRAY: snprintf(buf, len, "an array"); break;
    default: snprintf(buf, len, "a list"); break;
    }
}

static int expected(const reader *r, const scene_field *f, const config_setting_t *s)
{
    char e[512], x[64];
    sand_scene_field_expect(f, e, sizeof e);
    found(s, x, sizeof x);
    return bad(r, s, NULL, "expected %s, found %s", e, x);
}

/* ------------------------------------------------------------------ */
/* One field.                                                          */

static int is_number(const config_setting_t *s)
{
    int t = config_setting_type(s);
    return t == CONFIG_TYPE_INT || t == CONFIG_TYPE_INT64 || t == CONFIG_TYPE_FLOAT;
}

static int is_integer(const config_setting_t *s)
{
    int t = config_setting_type(s);
    return t == CONFIG_TYPE_INT || t == CONFIG_TYPE_INT64;
}

static double number_of(const config_setting_t *s)
{
    switch (config_setting_type(s)) {
    case CONFIG_TYPE_INT: return config_setting_get_int(s);
    case CONFIG_TYPE_INT64: return (double)config_setting_get_int64(s);
    default: return config_setting_get_float(s);
    }
}

static long long integer_of(const config_setting_t *s)
{
    return config_setting_type(s) == CONFIG_TYPE_INT ? config_setting_get_int(s) : config_setting_get_int64(s);
}

static int in_range(const scene_field *f, double x)
{
    const char *ends = f->ends ? f->ends : "[]";
    return isfinite(x) && (ends[0] == '[' ? x >= f->lo : x > f->lo) && (ends[1] == ']' ? x <= f->hi : x < f->hi);
}

/* A scene name becomes ./sand-out/NAME: it must be one safe component. */
static const char *unsafe_name(const char *s)
{
    if (!s[0]) return "it is empty";
    if (s[0] == '.') return "it starts with '.'";
    if (s[0] == '-') return "it starts with '-'";
    if (strchr(s, '/')) return "it contains '/'";
    if (strstr(s, "..")) return "it contains '..'";
    for (const unsigned char *p = (const unsigned char *)s; *p; p++)
        if (*p < 0x20 || *p == 0x7f) return "it contains a control character";
    return NULL;
}

static int read_group(reader *r, const char *g, const config_setting_t *gs, char *base);

/* A relative geometry.path is the scene file's neighbour; one from
 * --set is relative to the working directory. */
static int from_set(const config_setting_t *s)
{
    for (const config_setting_t *p = s; p; p = config_setting_parent(p))
        if (config_setting_get_hook(p)) return 1;
    return 0;
}

static int read_path(reader *r, const scene_field *f, const config_setting_t *s, char *base)
{
    char *out = base + f->off;
    const char *v = config_setting_get_string(s);
    int set = from_set(s);
    if (v[0] == '/' || set || !r->dir || strcmp(r->dir, ".") == 0) snprintf(out, f->size, "%s", v);
    else if (snprintf(out, f->size, "%s/%s", r->dir, v) >= (int)f->size) return bad(r, s, NULL, "path too long");
    FILE *fp = fopen(out, "r");
    if (!fp) return bad(r, s, NULL, "cannot open '%s': %s", out, strerror(errno));
    fclose(fp);
    /* Absolute, so that the printed scene works from anywhere. */
    char *abs = realpath(out, NULL);
    if (abs && strlen(abs) < f->size) strcpy(out, abs);
    free(abs);
    /* the line in its file, for the XYZ reader's messages */
    const char *file;
    int line = 0;
    if (!set && config_setting_source_line(s) > 0)
        sand_scene_text_where(r->text, (int)config_setting_source_line(s), &file, &line);
    *(int *)(base + f->off2) = line;
    return SAND_OK;
}

static int read_value(reader *r, const scene_field *row, const config_setting_t *s, char *base)
{
    scene_field bound = sand_scene_field_bound(row), *f = &bound;
    char *p = base + f->off;
    int t = config_setting_type(s);
    switch (f->type) {
    case SF_GROUP:
        if (t == CONFIG_TYPE_STRING && f->shorthand) return read_group(r, f->path, s, base);
        if (t != CONFIG_TYPE_GROUP) return expected(r, f, s);
        return read_group(r, f->path, s, base);
    case SF_LIST: {
        if (t != CONFIG_TYPE_LIST) return expected(r, f, s);
        int n = config_setting_length(s);
        if (n > f->hi) return bad(r, s, NULL, "expected at most %.0f, found %d", f->hi, n);
        char elem[128];
        snprintf(elem, sizeof elem, "%s[]", f->path);
        for (int k = 0; k < n; k++) {
            const config_setting_t *e = config_setting_get_elem(s, (unsigned)k);
            const scene_field *ef = sand_scene_field_find(elem, strlen(elem), r->kind);
            if (!config_setting_is_group(e)) return expected(r, ef, e);
            int rc = read_group(r, elem, e, p + (size_t)k * f->size);
            if (rc) return rc;
        }
        *(int *)(base + f->off2) = n;
        return SAND_OK;
    }
    case SF_RADIUS:
        if (t == CONFIG_TYPE_STRING) {
            if (strcmp(config_setting_get_string(s), "flat") != 0) return expected(r, f, s);
            *(double *)p = SAND_FLAT;
            return SAND_OK;
        }
        /* fall through */
    case SF_DOUBLE:
        if (!is_number(s) || !in_range(f, number_of(s))) return expected(r, f, s);
        *(double *)p = number_of(s);
        return SAND_OK;
    case SF_LONG:
        if (!is_integer(s) || !in_range(f, (double)integer_of(s))) return expected(r, f, s);
        *(long *)p = (long)integer_of(s);
        return SAND_OK;
    case SF_SEED:
        /* the text layer refuses integers beyond 2^63 - 1 */
        if (!is_integer(s) || integer_of(s) < 0) return expected(r, f, s);
        *(uint64_t *)p = (uint64_t)integer_of(s);
        return SAND_OK;
    case SF_BOOL:
        if (t != CONFIG_TYPE_BOOL) return expected(r, f, s);
        *(int *)p = config_setting_get_bool(s);
        return SAND_OK;
    case SF_STRING:
    case SF_NAME:
    case SF_PATH:
    case SF_PRESET: {
        if (t != CONFIG_TYPE_STRING) return expected(r, f, s);
        const char *v = config_setting_get_string(s);
        if (strlen(v) >= f->size) return bad(r, s, NULL, "expected at most %zu characters", f->size - 1);
        if (f->type == SF_PATH) return read_path(r, f, s, base);
        if (f->type == SF_NAME && unsafe_name(v))
            return bad(r, s, NULL, "expected a safe file name (outputs go to ./sand-out/NAME): %s",
                       unsafe_name(v));
        if (f->type == SF_PRESET) {
            sand_scene *sc = (sand_scene *)base;
            if (sand_material_preset(v, &sc->mat)) return expected(r, f, s);
        }
        strcpy(p, v);
        return SAND_OK;
    }
    case SF_ENUM:
    case SF_AT: {
        unsigned v;
        if (t != CONFIG_TYPE_STRING || !sand_scene_name_find(f->names, config_setting_get_string(s), &v))
            return expected(r, f, s);
        if (f->type == SF_ENUM) {
            *(int *)p = (int)v;
        } else {
            *(int *)p = (int)v / 2;
            *(int *)(base + f->off2) = v % 2 ? 1 : -1;
        }
        return SAND_OK;
    }
    case SF_MASK: {
        if (t != CONFIG_TYPE_ARRAY && t != CONFIG_TYPE_LIST) return expected(r, f, s);
        unsigned mask = 0;
        for (int k = 0; k < config_setting_length(s); k++) {
            const config_setting_t *e = config_setting_get_elem(s, (unsigned)k);
            unsigned v;
            if (config_setting_type(e) != CONFIG_TYPE_STRING ||
                !sand_scene_name_find(f->names, config_setting_get_string(e), &v)) {
                char names[512];
                sand_scene_names_list(f->names, names, sizeof names);
                return bad(r, e, NULL, "expected one of %s", names);
            }
            mask |= v;
        }
        *(unsigned *)p = mask;
        return SAND_OK;
    }
    }
    return SAND_OK;
}

/* A field not given: its default, or a message when it has none. The
 * defaults that depend on other fields come later (resolve). */
static int absent(reader *r, const scene_field *row, const config_setting_t *parent, char *base)
{
    scene_field bound = sand_scene_field_bound(row), *f = &bound;
    char *p = base + f->off;
    if (f->flags & SF_REQUIRED) {
        char e[512];
        sand_scene_field_expect(f, e, sizeof e);
        if (parent) return bad(r, parent, sand_scene_field_key(f), "missing: expected %s", e);
        return sand_scene_error(SAND_EINVAL, "%s: field '%s': missing: expected %s", r->source, f->path, e);
    }
    switch (f->type) {
    case SF_GROUP: return read_group(r, f->path, NULL, base);
    case SF_LIST: *(int *)(base + f->off2) = 0; return SAND_OK;
    case SF_PRESET: {
        sand_scene *sc = (sand_scene *)base;
        if (parent) {
            /* a material given field by field */
            memset(&sc->mat, 0, sizeof sc->mat);
            strcpy(sc->mat.name, "custom");
            sc->material_preset[0] = '\0';
        } else {
            sand_material_preset(f->sdef, &sc->mat);
            snprintf(sc->material_preset, sizeof sc->material_preset, "%s", f->sdef);
        }
        return SAND_OK;
    }
    default: break;
    }
    if (f->derived) return SAND_OK;
    switch (f->type) {
    case SF_DOUBLE:
    case SF_RADIUS: *(double *)p = f->def; break;
    case SF_LONG: *(long *)p = (long)f->def; break;
    case SF_SEED: *(uint64_t *)p = (uint64_t)f->def; break;
    case SF_BOOL:
    case SF_ENUM: *(int *)p = (int)f->def; break;
    case SF_MASK: *(unsigned *)p = (unsigned)f->def; break;
    case SF_STRING:
    case SF_NAME:
    case SF_PATH: snprintf(p, f->size, "%s", f->sdef ? f->sdef : ""); break;
    default: break;
    }
    return SAND_OK;
}

/* The rows of group g (path, "" at the top) from setting gs: NULL when
 * the group is not given, a string when it is the group's shorthand. */
static int read_group(reader *r, const char *g, const config_setting_t *gs, char *base)
{
    size_t glen = strlen(g);
    int group = gs && config_setting_is_group(gs);
    const scene_field *gf = glen ? sand_scene_field_find(g, glen, -1) : NULL;
    const char *shorthand = gf ? gf->shorthand : NULL;
    if (group) {
        /* every key known (the text layer checked the file's, kind aside) */
        int n = config_setting_length(gs);
        for (int k = 0; k < n; k++) {
            const config_setting_t *m = config_setting_get_elem(gs, (unsigned)k);
            char path[256], shown[256], msg[1024];
            snprintf(path, sizeof path, "%s%s%s", g, glen ? "." : "", config_setting_name(m));
            if (sand_scene_field_find(path, strlen(path), r->kind)) continue;
            int other = sand_scene_field_find(path, strlen(path), -1) != NULL;
            setting_path(gs, shown, sizeof shown);
            sand_scene_unknown_msg(msg, sizeof msg, shown, g, glen, r->kind, other);
            return bad(r, m, NULL, "%s", msg);
        }
    }
    for (int k = 0; k < sand_scene_n_fields; k++) {
        const scene_field *f = &sand_scene_fields[k];
        if (!sand_scene_field_in(f, g, glen) || !sand_scene_field_applies(f, r->kind)) continue;
        const config_setting_t *s = NULL;
        if (group) s = config_setting_get_member(gs, sand_scene_field_key(f));
        else if (gs && shorthand && strcmp(sand_scene_field_key(f), shorthand) == 0)
            s = gs; /* material = "silica" is material = { preset = "silica"; } */
        r->seen[k] = s;
        int rc = s ? read_value(r, f, s, base) : absent(r, f, gs, base);
        if (rc) return rc;
    }
    return SAND_OK;
}

/* ------------------------------------------------------------------ */
/* The rules between fields, and the defaults computed from others.    */

static const scene_field *row(const reader *r, const char *path)
{
    const scene_field *f = sand_scene_field_find(path, strlen(path), r->kind);
    if (!f) abort(); /* a path below that the table lacks */
    return f;
}

/* The setting a field was read from; NULL when it was not given (or
 * is not a field of this geometry kind). */
static const config_setting_t *given(const reader *r, const char *path)
{
    const scene_field *f = sand_scene_field_find(path, strlen(path), r->kind);
    return f ? r->seen[f - sand_scene_fields] : NULL;
}

/* An error about field `path`: at its setting, else at its group's. */
static int bad_field(const reader *r, const char *path, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static int bad_field(const reader *r, const char *path, const char *fmt, ...)
{
    char what[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(what, sizeof what, fmt, ap);
    va_end(ap);
    const config_setting_t *s = given(r, path);
    if (s) return bad(r, s, NULL, "%s", what);
    size_t plen = sand_scene_field_parent(path, strlen(path));
    const char *key = path + (plen ? plen + 1 : 0);
    char gpath[128];
    snprintf(gpath, sizeof gpath, "%.*s", (int)plen, path);
    const config_setting_t *g = plen ? config_setting_lookup((config_setting_t *)r->root, gpath) : r->root;
    if (g) return bad(r, g, key, "%s", what);
    return sand_scene_error(SAND_EINVAL, "%s: field '%s': %s", r->source, path, what);
}

/* Of the fields that break a rule together, the one to blame: a --set
 * one first (it is what changed), else the first given. */
static const char *blame(const reader *r, const char *const *paths, int n)
{
    const char *first = NULL;
    for (int k = 0; k < n; k++) {
        const config_setting_t *s = given(r, paths[k]);
        if (s && from_set(s)) return paths[k];
        if (s && !first) first = paths[k];
    }
    return first ? first : paths[0];
}

static int resolve_material(reader *r, sand_scene *sc)
{
    static const char *const needed[] = {"material.E", "material.nu", "material.gamma", "material.rho",
                                         "material.xi_crit"};
    if (!sc->material_preset[0])
        for (size_t k = 0; k < sizeof needed / sizeof *needed; k++)
            if (!given(r, needed[k])) {
                char e[256];
                sand_scene_field_expect(row(r, needed[k]), e, sizeof e);
                return bad_field(r, needed[k], "missing: a material without a preset needs it; expected %s", e);
            }
    if (sand_material_check(&sc->mat)) {
        char msg[512];
        snprintf(msg, sizeof msg, "%s", sand_errmsg());
        const config_setting_t *m = config_setting_get_member(r->root, "material");
        return m ? bad(r, m, NULL, "%s", msg) : sand_scene_error(SAND_EINVAL, "%s: %s", r->source, msg);
    }
    return SAND_OK;
}

static int resolve_name(reader *r, sand_scene *sc)
{
    if (given(r, "name")) return SAND_OK;
    /* the file's base name up to its first '.' */
    const char *base = strrchr(r->source, '/');
    base = base ? base + 1 : r->source;
    if (strncmp(base, "builtin:", 8) == 0) base += 8;
    snprintf(sc->name, sizeof sc->name, "%.*s", (int)strcspn(base, "."), base);
    const char *why = unsafe_name(sc->name);
    if (why)
        return sand_scene_error(SAND_EINVAL, "%s: field 'name': missing, and the file's name gives \"%s\", not a safe "
                           "file name (%s): write name = \"...\";", r->source, sc->name, why);
    return SAND_OK;
}

static int resolve_geometry(reader *r, sand_scene *sc)
{
    __typeof__(sc->geometry) *G = &sc->geometry;
    if (G->kind == SAND_GEOM_PAIR) {
        if (isinf(G->r2)) {
            if (given(r, "geometry.wall") && !G->r2_wall)
                return bad_field(r, "geometry.wall", "expected true: a flat is always a wall");
            G->r2_wall = 1;
        }
        if (!(G->impact < G->r1 + G->r2))
            return bad_field(r, "geometry.impact", "expected an impact parameter below r1 + r2 = %g cm, found %g",
                             G->r1 + G->r2, G->impact);
        if (!given(r, "geometry.gap")) G->gap = 1e-3 * G->r1; /* a short free flight */
        double lo = -0.5 * fmin(G->r1, G->r2);
        if (!(G->gap > lo))
            return bad_field(r, "geometry.gap", "expected a gap above -min(r1, r2)/2 = %g cm, found %g", lo, G->gap);
        if (G->gap == 0)
            return bad_field(r, "geometry.gap", "expected a gap != 0 (0 is the contact threshold itself)");
    }
    /* cut_height alone (a slab) is for a box periodic along x and y: resolve_box */
    if (sand_scene_field_find("geometry.cut_height", 19, r->kind) && G->cut_diameter > 0 && !(G->cut_height > 0))
        return bad_field(r, "geometry.cut_height", "expected cut_diameter and cut_height both > 0 (a cut) or both 0 "
                         "(none)");
    if (G->kind == SAND_GEOM_CCP && 4.0 * G->nx * G->ny * G->nz > 1e7) {
        static const char *const cells[] = {"geometry.nx", "geometry.ny", "geometry.nz"};
        return bad_field(r, blame(r, cells, 3), "expected at most 1e7 grains (4 nx ny nz), found %.0f",
                         4.0 * G->nx * G->ny * G->nz);
    }
    return SAND_OK;
}

static int resolve_channels(reader *r, sand_scene *sc)
{
    __typeof__(sc->channels) *C = &sc->channels;
    static const char *const mech[] = {"channels.normal", "channels.roll", "channels.slide", "channels.twist"};
    if (!(C->normal || C->roll || C->slide || C->twist))
        return bad_field(r, blame(r, mech, 4), "expected at least one of normal, roll, slide, twist on");
    if (!given(r, "channels.asperity.on")) C->asperity = given(r, "channels.asperity") != NULL;
    if (!given(r, "channels.asperity.yield")) C->yield = sc->mat.yield;
    if (C->asperity && !given(r, "channels.asperity.h")) {
        char e[256];
        sand_scene_field_expect(row(r, "channels.asperity.h"), e, sizeof e);
        return bad_field(r, "channels.asperity.h", "missing: the asperity channel is on; expected %s", e);
    }
    if (C->asperity && !(C->yield > 0))
        return bad_field(r, "channels.asperity.yield",
                         "missing: the material has no yield strength; expected one > 0 dyn/cm^2");
    return SAND_OK;
}

/* A wall's field, for a message: its setting in the k-th wall. */
static const config_setting_t *wall_setting(const reader *r, int k, const char *key)
{
    const config_setting_t *l = config_setting_get_member(r->root, "walls");
    const config_setting_t *w = l ? config_setting_get_elem(l, (unsigned)k) : NULL;
    const config_setting_t *m = w ? config_setting_get_member(w, key) : NULL;
    return m ? m : w ? w : l;
}

static int resolve_walls(reader *r, sand_scene *sc)
{
    for (int k = 0; k < sc->n_walls; k++) {
        const sand_scene_wall *W = &sc->walls[k];
        if (W->force != 0 && !(W->mass > 0))
            return bad(r, wall_setting(r, k, "force"), NULL,
                       "an applied force (%g dyn) needs a driven wall: set walls[%d].mass > 0 g", W->force, k);
    }
    return SAND_OK;
}

/* The periodic box: a length on each periodic axis and only there (an
 * origin elsewhere is unused: the printer writes every one); walls
 * (planes) only along the other axes. */
static int resolve_box(reader *r, sand_scene *sc)
{
    static const char *const len[3] = {"box.length_x", "box.length_y", "box.length_z"};
    static const char *const org[3] = {"box.origin_x", "box.origin_y", "box.origin_z"};
    if (sc->box.fit && !sc->box.periodic)
        return bad_field(r, "box.fit", "a fitted box needs periodic axes: set box.periodic");
    for (int k = 0; k < 3 && sc->box.fit; k++)
        if (given(r, len[k]) || given(r, org[k]))
            return bad_field(r, given(r, len[k]) ? len[k] : org[k],
                             "box.fit takes the box from the grains: expected no length or origin");
    for (int k = 0; k < 3; k++) {
        int per = sc->box.periodic >> k & 1;
        if (per && !sc->box.fit && !(sc->box.length[k] > 0))
            return bad_field(r, given(r, "box.periodic") ? "box.periodic" : len[k],
                             "%c is periodic: expected box.%s > 0 cm too", "xyz"[k], len[k] + 4);
        if (!per && given(r, len[k]))
            return bad_field(r, len[k], "expected it only on a periodic axis: add \"%c\" to box.periodic", "xyz"[k]);
    }
    if (sc->box.strain_rate > 0 && !sc->box.periodic)
        return bad_field(r, "box.strain_rate", "a shrinking box needs periodic axes: set box.periodic");
    if (sc->box.strain_rate > 0 && sc->n_walls)
        return bad_field(r, "box.strain_rate", "a shrinking box takes no walls (the remap would shear their "
                         "contacts): expected no walls, or box.strain_rate = 0");
    const __typeof__(sc->geometry) *G = &sc->geometry;
    int across = (sc->box.periodic & 3) == 3;   /* x and y repeat: the cake is laterally infinite */
    if (G->cut_height > 0 && !(G->cut_diameter > 0) && !across)
        return bad_field(r, "geometry.cut_diameter", "expected cut_diameter and cut_height both > 0 (a cut) or both "
                         "0 (none); cut_height alone (a slab) only in a box periodic along x and y");
    if (G->cut_diameter > 0 && across)
        return bad_field(r, "geometry.cut_diameter", "a cylinder cut in a box periodic along x and y would not fill "
                         "the box the compression measures as the cake: expected 0, and cut_height alone (a slab)");
    if (G->cut_height > 0 && !(G->cut_diameter > 0) && sc->box.fit)
        return bad_field(r, "box.fit", "a slab cut (cut_height alone) spans the box's lengths, which box.fit takes "
                         "from the grains after the cut: give box.length_x and box.length_y instead");
    if (G->kind == SAND_GEOM_RBD)
        for (int k = 0; k < 2; k++) {
            /* the deposit repeats with the box: the same square */
            if (!(sc->box.periodic >> k & 1) || sc->box.fit) continue;
            if (sc->box.length[k] != G->side)
                return bad_field(r, len[k], "an RBD cake deposited in a box periodic along %c repeats with it: "
                                 "expected box.%s = geometry.side = %g cm, found %g", "xyz"[k], len[k] + 4,
                                 G->side, sc->box.length[k]);
            if (sc->box.origin[k] != 0)
                return bad_field(r, org[k], "an RBD cake is deposited in [0, side): expected box.%s = 0, found %g",
                                 org[k] + 4, sc->box.origin[k]);
        }
    for (int k = 0; k < sc->n_walls && sc->box.periodic; k++) {
        const sand_scene_wall *W = &sc->walls[k];
        if (!isinf(W->radius))
            return bad(r, wall_setting(r, k, "radius"), NULL,
                       "a wall sphere does not repeat with the periodic box: expected \"flat\" (a plane)");
        if (sc->box.periodic >> W->axis & 1)
            return bad(r, wall_setting(r, k, "at"), NULL,
                       "the wall faces along %c, a periodic axis (box.periodic): expected a wall on another axis",
                       "xyz"[W->axis]);
    }
    return SAND_OK;
}

static int resolve_output(reader *r, sand_scene *sc)
{
    static const char *const walls[] = {"observers", "walls"};
    if ((sc->observers & (SAND_OBS_WALL_FORCE | SAND_OBS_FILLING)) && sc->n_walls == 0)
        return bad_field(r, blame(r, walls, 2), "\"wall_force\" and \"filling_factor\" need walls");
    int in_box = sc->box.periodic == 7 && sc->box.strain_rate > 0;
    if ((sc->observers & SAND_OBS_COMPRESSION) && sc->n_walls != 2 && !in_box)
        return bad_field(r, blame(r, walls, 2), "\"compression\" needs two walls (one fixed, one moving), or "
                         "a shrinking box (x, y, z periodic and box.strain_rate > 0)");
    if ((sc->observers & SAND_OBS_BOX) && sc->box.periodic != 7)
        return bad_field(r, given(r, "box.periodic") ? "box.periodic" : "observers",
                         "\"box\" (the pressure of a volume) needs x, y and z periodic");
    if (sc->output.vtp && !(sc->output.xyz_interval > 0))
        return bad_field(r, "output.vtp", "the ParaView frames come at output.xyz_interval: expected it > 0 too");
    if (!given(r, "output.csv_interval")) sc->output.csv_interval = sc->time.duration / 1000; /* 1000 rows */
    return SAND_OK;
}

/* geometry.kind says which rows apply: read it before the rest. */
static int peek_kind(const config_setting_t *root)
{
    const config_setting_t *g = config_setting_get_member(root, "geometry"), *k;
    if (!g || !config_setting_is_group(g) || !(k = config_setting_get_member(g, "kind")) ||
        config_setting_type(k) != CONFIG_TYPE_STRING)
        return -1;
    unsigned v;
    return sand_scene_name_find(&sand_scene_kinds, config_setting_get_string(k), &v) ? (int)v : -1;
}

static int scene_from_config(reader *r, config_t *cfg, sand_scene *sc)
{
    memset(sc, 0, sizeof *sc);
    snprintf(sc->source, sizeof sc->source, "%s", r->source);
    r->root = config_root_setting(cfg);
    r->kind = peek_kind(r->root);
    r->seen = calloc((size_t)sand_scene_n_fields, sizeof *r->seen);
    if (!r->seen) return sand_error(SAND_ENOMEM, "out of memory reading the scene");
    int rc = read_group(r, "", r->root, (char *)sc);
    if (!rc) rc = resolve_name(r, sc);
    if (!rc) rc = resolve_material(r, sc);
    if (!rc) rc = resolve_geometry(r, sc);
    if (!rc) rc = resolve_channels(r, sc);
    if (!rc) rc = resolve_walls(r, sc);
    if (!rc) rc = resolve_box(r, sc);
    if (!rc) rc = resolve_output(r, sc);
    free(r->seen);
    r->seen = NULL;
    return rc;
}

/* ------------------------------------------------------------------ */

static void dir_of(const char *path, char *dir, size_t len)
{
    const char *slash = strrchr(path, '/');
    if (!slash) snprintf(dir, len, ".");
    else if (slash == path) snprintf(dir, len, "/");
    else snprintf(dir, len, "%.*s", (int)(slash - path), path);
}

static int scene_read(sand_scene *s, const char *source, const char *path, const char *text,
                      const char *const *sets, int n_sets)
{
    char dir[SAND_SCENE_PATH_MAX];
    dir_of(path ? path : ".", dir, sizeof dir);
    scene_text t;
    int rc = sand_scene_text_read(&t, source, path, text, path ? dir : ".", NULL);
    if (rc) return rc;
    config_t cfg;
    config_init(&cfg);
    config_set_auto_convert(&cfg, 1);
    if (!config_read_string(&cfg, t.text)) {
        const char *file;
        int line;
        sand_scene_text_where(&t, config_error_line(&cfg), &file, &line);
        rc = sand_scene_error(SAND_EINVAL, "%s:%d: %s", file, line, config_error_text(&cfg));
    }
    for (int k = 0; k < n_sets && !rc; k++) rc = sand_scene_apply_set(&cfg, sets[k]);
    reader r = {source, &t, path ? dir : ".", -1, NULL, NULL};
    if (!rc) rc = scene_from_config(&r, &cfg, s);
    config_destroy(&cfg);
    sand_scene_text_free(&t);
    return rc;
}

int sand_scene_parse(sand_scene *s, const char *text, const char *source, const char *const *sets, int n_sets)
{
    return scene_read(s, source, NULL, text, sets, n_sets);
}

int sand_scene_load(sand_scene *s, const char *path, const char *const *sets, int n_sets)
{
    return scene_read(s, path, path, NULL, sets, n_sets);
}

const sand_scene_builtin *sand_scene_builtin_find(const char *name)
{
    for (const sand_scene_builtin *b = sand_scene_builtins; b->name; b++)
        if (strcmp(b->name, name) == 0) return b;
    return NULL;
}

int sand_scene_open(sand_scene *s, const char *name_or_path, const char *const *sets, int n_sets)
{
    const sand_scene_builtin *b = strchr(name_or_path, '/') ? NULL : sand_scene_builtin_find(name_or_path);
    if (b) {
        char src[96];
        snprintf(src, sizeof src, "builtin:%s", b->name);
        return sand_scene_parse(s, b->text, src, sets, n_sets);
    }
    struct stat st;
    if (stat(name_or_path, &st) != 0 && errno == ENOENT && !strchr(name_or_path, '/') &&
        !strchr(name_or_path, '.'))
        return sand_scene_error(SAND_EINVAL, "%s: no such scene file and no such built-in scene (see 'sand list')",
                           name_or_path);
    return sand_scene_load(s, name_or_path, sets, n_sets);
}
