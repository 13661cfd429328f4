/* scene_fields.c — every scene field, described once: path, type, unit,
 * range, default, the geometry kinds it is for, where it lives in
 * struct sand_scene, and one line of doc. The parser, --set, the printer,
 * the unknown-key check and `sand fields` all read this table; so do
 * the names each enum is written with. */
#include "config.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "sand.h"
#include "scene_internal.h"

/* ------------------------------------------------------------------ */
/* Names.                                                              */

#define NAMES(what, array) {what, (int)(sizeof array / sizeof *array), array, NULL}

static const scene_name kinds[] = {
    {SAND_GEOM_PAIR, "pair", "two grains, or a grain and a fixed wall, approaching (PD08 sect. 2.2)"},
    {SAND_GEOM_CHAIN, "chain", "a straight chain at JKR equilibrium, the first grain pushed in (PD08 sect. 3.2.2)"},
    {SAND_GEOM_PCA, "pca", "ballistic particle-cluster aggregate (PD08 sect. 3.1)"},
    {SAND_GEOM_RBD, "rbd", "random ballistic deposition cake"},
    {SAND_GEOM_CCP, "ccp", "cubic close packed block"},
    {SAND_GEOM_FILE, "file", "grains read from an extended XYZ file"},
};
const scene_names sand_scene_kinds = NAMES("geometry kinds (geometry.kind)", kinds);

static const scene_name integrators[] = {
    {SAND_INT_VERLET, "verlet", "velocity Verlet (kick-drift-kick), second order"},
    {SAND_INT_EULER, "euler", "symplectic Euler (kick then drift), first order"},
};
const scene_names sand_scene_integrators = NAMES("integrators (time.integrator)", integrators);

/* value = 2 axis + (side > 0) */
static const scene_name wall_at[] = {
    {0, "-x", "on the x axis, below the grains"}, {1, "+x", "on the x axis, above the grains"},
    {2, "-y", "on the y axis, below the grains"}, {3, "+y", "on the y axis, above the grains"},
    {4, "-z", "on the z axis, below the grains"}, {5, "+z", "on the z axis, above the grains"},
};
const scene_names sand_scene_wall_at = NAMES("wall positions (walls[].at)", wall_at);

static const scene_name observers[] = {
    {SAND_OBS_ENERGIES, "energies", "kinetic, potential, dissipated per channel [erg]"},
    {SAND_OBS_WALL_FORCE, "wall_force", "force on each wall along its axis [dyn] (needs walls)"},
    {SAND_OBS_CONTACTS, "contacts", "number of contacts"},
    {SAND_OBS_FILLING, "filling_factor", "filling factor of the grains between the walls (needs walls)"},
    {SAND_OBS_RESPONSE, "response", "first-response time of each grain: response.csv, soundspeed.csv"},
    {SAND_OBS_COMPRESSION, "compression", "the compression curve: compression.csv (two walls, PD08; or a shrinking periodic box)"},
    {SAND_OBS_BOX, "box", "the periodic box's lengths, virial pressure and filling factor (needs x, y, z periodic)"},
};
const scene_names sand_scene_observers = NAMES("observers", observers);

static const scene_name axes[] = {
    {1, "x", "the x axis"}, {2, "y", "the y axis"}, {4, "z", "the z axis"},
};
const scene_names sand_scene_axes = NAMES("axes (box.periodic)", axes);

/* The logged event kinds (all but the sample, which is last): their
 * names are the engine's (made, broken, and each channel's events). */
_Static_assert(SAND_EV_SAMPLE == SAND_EV_NKINDS - 1, "the sample kind is last");
static scene_name event_kind(int k)
{
    const char *doc = k == SAND_EV_MADE ? "contact formed (delta >= 0)"
                    : k == SAND_EV_BROKEN ? "contact broke (delta < -delta_c); the energy left in it"
                                          : "a slip or loss of the channel of that name";
    for (int c = 0; c < SAND_NCHANNELS; c++)
        if (sand_channel(c)->event == (sand_event_kind)k) doc = sand_channel(c)->doc;
    return (scene_name){1u << k, sand_event_kind_name((sand_event_kind)k), doc};
}
const scene_names sand_scene_event_kinds = {"event kinds (output.event_kinds)", SAND_EV_SAMPLE, NULL, event_kind};

scene_name sand_scene_name_at(const scene_names *t, int k)
{
    return t->v ? t->v[k] : t->entry(k);
}

int sand_scene_name_find(const scene_names *t, const char *name, unsigned *value)
{
    for (int k = 0; k < t->n; k++) {
        scene_name v = sand_scene_name_at(t, k);
        if (v.name && strcmp(v.name, name) == 0) return *value = v.value, 1;
    }
    return 0;
}

const char *sand_scene_name_of(const scene_names *t, unsigned value)
{
    for (int k = 0; k < t->n; k++)
        if (sand_scene_name_at(t, k).value == value) return sand_scene_name_at(t, k).name;
    return NULL;
}

