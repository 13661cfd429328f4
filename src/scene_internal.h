/* scene_internal.h — the names scene files use, shared by the parser
 * (scene.c) and the printer (scene_print.c). Not installed. */
#ifndef SAND_SCENE_INTERNAL_H
#define SAND_SCENE_INTERNAL_H

/* NULL-terminated, indexed by the enum values. */
extern const char *const sand_scene_kind_names[];       /* sand_geometry_kind */
extern const char *const sand_scene_integrator_names[]; /* sand_integrator */
extern const char *const sand_scene_wall_at_names[];    /* 2 axis + (side > 0) */
extern const char *const sand_scene_observer_names[];   /* bit k of SAND_OBS_* */
extern const char *const sand_scene_event_names[];      /* sand_event_kind */

#endif
