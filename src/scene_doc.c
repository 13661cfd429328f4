/* scene_doc.c — the reference of scene fields (`sand fields`, and
 * doc/scene-fields.md, which a test keeps equal to it), written from the
 * field table and the name tables: Markdown. */
#include "config.h"
#include <inttypes.h>
#include <stdio.h>
#include <string.h>
#include "sand.h"
#include "scene_internal.h"

/* A table cell: '|' would end it. */
static void cell(FILE *fp, const char *s)
{
    fputs("| ", fp);
    for (; *s; s++) {
        if (*s == '|') fputc('\\', fp);
        fputc(*s, fp);
    }
    fputc(' ', fp);
}

static const char *type_name(const scene_field *f)
{
    switch (f->type) {
    case SF_GROUP: return f->shorthand ? "group, or a preset name" : "group";
    case SF_LIST: return "list of groups";
    case SF_DOUBLE: return "number";
    case SF_RADIUS: return "number or \"flat\"";
    case SF_LONG:
    case SF_SEED: return "integer";
    case SF_BOOL: return "true or false";
    case SF_STRING: return "string";
    case SF_NAME: return "string: a file name";
    case SF_PATH: return "string: a path";
    case SF_PRESET:
    case SF_ENUM:
    case SF_AT: return "one name";
    case SF_MASK: return "array of names";
    }
    return "?";
}

static void names_of(const scene_field *f, char *buf, size_t len)
{
    size_t k = 0;
    buf[0] = '\0';
    if (f->type == SF_PRESET) {
        for (const char *const *p = sand_material_presets; *p && k < len; p++)
            k += (size_t)snprintf(buf + k, len - k, "%s%s", k ? ", " : "", *p);
        return;
    }
    for (int q = 0; q < f->names->n && k < len; q++)
        k += (size_t)snprintf(buf + k, len - k, "%s%s", q ? ", " : "", sand_scene_name_at(f->names, q).name);
}

static void default_of(const scene_field *f, char *buf, size_t len)
{
    buf[0] = '\0';
    if (f->flags & SF_REQUIRED) {
        snprintf(buf, len, "required");
        return;
    }
    if (f->derived) {
        snprintf(buf, len, "%s", f->derived);
        return;
    }
    switch (f->type) {
    case SF_GROUP: break;
    case SF_LIST: snprintf(buf, len, "none"); break;
    case SF_DOUBLE:
    case SF_RADIUS:
        if ((f->flags & SF_ZERO_UNSET) && f->sdef) snprintf(buf, len, "%s", f->sdef);
        else sand_scene_fmt_double(buf, len, f->def);
        break;
    case SF_LONG: snprintf(buf, len, "%ld", (long)f->def); break;
    case SF_SEED: snprintf(buf, len, "%" PRIu64, (uint64_t)f->def); break;
    case SF_BOOL: snprintf(buf, len, "%s", f->def ? "true" : "false"); break;
    case SF_STRING:
    case SF_NAME:
    case SF_PATH: snprintf(buf, len, "\"%s\"", f->sdef ? f->sdef : ""); break;
    case SF_PRESET: snprintf(buf, len, "\"%s\"", f->sdef); break;
    case SF_ENUM:
    case SF_AT: snprintf(buf, len, "\"%s\"", sand_scene_name_of(f->names, (unsigned)f->def)); break;
    case SF_MASK: {
        size_t k = (size_t)snprintf(buf, len, "[");
        for (int q = 0; q < f->names->n && k < len; q++)
            if ((unsigned)f->def & sand_scene_name_at(f->names, q).value)
                k += (size_t)snprintf(buf + k, len - k, "%s\"%s\"", k > 1 ? ", " : " ", sand_scene_name_at(f->names, q).name);
        if (k < len) snprintf(buf + k, len - k, " ]");
        break;
    }
    }
}

static void kinds_of(const scene_field *f, char *buf, size_t len)
{
    size_t k = 0;
    buf[0] = '\0';
    for (int q = 0; f->kinds && q < sand_scene_kinds.n && k < len; q++)
        if (f->kinds & (1u << sand_scene_name_at(&sand_scene_kinds, q).value))
            k += (size_t)snprintf(buf + k, len - k, "%s%s", k ? ", " : "", sand_scene_name_at(&sand_scene_kinds, q).name);
}