void sand_scene_names_list(const scene_names *t, char *buf, size_t len)
{
    size_t k = 0;
    buf[0] = '\0';
    for (int q = 0; q < t->n && k < len; q++) {
        int w = snprintf(buf + k, len - k, "%s\"%s\"", q ? ", " : "", sand_scene_name_at(t, q).name);
        if (w < 0) break;
        k += (size_t)w;
    }
}

const char *sand_geometry_kind_name(sand_geometry_kind k)
{
    const char *s = sand_scene_name_of(&sand_scene_kinds, (unsigned)k);
    return s ? s : "?";
}


/* ------------------------------------------------------------------ */
/* The table.                                                          */

/* Where a field lives, checked against its C type: a row whose type does
 * not match the member does not compile. */
#define AT(T, m) .off = _Generic(((sand_scene *)0)->m, T: offsetof(sand_scene, m)), .member = #m
#define AT_STR(m) AT(char *, m), .size = sizeof ((sand_scene *)0)->m
#define AT2(T, m) .off2 = _Generic(((sand_scene *)0)->m, T: offsetof(sand_scene, m))
#define WALL_AT2(T, m) .off2 = _Generic(((sand_scene_wall *)0)->m, T: offsetof(sand_scene_wall, m))
#define WALL_AT(T, m) \
    .off = _Generic(((sand_scene_wall *)0)->m, T: offsetof(sand_scene_wall, m)), .member = "walls[k]." #m
#define KIND(k) (1u << SAND_GEOM_##k)
#define AGGREGATES (KIND(PCA) | KIND(RBD) | KIND(CCP) | KIND(FILE))
#define REQ .flags = SF_REQUIRED

