# libsand, shared and static (libtool); sand.pc says how to build against it.
lib_LTLIBRARIES += src/libsand.la
pkgconfig_DATA += src/sand.pc
EXTRA_DIST += src/sand.pc.in
include_HEADERS += src/sand.h

# Foundation: materials, the JKR law, asperities.
SAND_FOUNDATION_SRC = src/error.c src/cancel.c src/cancel.h src/checkpoint.c src/checkpoint.h src/material.c src/jkr.c src/plastic.c
# Utilities: no knowledge of sand.
SAND_UTIL_SRC = src/util_grow.c src/util_grow.h src/util_vec3.h src/internal.h
# Simulation engine (its layers: sim_internal.h).
SAND_SIM_SRC = src/sim_state.c src/sim.c src/sim_run.c src/sim_energy.c src/sim_integrate.c \
	src/sim_cells.c src/sim_contact.c src/sim_impact.c src/sim_events.c \
	src/sim_channels.c src/sim_normal.c src/sim_damping.c src/sim_asperity.c \
	src/sim_springs.c
noinst_HEADERS += src/sim_internal.h src/sim_channel.h
# Observers: measurements attached to a simulation.
SAND_OBS_SRC = src/obs_response.c src/obs_compress.c src/obs_box.c src/hull2d.c src/hull2d.h
# Scene builders.
SAND_BUILD_SRC = src/build.c src/build_rng.c src/build_pca.c src/build_rbd.c \
	src/build_cylinder.c src/build_internal.h
# Scenes: the field table, the text layer, parse, --set, print, the
# reference; runs and outputs.
SAND_SCENE_SRC = src/scene_fields.c src/scene_text.c src/scene.c src/scene_set.c \
	src/scene_print.c src/scene_doc.c src/scene_internal.h src/scene_run.c \
	src/output.c src/output_internal.h src/outset.c src/xyz.c src/vtp.c

src_libsand_la_SOURCES = $(SAND_UTIL_SRC) $(SAND_FOUNDATION_SRC) $(SAND_SIM_SRC) $(SAND_OBS_SRC) \
	$(SAND_BUILD_SRC) $(SAND_SCENE_SRC)
nodist_src_libsand_la_SOURCES = src/scene_builtins.c
src_libsand_la_LIBADD = $(LIBCONFIG_LIBS) $(GSL_LIBS) -lm
src_libsand_la_LDFLAGS = -version-info $(SAND_LT_VERSION) -no-undefined

# The built-in scenes are the scene files, compiled in: scenes/NAME.cfg
# is the built-in NAME (in this order in `sand list`).
SAND_SCENE_FILES = scenes/pair-flat.cfg scenes/pair-equal.cfg scenes/vibration.cfg \
	scenes/chain50.cfg scenes/ice-chain100.cfg scenes/cake-compress.cfg \
	scenes/cake-compress-plane.cfg scenes/cake-compress-rbd.cfg scenes/cake-compress-periodic.cfg \
	scenes/sound-rbd-weak.cfg scenes/sound-rbd-strong.cfg \
	scenes/sound-ccp.cfg scenes/sound-ccp-wallgrain.cfg scenes/box-compress.cfg
EXTRA_DIST += $(SAND_SCENE_FILES) src/scene_builtin.awk
CLEANFILES += src/scene_builtins.c
src/scene_builtins.c: $(SAND_SCENE_FILES) src/scene_builtin.awk
	$(AM_V_GEN)$(MKDIR_P) src && files= && \
	for f in $(SAND_SCENE_FILES); do files="$$files $(srcdir)/$$f"; done && \
	LC_ALL=C $(AWK) -f $(srcdir)/src/scene_builtin.awk $$files >$@-t && mv -f $@-t $@

# The sand command (main.c) is added by the scenes part.
bin_PROGRAMS += src/sand
src_sand_SOURCES = src/main.c
src_sand_LDADD = src/libsand.la
# The reference of scene fields: `sand fields` writes it (test-cli.sh
# checks it is current).
EXTRA_DIST += doc/scene-fields.md

# The contact law alone, for other engines (issue 16: lammps/): the
# engine's contact life on one pair at a time.
src_libsand_la_SOURCES += src/contact_api.c
src_libsand_la_SOURCES += src/export_lammps.c
