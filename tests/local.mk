# TAP unit tests: one test-*.c per src/ module.
noinst_HEADERS += tests/tap.h tests/turn.h tests/must.h tests/box.h tests/same_state.h
TAP_LDADD = src/libsand.la $(GSL_LIBS) -lm
# Tests of internals (SAND_INTERNAL, hidden: the shared library does not
# export them) and of link-time wrapping link libsand statically.
TAP_STATIC = $(AM_LDFLAGS) -static

check_PROGRAMS += tests/test-material tests/test-jkr tests/test-plastic tests/test-errors
tests_test_errors_LDADD = $(TAP_LDADD)
tests_test_material_LDADD = $(TAP_LDADD)
tests_test_jkr_LDADD = $(TAP_LDADD)
tests_test_plastic_LDADD = $(TAP_LDADD)
TESTS += tests/test-material tests/test-jkr tests/test-plastic tests/test-errors

# Simulation tests (sim part) go below this line.
SIM_TEST_LDADD = reference/libsandref.la $(TAP_LDADD) $(SUNDIALS_LIBS)
check_PROGRAMS += tests/test-sim-pair tests/test-sim-chain tests/test-contact \
	tests/test-sim-energy tests/test-sim-dt tests/test-sim-order tests/test-sim-impact
tests_test_sim_dt_LDADD = $(TAP_LDADD)
tests_test_sim_impact_LDADD = $(SIM_TEST_LDADD)
tests_test_sim_order_LDADD = $(TAP_LDADD)
tests_test_sim_pair_LDADD = $(SIM_TEST_LDADD)
tests_test_sim_chain_LDADD = $(TAP_LDADD)
tests_test_contact_LDADD = $(TAP_LDADD)
tests_test_sim_energy_LDADD = $(TAP_LDADD)
check_PROGRAMS += tests/test-obs-response
tests_test_obs_response_LDADD = $(TAP_LDADD)
TESTS += tests/test-obs-response
check_PROGRAMS += tests/test-contact-invariants
tests_test_contact_invariants_LDADD = $(TAP_LDADD)
TESTS += tests/test-contact-invariants
check_PROGRAMS += tests/test-sim-plane tests/test-sim-wall-drive
tests_test_sim_wall_drive_LDADD = $(TAP_LDADD)
TESTS += tests/test-sim-wall-drive
tests_test_sim_plane_LDADD = $(SIM_TEST_LDADD) $(LIBCONFIG_LIBS)
TESTS += tests/test-sim-plane
# Growth under allocation failure: realloc wrapped at link time (GNU ld).
check_PROGRAMS += tests/test-sim-grow
tests_test_sim_grow_LDADD = $(TAP_LDADD)
tests_test_sim_grow_LDFLAGS = $(TAP_STATIC) -Wl,--wrap=realloc
TESTS += tests/test-sim-grow
check_PROGRAMS += tests/test-sim-cells tests/test-sim-channels
tests_test_sim_channels_LDADD = $(TAP_LDADD)
tests_test_sim_channels_LDFLAGS = $(TAP_STATIC)
TESTS += tests/test-sim-channels
tests_test_sim_cells_LDADD = $(TAP_LDADD)
TESTS += tests/test-sim-cells
# The JKR roots found four contacts at a time (issue 12).
check_PROGRAMS += tests/test-jkr-roots
tests_test_jkr_roots_LDADD = $(TAP_LDADD)
tests_test_jkr_roots_LDFLAGS = $(TAP_STATIC)
TESTS += tests/test-jkr-roots
# The fused evaluation of the common contact against the rows (issue 12).
check_PROGRAMS += tests/test-fused
tests_test_fused_LDADD = $(TAP_LDADD)
tests_test_fused_LDFLAGS = $(TAP_STATIC)
TESTS += tests/test-fused
# The minimum image without nearbyint, against it (issue 12).
check_PROGRAMS += tests/test-image
tests_test_image_LDADD = $(TAP_LDADD)
tests_test_image_LDFLAGS = $(TAP_STATIC)
TESTS += tests/test-image
# The scan of the open neighbour entries alone against every list's (issue 12).
check_PROGRAMS += tests/test-scan-open
tests_test_scan_open_LDADD = $(TAP_LDADD)
tests_test_scan_open_LDFLAGS = $(TAP_STATIC)
TESTS += tests/test-scan-open
# The compression observer's hull, with the points that cannot be its
# vertices dropped first (issue 12).
check_PROGRAMS += tests/test-hull2d
tests_test_hull2d_LDADD = $(TAP_LDADD)
tests_test_hull2d_LDFLAGS = $(TAP_STATIC)
TESTS += tests/test-hull2d
# Periodic boundaries (issue 14).
check_PROGRAMS += tests/test-periodic
tests_test_periodic_LDADD = $(TAP_LDADD) $(LIBCONFIG_LIBS)
tests_test_periodic_LDFLAGS = $(TAP_STATIC)
TESTS += tests/test-periodic
# The shrinking periodic box and its virial pressure (issue 14, item 2).
check_PROGRAMS += tests/test-box-shrink
tests_test_box_shrink_LDADD = $(TAP_LDADD) $(LIBCONFIG_LIBS)
tests_test_box_shrink_LDFLAGS = $(TAP_STATIC)
TESTS += tests/test-box-shrink
# The compression curve in the shrinking box and the fitted box (issue 14).
check_PROGRAMS += tests/test-box-compress
tests_test_box_compress_LDADD = $(TAP_LDADD) $(LIBCONFIG_LIBS)
tests_test_box_compress_LDFLAGS = $(TAP_STATIC)
TESTS += tests/test-box-compress
# Its 2-thread run: threads that sleep at a barrier, not spin (spinning on
# a busy machine took 20 s of CPU instead of 2).
AM_TESTS_ENVIRONMENT += OMP_WAIT_POLICY=passive; export OMP_WAIT_POLICY;
# Threads: the same bytes for any thread count (issue 12).
TESTS += tests/test-threads.sh
EXTRA_DIST += tests/test-threads.sh
AM_TESTS_ENVIRONMENT += OPENMP_CFLAGS='$(OPENMP_CFLAGS)'; export OPENMP_CFLAGS;
# No fused multiply-add in the library: its AVX2 and baseline kernels the
# same bits (issue 12).
TESTS += tests/test-no-fma.sh
EXTRA_DIST += tests/test-no-fma.sh
# Symbol hygiene and layers of the libraries (nm, readelf, tsort).
TESTS += tests/test-symbols.sh
EXTRA_DIST += tests/test-symbols.sh
TESTS += tests/test-sim-pair tests/test-sim-chain tests/test-contact \
	tests/test-sim-energy tests/test-sim-dt tests/test-sim-order tests/test-sim-impact