const scene_field sand_scene_fields[] = {
    {.path = "name", .type = SF_NAME, AT_STR(name), .derived = "the file's name up to its first '.'",
     .doc = "scene name; outputs go to ./sand-out/NAME"},
    {.path = "description", .type = SF_STRING, AT_STR(description), .sdef = "",
     .doc = "one line, shown by sand list"},
    {.path = "seed", .type = SF_SEED, AT(uint64_t, seed), .lo = 0, .range_doc = "[0, 2^63 - 1]", .def = 1,
     .doc = "seed of every random choice"},

    {.path = "material", .type = SF_GROUP, .shorthand = "preset",
     .doc = "the grains' material: a preset name, or a group"},
    {.path = "material.preset", .type = SF_PRESET, AT_STR(material_preset), .sdef = "silica",
     .doc = "preset the fields below start from (none: all given)"},
    {.path = "material.name", .type = SF_STRING, AT_STR(mat.name), .derived = "the preset's; else custom",
     .doc = "material name"},
    {.path = "material.E", .type = SF_DOUBLE, AT(double, mat.E), .unit = "dyn/cm^2", .lo = 0, .hi = INFINITY,
     .ends = "()", .derived = "the preset's", .doc = "Young's modulus"},
    {.path = "material.nu", .type = SF_DOUBLE, AT(double, mat.nu), .lo = -1, .hi = 0.5, .ends = "()",
     .derived = "the preset's", .doc = "Poisson's ratio"},
    {.path = "material.gamma", .type = SF_DOUBLE, AT(double, mat.gamma), .unit = "erg/cm^2", .lo = 0,
     .hi = INFINITY, .ends = "()", .derived = "the preset's", .doc = "surface energy"},
    {.path = "material.rho", .type = SF_DOUBLE, AT(double, mat.rho), .unit = "g/cm^3", .lo = 0, .hi = INFINITY,
     .ends = "()", .derived = "the preset's", .doc = "density"},
    {.path = "material.xi_crit", .type = SF_DOUBLE, AT(double, mat.xi_crit), .unit = "cm", .lo = 0,
     .hi = INFINITY, .ends = "()", .derived = "the preset's", .doc = "critical rolling displacement"},
    {.path = "material.yield", .type = SF_DOUBLE, AT(double, mat.yield), .unit = "dyn/cm^2", .lo = 0,
     .hi = INFINITY, .ends = "[)", .derived = "the preset's; else 0", .doc = "yield strength (asperities)"},

    {.path = "geometry", .type = SF_GROUP, REQ, .doc = "the grains the scene starts from"},
    {.path = "geometry.kind", .type = SF_ENUM, AT(sand_geometry_kind, geometry.kind), .names = &sand_scene_kinds, REQ,
     .doc = "what the scene builds"},
    {.path = "geometry.r1", .type = SF_DOUBLE, AT(double, geometry.r1), .unit = "cm", .lo = 0, .hi = 10,
     .ends = "(]", .kinds = KIND(PAIR), REQ, .doc = "radius of grain 1"},
    {.path = "geometry.r2", .type = SF_RADIUS, AT(double, geometry.r2), .unit = "cm", .lo = 0, .hi = 10,
     .ends = "(]", .kinds = KIND(PAIR), REQ, .doc = "radius of grain 2, or \"flat\": a plane"},
    {.path = "geometry.wall", .type = SF_BOOL, AT(int, geometry.r2_wall), .kinds = KIND(PAIR),
     .derived = "false; true when r2 is \"flat\"", .doc = "grain 2 is a fixed wall"},
    {.path = "geometry.speed", .type = SF_DOUBLE, AT(double, geometry.speed), .unit = "cm/s", .lo = 0,
     .hi = 3e6, .kinds = KIND(PAIR), REQ, .doc = "relative approach speed"},
    {.path = "geometry.impact", .type = SF_DOUBLE, AT(double, geometry.impact), .unit = "cm", .lo = 0,
     .hi = INFINITY, .ends = "[)", .range_doc = "[0, r1 + r2)", .kinds = KIND(PAIR), .def = 0,
     .doc = "impact parameter"},
    {.path = "geometry.gap", .type = SF_DOUBLE, AT(double, geometry.gap), .unit = "cm", .lo = -5, .hi = 10,
     .ends = "(]", .range_doc = "(-min(r1, r2)/2, 10], not 0", .kinds = KIND(PAIR), .derived = "1e-3 r1",
     .doc = "initial surface gap (< 0: overlap)"},
    {.path = "geometry.n", .type = SF_LONG, AT(long, geometry.n), .lo = 2, .hi = 1e7, .kinds = KIND(CHAIN), REQ,
     .doc = "grains in the chain"},
    {.path = "geometry.n", .type = SF_LONG, AT(long, geometry.n), .lo = 1, .hi = 1e7,
     .kinds = KIND(PCA) | KIND(RBD), REQ, .doc = "grains grown"},
    {.path = "geometry.nx", .type = SF_LONG, AT(long, geometry.nx), .lo = 1, .hi = 1000, .range_doc = "[1, 1000], 4 nx ny nz <= 1e7",
     .kinds = KIND(CCP), REQ, .doc = "cubic cells of 4 grains along x"},
    {.path = "geometry.ny", .type = SF_LONG, AT(long, geometry.ny), .lo = 1, .hi = 1000, .range_doc = "[1, 1000], 4 nx ny nz <= 1e7",
     .kinds = KIND(CCP), REQ, .doc = "cubic cells along y"},
    {.path = "geometry.nz", .type = SF_LONG, AT(long, geometry.nz), .lo = 1, .hi = 1000, .range_doc = "[1, 1000], 4 nx ny nz <= 1e7",
     .kinds = KIND(CCP), REQ, .doc = "cubic cells along z"},
    {.path = "geometry.path", .type = SF_PATH, AT_STR(geometry.path), AT2(int, geometry.path_line),
     .kinds = KIND(FILE), REQ,
     .doc = "extended XYZ file of the grains (relative to the scene)"},
    {.path = "geometry.radius", .type = SF_DOUBLE, AT(double, geometry.radius), .unit = "cm", .lo = 0, .hi = 10,
     .ends = "(]", .kinds = KIND(CHAIN) | KIND(PCA) | KIND(RBD) | KIND(CCP), REQ, .doc = "grain radius"},
    {.path = "geometry.radius", .type = SF_DOUBLE, AT(double, geometry.radius), .unit = "cm", .lo = 0, .hi = 10,
     .ends = "(]", .kinds = KIND(FILE), .flags = SF_ZERO_UNSET, .def = 0, .sdef = "none",
     .doc = "grain radius where the file has none"},
    {.path = "geometry.displacement", .type = SF_DOUBLE, AT(double, geometry.displacement), .unit = "delta0",
     .lo = -1, .hi = 10, .ends = "(]", .kinds = KIND(CHAIN), .def = 0.5,
     .doc = "first grain pushed in (PD08 sect. 3.2.2: ~0.5)"},
    {.path = "geometry.side", .type = SF_DOUBLE, AT(double, geometry.side), .unit = "cm", .lo = 0, .hi = 10,
     .ends = "(]", .kinds = KIND(RBD), REQ, .doc = "side of the square the drops fall into"},
    {.path = "geometry.substrate", .type = SF_BOOL, AT(int, geometry.substrate), .kinds = KIND(RBD), .def = 0,
     .doc = "a drop that misses sticks to the floor z = 0"},
    {.path = "geometry.rotate", .type = SF_BOOL, AT(int, geometry.rotate), .kinds = KIND(CCP), .def = 0,
     .doc = "turn the block by a random rotation (seed)"},
    {.path = "geometry.cut_diameter", .type = SF_DOUBLE, AT(double, geometry.cut_diameter), .unit = "cm",
     .lo = 0, .hi = 10, .kinds = AGGREGATES, .def = 0,
     .doc = "diameter of the cylinder cut, 0: none (a box periodic along x and y: a slab of cut_height)"},
    {.path = "geometry.cut_height", .type = SF_DOUBLE, AT(double, geometry.cut_height), .unit = "cm", .lo = 0,
     .hi = 10, .kinds = AGGREGATES, .def = 0, .doc = "height of the cylinder (or slab) cut, 0: none"},

    {.path = "walls", .type = SF_LIST, AT(sand_scene_wall *, walls), AT2(int, n_walls),
     .size = sizeof(sand_scene_wall), .lo = 0, .hi = SAND_SCENE_MAX_WALLS,
     .kinds = KIND(CHAIN) | AGGREGATES, .doc = "wall grains or planes, kinematic or driven (a pair has geometry.wall)"},
    {.path = "walls[]", .type = SF_GROUP, .doc = "one wall"},
    {.path = "walls[].radius", .type = SF_RADIUS, WALL_AT(double, radius), .unit = "cm", .lo = 0, .hi = 10,
     .ends = "(]", REQ, .doc = "wall radius, or \"flat\": a plane"},
    {.path = "walls[].at", .type = SF_AT, WALL_AT(int, axis), WALL_AT2(int, side),
     .names = &sand_scene_wall_at, REQ, .doc = "axis, and side of the grains"},
    {.path = "walls[].gap", .type = SF_DOUBLE, WALL_AT(double, gap), .unit = "cm", .lo = -10, .hi = 10, .def = 0,
     .doc = "surface gap to the outermost grain (< 0: an overlap, e.g. the JKR rest overlap)"},
    {.path = "walls[].speed", .type = SF_DOUBLE, WALL_AT(double, speed), .unit = "cm/s", .lo = -3e6, .hi = 3e6,
     .def = 0, .doc = "prescribed speed towards the grains (a driven wall: its initial speed)"},
    {.path = "walls[].mass", .type = SF_DOUBLE, WALL_AT(double, mass), .unit = "g", .lo = 0, .hi = 1e6, .def = 0,
     .doc = "0: kinematic (the speed kept); > 0: driven, integrated with the grains along its axis"},
    {.path = "walls[].force", .type = SF_DOUBLE, WALL_AT(double, force), .unit = "dyn", .lo = -1e6, .hi = 1e6,
     .def = 0, .doc = "a driven wall: constant applied force towards the grains (needs mass > 0)"},

    /* A periodic box (sand_sim_set_periodic): pairs and contacts take the
     * minimum image on its axes, grains leaving one side re-enter on the
     * other. 10 cm: the grains' own bound. */
    {.path = "box", .type = SF_GROUP, .doc = "a periodic box: the axes that repeat, their lengths and lower corner"},
    {.path = "box.periodic", .type = SF_MASK, AT(unsigned, box.periodic), .names = &sand_scene_axes, .def = 0,
     .doc = "the periodic axes (none: no box); walls only along the others, planes only"},
    {.path = "box.length_x", .type = SF_DOUBLE, AT(double, box.length[0]), .unit = "cm", .lo = 0, .hi = 10,
     .ends = "(]", .flags = SF_ZERO_UNSET, .def = 0, .sdef = "none",
     .doc = "the box's length along x (needed when x is periodic; at least 2 (2 r_max + skin))"},
    {.path = "box.length_y", .type = SF_DOUBLE, AT(double, box.length[1]), .unit = "cm", .lo = 0, .hi = 10,
     .ends = "(]", .flags = SF_ZERO_UNSET, .def = 0, .sdef = "none",
     .doc = "the box's length along y (needed when y is periodic; at least 2 (2 r_max + skin))"},
    {.path = "box.length_z", .type = SF_DOUBLE, AT(double, box.length[2]), .unit = "cm", .lo = 0, .hi = 10,
     .ends = "(]", .flags = SF_ZERO_UNSET, .def = 0, .sdef = "none",
     .doc = "the box's length along z (needed when z is periodic; at least 2 (2 r_max + skin))"},
    {.path = "box.origin_x", .type = SF_DOUBLE, AT(double, box.origin[0]), .unit = "cm", .lo = -10, .hi = 10,
     .flags = SF_ZERO_UNSET, .def = 0, .doc = "the box's lower end along x (x periodic): every grain starts in [origin, origin + length)"},
    {.path = "box.origin_y", .type = SF_DOUBLE, AT(double, box.origin[1]), .unit = "cm", .lo = -10, .hi = 10,
     .flags = SF_ZERO_UNSET, .def = 0, .doc = "the box's lower end along y (y periodic): every grain starts in [origin, origin + length)"},
    {.path = "box.origin_z", .type = SF_DOUBLE, AT(double, box.origin[2]), .unit = "cm", .lo = -10, .hi = 10,
     .flags = SF_ZERO_UNSET, .def = 0, .doc = "the box's lower end along z (z periodic): every grain starts in [origin, origin + length)"},
    /* 1e9 1/s: a strain of 1e-3 in a microsecond, far beyond quasi-static
     * for micron grains (contact periods of ns), the bound of a typo */
    {.path = "box.strain_rate", .type = SF_DOUBLE, AT(double, box.strain_rate), .unit = "1/s", .lo = 0, .hi = 1e9,
     .def = 0, .doc = "the box shrinks as L0 exp(-rate t) on its periodic axes, grains remapped affinely (0: fixed)"},
    {.path = "box.fit", .type = SF_BOOL, AT(int, box.fit), .def = 0,
     .doc = "the lengths and origin from the grains: on the periodic axes a cube of side the largest span of "
            "the centres + 4 r_max, centred on them (no length or origin given)"},

    /* The channels: the engine's table (sand_channel) gives each switch,
     * group and parameter its doc, and each parameter its unit, range and
     * default; a row here says where it lives in the scene. */
    {.path = "channels", .type = SF_GROUP, .doc = "the contact interactions"},
    {.path = "channels.normal", .type = SF_BOOL, AT(int, channels.normal), .def = 1, .channel = SAND_CH_NORMAL},
    {.path = "channels.roll", .type = SF_BOOL, AT(int, channels.roll), .def = 1, .channel = SAND_CH_ROLL},
    {.path = "channels.slide", .type = SF_BOOL, AT(int, channels.slide), .def = 1, .channel = SAND_CH_SLIDE},
    {.path = "channels.twist", .type = SF_BOOL, AT(int, channels.twist), .def = 1, .channel = SAND_CH_TWIST},
    {.path = "channels.asperity", .type = SF_GROUP, .channel = SAND_CH_ASPERITY},
    {.path = "channels.asperity.on", .type = SF_BOOL, AT(int, channels.asperity), .channel = SAND_CH_ASPERITY,
     .derived = "true when channels.asperity is given", .doc = "the channel on"},
    {.path = "channels.asperity.h", .type = SF_DOUBLE, AT(double, channels.h_asp), .channel = SAND_CH_ASPERITY,
     .param = "h"},
    {.path = "channels.asperity.yield", .type = SF_DOUBLE, AT(double, channels.yield), .channel = SAND_CH_ASPERITY,
     .param = "yield", .derived = "material.yield"},
    {.path = "channels.damping", .type = SF_GROUP, .channel = SAND_CH_DAMPING},
    {.path = "channels.damping.on", .type = SF_BOOL, AT(int, channels.damping), .def = 1,
     .channel = SAND_CH_DAMPING, .doc = "the channel on"},
    {.path = "channels.damping.removed", .type = SF_DOUBLE, AT(double, channels.damp_removed),
     .channel = SAND_CH_DAMPING, .param = "removed"},
    {.path = "channels.damping.periods", .type = SF_DOUBLE, AT(double, channels.damp_periods),
     .channel = SAND_CH_DAMPING, .param = "periods"},
    {.path = "channels.damping.c", .type = SF_DOUBLE, AT(double, channels.damp_c), .channel = SAND_CH_DAMPING,
     .param = "c"},

    {.path = "time", .type = SF_GROUP, REQ, .doc = "time step and duration"},
    {.path = "time.steps_per_period", .type = SF_DOUBLE, AT(double, time.steps_per_period), .lo = 4, .hi = 1e9,
     .def = SAND_STEPS_PER_PERIOD_DEFAULT, .doc = "period of the fastest enabled mode / dt"},
    {.path = "time.dt", .type = SF_DOUBLE, AT(double, time.dt), .unit = "s", .lo = 0, .hi = 1, .def = 0,
     .doc = "time step; > 0 overrides steps_per_period"},
    {.path = "time.duration", .type = SF_DOUBLE, AT(double, time.duration), .unit = "s", .lo = 0, .hi = 1e6,
     .ends = "(]", REQ, .doc = "simulated time"},
    {.path = "time.integrator", .type = SF_ENUM, AT(sand_integrator, time.integrator), .names = &sand_scene_integrators,
     .def = SAND_INT_VERLET, .doc = "the integrator"},
    {.path = "time.allow_coarse", .type = SF_BOOL, AT(int, time.allow_coarse), .def = 0,
     .doc = "accept a step below the integrator's floor"},
    /* 1e9 steps: minutes for a pair, days for a 1000-grain cake; a dt or
     * duration mistyped by decades asks for far more. */
    {.path = "time.max_steps", .type = SF_DOUBLE, AT(double, time.max_steps), .lo = 1, .hi = 1e300, .def = 1e9,
     .doc = "a run of more steps (duration / dt) is refused: raise it to run one"},
    /* The results are bit for bit the same for any count (sim_internal.h). */
    {.path = "time.threads", .type = SF_LONG, AT(long, time.threads), .lo = 0, .hi = 1024,
     .flags = SF_ZERO_UNSET, .def = 0, .sdef = "OMP_NUM_THREADS",
     .doc = "threads of the force and integration loops, 0: OMP_NUM_THREADS, else 1 (results are the same for any count)"},

    {.path = "observers", .type = SF_MASK, AT(unsigned, observers), .names = &sand_scene_observers,
     .def = SAND_OBS_ENERGIES, .doc = "what series.csv records besides the time"},

    {.path = "output", .type = SF_GROUP, .doc = "what is written"},
    {.path = "output.csv_interval", .type = SF_DOUBLE, AT(double, output.csv_interval), .unit = "s", .lo = 0,
     .hi = INFINITY, .ends = "[)", .derived = "duration / 1000", .doc = "between series rows, 0: every step"},
    {.path = "output.xyz_interval", .type = SF_DOUBLE, AT(double, output.xyz_interval), .unit = "s", .lo = 0,
     .hi = INFINITY, .ends = "[)", .def = 0, .doc = "between XYZ frames, 0: none"},
    {.path = "output.vtp", .type = SF_BOOL, AT(int, output.vtp), .def = 0,
     .doc = "ParaView frames too, at output.xyz_interval: frames-NNNNNN.vtp (grains; contacts as lines with "
            "their normal force) and frames.pvd (their times)"},
    {.path = "output.events", .type = SF_BOOL, AT(int, output.events), .def = 1, .doc = "write events.csv"},
    {.path = "output.event_kinds", .type = SF_MASK, AT(unsigned, output.event_kinds), .names = &sand_scene_event_kinds,
     .def = SAND_EV_MASK_ALL & ~(1u << SAND_EV_SAMPLE), .doc = "the kinds events.csv logs"},
    /* Observer "response": 0.05 delta0 is 10 % of the chain's 0.5 delta0
     * launch (PD08 sect. 3.2.2); the 5 nearest grains are the launch. */
    {.path = "output.response_threshold", .type = SF_DOUBLE, AT(double, output.response_threshold),
     .unit = "delta0", .lo = 0, .hi = 1e3, .ends = "(]", .def = 0.05,
     .doc = "response: a grain responds when its displacement first exceeds this"},
    {.path = "output.response_skip", .type = SF_LONG, AT(long, output.response_skip), .lo = 0, .hi = 1e7,
     .def = 5, .doc = "response: nearest grains left out of the speed's slope"},
    {.path = "output.response_far", .type = SF_DOUBLE, AT(double, output.response_far), .lo = 0, .hi = 1,
     .ends = "(]", .def = 0.2, .doc = "response: the far end, this fraction of the grains"},
    /* Observer "compression": PD08 sect. 3.1.2 */
    {.path = "output.compression_window", .type = SF_LONG, AT(long, output.compression_window), .lo = 1,
     .hi = 1e6, .def = 10, .doc = "compression: steps per window; P is the highest force in each (PD08: 10)"},
    {.path = "output.compression_radius", .type = SF_DOUBLE, AT(double, output.compression_radius), .unit = "cm",
     .lo = 0, .hi = 10, .ends = "(]", .def = 6e-4,
     .doc = "compression: radius of the filling factor's inner cylinder (PD08: 6 um)"},
    {.path = "output.compression_start", .type = SF_LONG, AT(long, output.compression_start), .lo = 0, .hi = 1e6,
     .def = 5, .doc = "compression: the curve starts when the moving wall has this many contacts (PD08: 5)"},
    {.path = "output.compression_stop", .type = SF_DOUBLE, AT(double, output.compression_stop), .unit = "Pa",
     .lo = 0, .hi = 1e12, .ends = "[]", .def = 1e5,
     .doc = "compression: stop once the curve's pressure reaches this (0: never)"},
    /* 0.01: 200 rows from phi 0.05 to 0.4, each averaging ~3,700 steps
     * at 1e4 1/s (box-compress) */
    {.path = "output.compression_dlnphi", .type = SF_DOUBLE, AT(double, output.compression_dlnphi), .lo = 0,
     .hi = 1, .ends = "(]", .def = 0.01,
     .doc = "compression in a shrinking box: a row (the means of P and phi) each time ln(phi) grows by this"},
    /* Checkpoints (sand run --resume DIR): either interval, or both. */
    {.path = "output.checkpoint_interval", .type = SF_DOUBLE, AT(double, output.checkpoint_interval), .unit = "s",
     .lo = 0, .hi = INFINITY, .ends = "[)", .def = 0,
     .doc = "simulated time between checkpoints of the run, 0: none"},
    {.path = "output.checkpoint_wall", .type = SF_DOUBLE, AT(double, output.checkpoint_wall), .unit = "s", .lo = 0,
     .hi = INFINITY, .ends = "[)", .def = 0, .doc = "wall-clock time between checkpoints of the run, 0: none"},
};
const int sand_scene_n_fields = (int)(sizeof sand_scene_fields / sizeof *sand_scene_fields);

