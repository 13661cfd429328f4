# reference/: the CVODE two-body reference solver (issue 3).
# Installed beside libsand, with its header and sandref.pc.
lib_LTLIBRARIES += reference/libsandref.la
include_HEADERS += reference/sandref.h
pkgconfig_DATA += reference/sandref.pc
EXTRA_DIST += reference/sandref.pc.in
reference_libsandref_la_SOURCES = reference/internal.h reference/curve.h \
	reference/curve.c reference/ode.h reference/ode.c reference/sandref.c \
	reference/collide.c reference/vcrit.c reference/vibrate.c
reference_libsandref_la_LIBADD = src/libsand.la $(SUNDIALS_LIBS) $(GSL_LIBS) -lm
reference_libsandref_la_LDFLAGS = -version-info $(SAND_LT_VERSION) -no-undefined
SANDREF_LIBS = reference/libsandref.la src/libsand.la $(SUNDIALS_LIBS) $(GSL_LIBS) -lm

bin_PROGRAMS += sand-ref
sand_ref_SOURCES = reference/main.c
sand_ref_LDADD = $(SANDREF_LIBS)

# Tests (TAP).
check_PROGRAMS += tests/test-ref-curve tests/test-ref-energy tests/test-ref-events \
	tests/test-ref-vcrit tests/test-ref-period tests/test-ref-asperity tests/test-ref-limits
tests_test_ref_curve_LDADD = $(SANDREF_LIBS)
tests_test_ref_energy_LDADD = $(SANDREF_LIBS)
tests_test_ref_events_LDADD = $(SANDREF_LIBS)
tests_test_ref_vcrit_LDADD = $(SANDREF_LIBS)
tests_test_ref_period_LDADD = $(SANDREF_LIBS)
tests_test_ref_asperity_LDADD = $(SANDREF_LIBS)
tests_test_ref_limits_LDADD = $(SANDREF_LIBS)
TESTS += tests/test-ref-curve tests/test-ref-energy tests/test-ref-events \
	tests/test-ref-vcrit tests/test-ref-period tests/test-ref-asperity tests/test-ref-limits \
	tests/test-ref-cli.sh
EXTRA_DIST += tests/test-ref-cli.sh
# Every command's standard output on a full disk (issue 13 item 13): listed
# here with sand-ref's, though it runs sand, sand-calibrate and sand-validate too.
TESTS += tests/test-stdout-full.sh
EXTRA_DIST += tests/test-stdout-full.sh
noinst_HEADERS += tests/test-ref-indep.h

# Benchmark: collisions per second (make bench).
EXTRA_PROGRAMS += reference/bench-ref
BENCH += reference/bench-ref
reference_bench_ref_SOURCES = reference/bench-ref.c
reference_bench_ref_LDADD = $(SANDREF_LIBS)
CLEANFILES += reference/bench-ref