# Builder tests go below this line.
check_PROGRAMS += tests/test-build
tests_test_build_LDADD = $(TAP_LDADD)
tests_test_build_LDFLAGS = $(TAP_STATIC)
TESTS += tests/test-build

# Scene and output tests go below this line.
SCENE_TESTFILES = tests/data/bad-syntax.cfg tests/data/bad-unknown-key.cfg \
	tests/data/bad-type.cfg tests/data/bad-range.cfg tests/data/bad-missing-file.cfg \
	tests/data/bad-xyz-columns.cfg tests/data/bad-columns.xyz \
	tests/data/good-file.cfg tests/data/two-grains.xyz \
	tests/data/fuzz-xyz-count.xyz tests/data/fuzz-xyz-count.cfg \
	tests/data/fuzz-xyz-bigcount.xyz tests/data/fuzz-xyz-nan.xyz tests/data/fuzz-newline.cfg \
	tests/data/fuzz-calib-radius.csv tests/data/fuzz-calib-tiny.csv \
	tests/data/include-main.cfg tests/data/include-time.cfg tests/data/int-wrap.cfg \
	tests/data/int-seed.cfg tests/data/fuzz-huge-grain.cfg tests/data/fuzz-huge-grain.xyz \
	tests/data/fuzz-coincident.cfg tests/data/fuzz-coincident.xyz