/* ------------------------------------------------------------------ */
/* Looking rows up.                                                    */

int sand_scene_field_applies(const scene_field *f, int kind)
{
    return kind < 0 || f->kinds == 0 || (f->kinds & (1u << kind));
}

const scene_field *sand_scene_field_find(const char *path, size_t len, int kind)
{
    for (int k = 0; k < sand_scene_n_fields; k++) {
        const scene_field *f = &sand_scene_fields[k];
        if (strlen(f->path) == len && memcmp(f->path, path, len) == 0 && sand_scene_field_applies(f, kind))
            return f;
    }
    return NULL;
}

size_t sand_scene_field_parent(const char *path, size_t len)
{
    if (len >= 2 && path[len - 1] == ']' && path[len - 2] == '[') return len - 2;
    size_t k = len;
    while (k > 0 && path[k - 1] != '.') k--;
    return k ? k - 1 : 0;
}

const char *sand_scene_field_key(const scene_field *f)
{
    const char *dot = strrchr(f->path, '.');
    return dot ? dot + 1 : f->path;
}

int sand_scene_field_in(const scene_field *f, const char *g, size_t glen)
{
    size_t len = strlen(f->path);
    return sand_scene_field_parent(f->path, len) == glen && memcmp(f->path, g, glen) == 0 &&
           !(len >= 2 && f->path[len - 1] == ']'); /* walls[] is walls' element, not a key */
}