static void names_table(FILE *fp, const scene_names *t)
{
    fprintf(fp, "\n### %s\n\n| name | meaning |\n|---|---|\n", t->what);
    for (int q = 0; q < t->n; q++) {
        char name[64];
        snprintf(name, sizeof name, "`%s`", sand_scene_name_at(t, q).name);
        cell(fp, name);
        cell(fp, sand_scene_name_at(t, q).doc);
        fputs("|\n", fp);
    }
}

int sand_scene_fields_print(FILE *fp)
{
    fputs("# Scene fields\n\n"
          "<!-- Written by `sand fields` from the field table (src/scene_fields.c);\n"
          "     tests/test-cli.sh checks that this file is its output. -->\n\n"
          "A scene file is libconfig text: `key = value;`, groups `{ ... }`, lists\n"
          "`( ... )`, arrays `[ ... ]`, comments after `#`, `@include \"file\"`.\n"
          "Units are cgs (cm, g, s, dyn, erg). A field not written takes its\n"
          "default; `sand show SCENE` prints every field of the resolved scene.\n"
          "`sand run SCENE --set FIELD=VALUE` sets one field, FIELD as below\n"
          "(`walls[1].speed` for the second wall). A range `(0, 10]` excludes 0\n"
          "and includes 10. *kinds*: the geometry kinds a field is for (empty:\n"
          "all). *C member*: where it lives in `struct sand_scene` (sand.h).\n\n"
          "| field | type | unit | range | default | kinds | C member | meaning |\n"
          "|---|---|---|---|---|---|---|---|\n",
          fp);
    for (int k = 0; k < sand_scene_n_fields; k++) {
        scene_field bound = sand_scene_field_bound(&sand_scene_fields[k]);
        const scene_field *f = &bound;
        char path[128], range[512], def[256], kinds[128], member[128];
        snprintf(path, sizeof path, "`%s`", f->path);
        if (f->type == SF_PRESET || f->type == SF_ENUM || f->type == SF_AT || f->type == SF_MASK)
            names_of(f, range, sizeof range);
        else if (f->type == SF_LIST)
            snprintf(range, sizeof range, "at most %.0f", f->hi);
        else
            sand_scene_field_range(f, range, sizeof range);
        default_of(f, def, sizeof def);
        kinds_of(f, kinds, sizeof kinds);
        member[0] = '\0';
        if (f->member && f->type == SF_AT) snprintf(member, sizeof member, "`walls[k].axis`, `.side`");
        else if (f->member && f->type == SF_LIST) snprintf(member, sizeof member, "`%s`, `n_walls`", f->member);
        else if (f->member) snprintf(member, sizeof member, "`%s`", f->member);
        cell(fp, path);
        cell(fp, type_name(f));
        cell(fp, f->unit ? f->unit : "");
        cell(fp, range);
        cell(fp, def);
        cell(fp, kinds);
        cell(fp, member);
        cell(fp, f->doc);
        fputs("|\n", fp);
    }
    fputs("\n## Names\n", fp);
    names_table(fp, &sand_scene_kinds);
    names_table(fp, &sand_scene_wall_at);
    names_table(fp, &sand_scene_integrators);
    names_table(fp, &sand_scene_observers);
    names_table(fp, &sand_scene_axes);
    names_table(fp, &sand_scene_event_kinds);
    fputs("\n### material presets (material.preset)\n\n"
          "| name | E [dyn/cm^2] | nu | gamma [erg/cm^2] | rho [g/cm^3] | xi_crit [cm] | yield [dyn/cm^2] |\n"
          "|---|---|---|---|---|---|---|\n",
          fp);
    for (const char *const *p = sand_material_presets; *p; p++) {
        sand_material m;
        char v[6][64];
        sand_material_preset(*p, &m);
        double x[6] = {m.E, m.nu, m.gamma, m.rho, m.xi_crit, m.yield};
        for (int q = 0; q < 6; q++) sand_scene_fmt_double(v[q], sizeof v[q], x[q]);
        fprintf(fp, "| `%s` | %s | %s | %s | %s | %s | %s |\n", *p, v[0], v[1], v[2], v[3], v[4], v[5]);
    }
    return ferror(fp) ? sand_error(SAND_EIO, "write failed") : SAND_OK;
}
