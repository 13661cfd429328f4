/* scene_internal.h — the one description of every scene field (the table
 * in scene_fields.c) and of every name a scene file uses; shared by the
 * text layer (scene_text.c), the parser (scene.c, scene_set.c), the
 * printer (scene_print.c) and the reference (scene_doc.c). Not installed. */
#ifndef SAND_SCENE_INTERNAL_H
#define SAND_SCENE_INTERNAL_H
#include <stddef.h>
#include <libconfig.h>
#include "internal.h"
#include "sand.h"

/* ------------------------------------------------------------------ */
/* Names: each enum's names, once. value is the enum value or, for the
 * sets of names that become bit masks, the bit.                        */

typedef struct scene_name {
    unsigned value;
    const char *name; /* as written in scene files */
    const char *doc;  /* one line */
} scene_name;

typedef struct scene_names {
    const char *what; /* "geometry kinds": a heading in `sand fields` */
    int n;
    const scene_name *v;          /* the n names; NULL: ... */
    scene_name (*entry)(int k);   /* ... name k comes from the engine's tables */
} scene_names;

SAND_INTERNAL extern const scene_names sand_scene_kinds;       /* sand_geometry_kind */
SAND_INTERNAL extern const scene_names sand_scene_integrators; /* sand_integrator */
SAND_INTERNAL extern const scene_names sand_scene_wall_at;     /* 2 axis + (side > 0) */
SAND_INTERNAL extern const scene_names sand_scene_observers;   /* SAND_OBS_* bits */
SAND_INTERNAL extern const scene_names sand_scene_axes;        /* bits 1, 2, 4: x, y, z */
SAND_INTERNAL extern const scene_names sand_scene_event_kinds; /* bits 1u << SAND_EV_*, the logged kinds */

/* Name k of t (0 <= k < t->n). */
SAND_INTERNAL scene_name sand_scene_name_at(const scene_names *t, int k);
/* The value of that name: 1 and *value, or 0. */
SAND_INTERNAL int sand_scene_name_find(const scene_names *t, const char *name, unsigned *value);
SAND_INTERNAL const char *sand_scene_name_of(const scene_names *t, unsigned value); /* NULL: none */
/* "\"a\", \"b\", \"c\"" into buf. */
SAND_INTERNAL void sand_scene_names_list(const scene_names *t, char *buf, size_t len);

/* ------------------------------------------------------------------ */
/* The fields.                                                         */

typedef enum {
    SF_GROUP,  /* a group { ... } of the rows whose path continues it */
    SF_LIST,   /* a list ( { ... }, ... ) of groups "path[]" */
    SF_DOUBLE, /* a number (double) */
    SF_RADIUS, /* a number, or "flat" (SAND_FLAT) (double) */
    SF_LONG,   /* an integer (long) */
    SF_SEED,   /* an integer >= 0 (uint64_t) */
    SF_BOOL,   /* true or false (int) */
    SF_STRING, /* a string (char[size]) */
    SF_NAME,   /* a string that is a safe file name component (char[size]) */
    SF_PATH,   /* a file name, relative to the scene's directory (char[size]) */
    SF_PRESET, /* a material preset: fills the material (char[size]) */
    SF_ENUM,   /* one of names (an enum) */
    SF_AT,     /* one of sand_scene_wall_at: sand_scene_wall axis and side */
    SF_MASK    /* a list of names, as the bits they stand for (unsigned) */
} scene_type;

enum {
    SF_REQUIRED = 1u << 0,  /* no default: the field must be given */
    SF_ZERO_UNSET = 1u << 1 /* 0 stands for "not given": not printed */
};

/* One scene field. Rows are in file order (a group before its members);
 * the same path may have one row per set of geometry kinds. */
typedef struct scene_field {
    const char *path;   /* dotted: "geometry.r1", "walls[].speed" */
    scene_type type;
    const char *unit;   /* "cm", "cm/s", "delta0"; NULL: none */
    double lo, hi;      /* range (numbers, integers); list: hi = most elements */
    const char *ends;   /* "[]", "(]", "[)", "()": which ends are inclusive */
    const char *range_doc; /* the range when other fields set it (checked in scene.c) */
    double def;         /* default: number, bool, enum value, mask */
    const char *sdef;   /* default of a string */
    const char *derived; /* default computed from other fields (scene.c), as the doc says it */
    unsigned kinds;     /* bits 1u << SAND_GEOM_*: the kinds it is for; 0: all */
    unsigned flags;     /* SF_REQUIRED, SF_ZERO_UNSET */
    size_t off;         /* offsetof(sand_scene, ...); under walls[]: offsetof(sand_scene_wall, ...) */
    size_t off2;        /* SF_LIST: the count; SF_AT: the side; SF_PATH: its line (int) */
    size_t size;        /* strings: the buffer; SF_LIST: one element */
    const char *member; /* the C member, for the reference */
    const scene_names *names; /* SF_ENUM, SF_AT, SF_MASK */
    unsigned channel;   /* SAND_CH_* bit: SF_BOOL, the channel's switch; any row,
                           its doc (and a parameter's unit, range, default)
                           comes from the engine's channel table */
    const char *param;  /* that channel's parameter (sand_channel_param) */
    const char *shorthand; /* SF_GROUP: the member a lone string stands for */
    const char *doc;    /* one line */
} scene_field;