void sand_scene_field_keys(const char *g, size_t glen, int kind, char *buf, size_t len)
{
    size_t k = 0;
    buf[0] = '\0';
    for (int q = 0; q < sand_scene_n_fields && k < len; q++) {
        const scene_field *f = &sand_scene_fields[q];
        if (!sand_scene_field_in(f, g, glen) || !sand_scene_field_applies(f, kind)) continue;
        const char *key = sand_scene_field_key(f);
        /* one row per set of kinds: name each key once */
        int dup = 0;
        for (int p = 0; p < q && !dup; p++)
            dup = sand_scene_field_in(&sand_scene_fields[p], g, glen) && sand_scene_field_applies(&sand_scene_fields[p], kind) &&
                  strcmp(sand_scene_field_key(&sand_scene_fields[p]), key) == 0;
        if (dup) continue;
        int w = snprintf(buf + k, len - k, "%s%s", k ? ", " : "", key);
        if (w < 0) break;
        k += (size_t)w;
    }
}

/* ------------------------------------------------------------------ */
/* What a field expects, in words.                                     */

void sand_scene_fmt_double(char *buf, size_t len, double x)
{
    for (int prec = 1; prec <= 17; prec++) {
        int w = snprintf(buf, len, "%.*g", prec, x);
        if (w < 0 || strtod(buf, NULL) == x) break;
    }
    char *e = strchr(buf, 'e');
    if (e && fabs(x) >= 1e-2 && fabs(x) < 1e7) {
        /* 10.0 rather than 1e+01 */
        char f[64];
        for (int d = 0; d <= 17; d++) {
            snprintf(f, sizeof f, "%.*f", d, x);
            if (strtod(f, NULL) == x) {
                snprintf(buf, len, "%s", f);
                break;
            }
        }
        e = strchr(buf, 'e');
    }
    if (e) {
        /* 2e-7 rather than 2e-07 */
        char *p = e + 1, *q = e + 1;
        if (*p == '+') p++;
        else if (*p == '-') *q++ = *p++;
        while (*p == '0' && p[1]) p++;
        memmove(q, p, strlen(p) + 1);
    }
    if (!strpbrk(buf, ".eEn")) strncat(buf, ".0", len - strlen(buf) - 1);
}