EXTRA_DIST += $(SCENE_TESTFILES)
# The fuzz harnesses (not built by make check; see tests/fuzz/README).
EXTRA_DIST += tests/fuzz/README tests/fuzz/fuzz-common.h tests/fuzz/fuzz-scene.c \
	tests/fuzz/fuzz-xyz.c tests/fuzz/fuzz-calib.c tests/fuzz/fuzz-ref-cli.sh \
	tests/fuzz/scene.dict tests/fuzz/xyz.dict tests/fuzz/calib.dict
check_PROGRAMS += tests/test-scene tests/test-scene-fields tests/test-output
tests_test_scene_LDADD = $(TAP_LDADD) $(LIBCONFIG_LIBS)
tests_test_scene_fields_LDADD = $(TAP_LDADD) $(LIBCONFIG_LIBS)
tests_test_scene_fields_LDFLAGS = $(TAP_STATIC)
tests_test_output_LDADD = $(TAP_LDADD) $(LIBCONFIG_LIBS)
TESTS += tests/test-scene tests/test-scene-fields tests/test-output tests/test-cli.sh
EXTRA_DIST += tests/test-cli.sh
# Issue 13: runs at the edges, the output set and signals, checkpoints.
TESTS += tests/test-run-edges.sh tests/test-run-outputs.sh tests/test-checkpoint.sh
EXTRA_DIST += tests/test-run-edges.sh tests/test-run-outputs.sh tests/test-checkpoint.sh \
	tests/tap.sh
# Issue 10: the cake that repeats across the walls' axis.
TESTS += tests/test-compress-periodic.sh
EXTRA_DIST += tests/test-compress-periodic.sh
# Issue 15: the ParaView frames (output.vtp) parse and hold frames.xyz's numbers.
TESTS += tests/test-vtp.sh
EXTRA_DIST += tests/test-vtp.sh tests/vtp_check.py tests/tap.py
# reports/sandio.py reads what sand run writes.
TESTS += tests/test-sandio.sh
EXTRA_DIST += tests/test-sandio.sh tests/sandio_check.py

# Tangential channels (issue 9): mode periods, rolling convention.
check_PROGRAMS += tests/test-tangential-modes
tests_test_tangential_modes_LDADD = $(TAP_LDADD)
TESTS += tests/test-tangential-modes
check_PROGRAMS += tests/test-rolling
tests_test_rolling_LDADD = $(TAP_LDADD)
TESTS += tests/test-rolling
# Steady slips: k s_crit per unit slip, both integrators, rolling on or off.
check_PROGRAMS += tests/test-steady-slip
tests_test_steady_slip_LDADD = $(TAP_LDADD)
TESTS += tests/test-steady-slip
# The time step from the fastest enabled mode (issue 9's done-whens).
check_PROGRAMS += tests/test-dt-mode
tests_test_dt_mode_LDADD = $(TAP_LDADD) $(LIBCONFIG_LIBS)
TESTS += tests/test-dt-mode

# The contact law alone against the engine (issue 16).
check_PROGRAMS += tests/test-contact-api
tests_test_contact_api_LDADD = $(TAP_LDADD) $(LIBCONFIG_LIBS)
TESTS += tests/test-contact-api
# A step's passes over the grains: the fused kick and drift, the kick in the gather (issue 12).
check_PROGRAMS += tests/test-step-passes
tests_test_step_passes_LDADD = $(TAP_LDADD)
tests_test_step_passes_LDFLAGS = $(TAP_STATIC)
TESTS += tests/test-step-passes