SAND_INTERNAL extern const scene_field sand_scene_fields[];
SAND_INTERNAL extern const int sand_scene_n_fields;

/* Row f completed from the engine's channel table (f->channel, f->param):
 * what every reader of a row's doc, unit, range or default uses. */
SAND_INTERNAL scene_field sand_scene_field_bound(const scene_field *f);
/* The row of path (length len) that applies to geometry kind `kind`
 * (kind < 0: to any kind); NULL if none. */
SAND_INTERNAL const scene_field *sand_scene_field_find(const char *path, size_t len, int kind);
/* Whether row f applies to geometry kind `kind` (kind < 0: any). */
SAND_INTERNAL int sand_scene_field_applies(const scene_field *f, int kind);
/* The parent group's path of f: "geometry" for "geometry.r1", "walls" for
 * "walls[]", "" at the top; its length. */
SAND_INTERNAL size_t sand_scene_field_parent(const char *path, size_t len);
/* The last component: "r1" of "geometry.r1". */
SAND_INTERNAL const char *sand_scene_field_key(const scene_field *f);
/* Whether f is a member of the group at path g (length glen). */
SAND_INTERNAL int sand_scene_field_in(const scene_field *f, const char *g, size_t glen);
/* "kind, n, radius" — the keys of group g for kind (kind < 0: any kind). */
SAND_INTERNAL void sand_scene_field_keys(const char *g, size_t glen, int kind, char *buf, size_t len);
/* "unknown key in SHOWN (known: a, b)" for a key of group g (shown as
 * `shown`); for_other_kind: the key is for other geometry kinds. */
SAND_INTERNAL void sand_scene_unknown_msg(char *buf, size_t len, const char *shown, const char *g, size_t glen, int kind,
                       int for_other_kind);
/* What the field expects: "a number in (0, 10] cm", "true or false". */
SAND_INTERNAL void sand_scene_field_expect(const scene_field *f, char *buf, size_t len);
/* The range as the reference writes it: "(0, 10]", "> 0", "" */
SAND_INTERNAL void sand_scene_field_range(const scene_field *f, char *buf, size_t len);
/* The shortest decimal that reads back as x, with a '.' or an exponent. */
SAND_INTERNAL void sand_scene_fmt_double(char *buf, size_t len, double x);

/* ------------------------------------------------------------------ */
/* Messages: one line, control characters escaped.                     */

SAND_INTERNAL int sand_scene_error(int code, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* ------------------------------------------------------------------ */
/* The text before libconfig reads it (scene_text.c): files read whole
 * (directories and binary files refused), @include expanded in place
 * (the included file named in messages), integers beyond 32 bits given
 * their L suffix (libconfig 1.5 wraps them silently) and those beyond 64
 * bits refused, and the first unknown key reported in one linear pass
 * (libconfig's parser is quadratic in the keys of a group).            */

typedef struct scene_text {
    char *text;       /* the expanded text */
    size_t len;
    struct scene_text_seg {
        int out_line;     /* from this line of text ... */
        int file;         /* ... the lines of files[file] ... */
        int line;         /* ... from this one */
    } *seg;
    int n_seg;
    char **files;     /* [0]: the source itself */
    int n_files;
} scene_text;

/* Read the file at path (text == NULL) or the text of `source`; includes
 * are looked up in include_dir (relative names). set_key: the text is
 * "v = VALUE;" of --set set_key=VALUE (no includes, no key check; messages
 * name set_key and no line). */
SAND_INTERNAL int sand_scene_text_read(scene_text *t, const char *source, const char *path, const char *text,
                    const char *include_dir, const char *set_key);
/* The file and line of line `line` of t->text. */
SAND_INTERNAL void sand_scene_text_where(const scene_text *t, int line, const char **file, int *file_line);
SAND_INTERNAL void sand_scene_text_free(scene_text *t);

/* ------------------------------------------------------------------ */
/* --set KEY=VALUE (scene_set.c): merged into the tree before the table
 * pass reads it; every setting it makes carries `set` as its hook, so
 * that messages name the --set rather than a line. */
SAND_INTERNAL int sand_scene_apply_set(config_t *cfg, const char *set);

#endif