/* A bound as written in ranges: the shortest %g that reads back (1e7,
 * 0.5, 1000, 1e-3). */
static void fmt_bound(char *buf, size_t len, double x)
{
    if (x == floor(x) && fabs(x) < 1e5) {
        snprintf(buf, len, "%.0f", x);
        return;
    }
    for (int prec = 1; prec <= 17; prec++) {
        /* 1e-3 rather than 0.001 */
        snprintf(buf, len, fabs(x) < 1e-2 ? "%.*e" : "%.*g", fabs(x) < 1e-2 ? prec - 1 : prec, x);
        if (strtod(buf, NULL) == x) break;
    }
    char *e = strchr(buf, 'e');
    if (e) {
        char *p = e + 1, *q = e + 1;
        if (*p == '+') p++;
        else if (*p == '-') *q++ = *p++;
        while (*p == '0' && p[1]) p++;
        memmove(q, p, strlen(p) + 1);
    }
}

void sand_scene_field_range(const scene_field *row, char *buf, size_t len)
{
    scene_field bound = sand_scene_field_bound(row), *f = &bound;
    buf[0] = '\0';
    if (f->range_doc) {
        snprintf(buf, len, "%s", f->range_doc);
        return;
    }
    if (f->type != SF_DOUBLE && f->type != SF_RADIUS && f->type != SF_LONG) return;
    const char *ends = f->ends ? f->ends : "[]";
    char lo[32], hi[32];
    fmt_bound(lo, sizeof lo, f->lo);
    fmt_bound(hi, sizeof hi, f->hi);
    if (isinf(f->hi)) snprintf(buf, len, "%s %s", ends[0] == '[' ? ">=" : ">", lo);
    else snprintf(buf, len, "%c%s, %s%c", ends[0], lo, hi, ends[1]);
}

