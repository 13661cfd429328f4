# Non-recursive build: each directory keeps its part in local.mk.
ACLOCAL_AMFLAGS = -I m4
pkgconfigdir = $(libdir)/pkgconfig
ARFLAGS = cr
AM_CPPFLAGS = -I$(top_srcdir)/src -I$(top_srcdir)/reference -I$(top_srcdir)/tests
AM_CFLAGS = -std=c11 $(WARN_CFLAGS) $(SAND_CFLAGS_SAN) $(GSL_CFLAGS) $(LIBCONFIG_CFLAGS) $(OPENMP_CFLAGS)
AM_LDFLAGS = $(SAND_CFLAGS_SAN) $(OPENMP_CFLAGS)

LOG_DRIVER = env AM_TAP_AWK='$(AWK)' $(SHELL) $(top_srcdir)/build-aux/tap-driver.sh
SH_LOG_DRIVER = $(LOG_DRIVER)
PY_LOG_DRIVER = $(LOG_DRIVER)
TEST_EXTENSIONS = .sh .py
SH_LOG_COMPILER = $(SHELL)
PY_LOG_COMPILER = $(PYTHON)
AM_TESTS_ENVIRONMENT = top_srcdir='$(top_srcdir)' top_builddir='$(top_builddir)' PYTHON='$(PYTHON)' \
	NM='$(NM)' READELF='$(READELF)' AR='$(AR)'; export top_srcdir top_builddir PYTHON NM READELF AR;

bin_PROGRAMS =
noinst_LIBRARIES =
lib_LTLIBRARIES =
pkgconfig_DATA =
include_HEADERS =
noinst_HEADERS =
check_PROGRAMS =
TESTS =
EXTRA_DIST = bootstrap setup README.md .ci/run
CLEANFILES =
BENCH =
EXTRA_PROGRAMS =

include src/local.mk
include reference/local.mk
include validation/local.mk
include tests/local.mk
include reports/local.mk
include bench/local.mk
include lammps/local.mk
include doc/local.mk