void sand_scene_field_expect(const scene_field *row, char *buf, size_t len)
{
    scene_field bound = sand_scene_field_bound(row), *f = &bound;
    char range[96], names[256];
    sand_scene_field_range(f, range, sizeof range);
    const char *unit = f->unit ? f->unit : "";
    const char *sp = f->unit ? " " : "";
    const char *in = range[0] == '>' || range[0] == '<' ? "" : "in ";
    switch (f->type) {
    case SF_GROUP: snprintf(buf, len, "a group { ... }"); break;
    case SF_LIST: snprintf(buf, len, "a list ( { ... }, ... ) of at most %.0f", f->hi); break;
    case SF_DOUBLE: snprintf(buf, len, "a number %s%s%s%s", in, range, sp, unit); break;
    case SF_RADIUS: snprintf(buf, len, "a number %s%s%s%s or \"flat\"", in, range, sp, unit); break;
    case SF_LONG: snprintf(buf, len, "an integer %s%s", in, range); break;
    case SF_SEED: snprintf(buf, len, "an integer in %s", range); break;
    case SF_BOOL: snprintf(buf, len, "true or false"); break;
    case SF_STRING: snprintf(buf, len, "a string in double quotes"); break;
    case SF_NAME: snprintf(buf, len, "a name (a file name: no '/', no leading '.' or '-')"); break;
    case SF_PATH: snprintf(buf, len, "a file name in double quotes"); break;
    case SF_PRESET: {
        size_t k = 0;
        names[0] = '\0';
        for (const char *const *p = sand_material_presets; *p && k < sizeof names; p++)
            k += (size_t)snprintf(names + k, sizeof names - k, "%s\"%s\"", k ? ", " : "", *p);
        snprintf(buf, len, "one of %s", names);
        break;
    }
    case SF_ENUM:
    case SF_AT:
        sand_scene_names_list(f->names, names, sizeof names);
        snprintf(buf, len, "one of %s", names);
        break;
    case SF_MASK:
        sand_scene_names_list(f->names, names, sizeof names);
        snprintf(buf, len, "an array [ ... ] of %s", names);
        break;
    }
}

unsigned sand_scene_channels(const sand_scene *s)
{
    unsigned ch = 0;
    for (int k = 0; k < sand_scene_n_fields; k++) {
        const scene_field *f = &sand_scene_fields[k];
        if (f->type == SF_BOOL && f->channel && *(const int *)((const char *)s + f->off)) ch |= f->channel;
    }
    return ch;
}

int sand_scene_channel_params(const sand_scene *s, sand_sim *sim)
{
    unsigned on = sand_scene_channels(s);
    for (int k = 0; k < sand_scene_n_fields; k++) {
        const scene_field *f = &sand_scene_fields[k];
        if (!f->param || f->type != SF_DOUBLE || !(on & f->channel)) continue;
        int rc = sand_sim_set_channel_param(sim, __builtin_ctz(f->channel), f->param,
                                            *(const double *)((const char *)s + f->off));
        if (rc) return rc;
    }
    return SAND_OK;
}

/* ------------------------------------------------------------------ */
/* A channel's rows, completed from the engine's channel table.        */

scene_field sand_scene_field_bound(const scene_field *f)
{
    scene_field b = *f;
    const sand_channel_info *c = NULL;
    for (int k = 0; f->channel && k < SAND_NCHANNELS; k++)
        if (sand_channel(k)->bit == f->channel) c = sand_channel(k);
    if (!c) return b;
    if (!b.doc) b.doc = c->doc;
    for (int q = 0; f->param && q < c->nparams; q++) {
        const sand_channel_param *p = &c->params[q];
        if (strcmp(p->name, f->param) != 0) continue;
        static const char *const ends[2][2] = {{"()", "(]"}, {"[)", "[]"}};
        b.unit = p->unit && p->unit[0] ? p->unit : NULL;
        b.lo = p->min;
        b.hi = p->max;
        b.ends = ends[p->min_incl != 0][p->max_incl != 0];
        if (!isnan(p->def)) b.def = p->def; /* NAN: from another field (derived) */
        b.doc = p->doc;
    }
    return b;
}

void sand_scene_unknown_msg(char *buf, size_t len, const char *shown, const char *g, size_t glen, int kind,
                            int for_other_kind)
{
    char keys[600];
    sand_scene_field_keys(g, glen, kind, keys, sizeof keys);
    if (for_other_kind)
        snprintf(buf, len, "unknown key for geometry kind \"%s\" (known: %s)", sand_geometry_kind_name(kind), keys);
    else if (glen)
        snprintf(buf, len, "unknown key in %s (known: %s)", shown, keys);
    else
        snprintf(buf, len, "unknown key (known: %s)", keys);
}
