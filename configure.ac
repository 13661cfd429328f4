AC_PREREQ([2.69])
AC_INIT([sand], [0.1.0], [], [sand])
AC_CONFIG_SRCDIR([src/sand.h])
AC_CONFIG_AUX_DIR([build-aux])
AC_CONFIG_MACRO_DIR([m4])
AC_CONFIG_HEADERS([config.h])
AC_REQUIRE_AUX_FILE([tap-driver.sh])
AM_INIT_AUTOMAKE([foreign subdir-objects -Wall -Werror parallel-tests color-tests])
AM_SILENT_RULES([yes])

# -O3 unless CFLAGS is given: 14 % fewer instructions per step than -O2
# (make bench, issue 12), the same results bit for bit (no contraction or
# reassociation of floating point either way).
: ${CFLAGS="-g -O3"}
AC_PROG_CC
AC_USE_SYSTEM_EXTENSIONS
AM_PROG_AR
AC_PROG_AWK
# Shared and static libsand and libsandref (libtool).
LT_PREREQ([2.4])
LT_INIT
# libtool -version-info CURRENT:REVISION:AGE of both libraries: bump it
# when sand.h or sandref.h changes (a removed or changed symbol resets AGE).
AC_SUBST([SAND_LT_VERSION], [0:0:0])

AC_SEARCH_LIBS([sqrt], [m])

# OpenMP for the engine's loops over grains and contacts (src/sim_internal.h:
# results bit for bit the same for any thread count); without it, one thread.
AC_OPENMP

# GSL: quadrature, root finding, least squares.
PKG_CHECK_MODULES([GSL], [gsl >= 2.5], [],
  [AC_MSG_ERROR([GSL not found: install the Debian package libgsl-dev])])

# libconfig: scene files.
PKG_CHECK_MODULES([LIBCONFIG], [libconfig >= 1.5], [],
  [AC_MSG_ERROR([libconfig not found: install the Debian package libconfig-dev])])

# SUNDIALS CVODE 6.x or 7.x: Debian ships no pkg-config file. reference/ode.c
# covers both (7 moved error handling to the context and the MPI-free
# communicator to SUN_COMM_NULL; its context lives in libsundials_core).
sand_save_LIBS=$LIBS
AC_CHECK_HEADER([cvode/cvode.h], [],
  [AC_MSG_ERROR([SUNDIALS CVODE headers not found: install the Debian package libsundials-dev])])
AC_CHECK_HEADER([nvector/nvector_serial.h], [],
  [AC_MSG_ERROR([SUNDIALS serial N_Vector header not found: install libsundials-dev])])
AC_MSG_CHECKING([for SUNDIALS version 6 or 7])
AC_COMPILE_IFELSE([AC_LANG_PROGRAM([[#include <sundials/sundials_config.h>
#if SUNDIALS_VERSION_MAJOR < 6 || SUNDIALS_VERSION_MAJOR > 7
#error unsupported
#endif]], [])],
  [AC_MSG_RESULT([yes])],
  [AC_MSG_RESULT([no]); AC_MSG_ERROR([SUNDIALS 6.x or 7.x is required (reference/ode.c is written for their APIs): install libsundials-dev from Debian 12 or later])])
LIBS=
AC_SEARCH_LIBS([CVodeCreate], [sundials_cvode], [],
  [AC_MSG_ERROR([libsundials_cvode not found: install the Debian package libsundials-dev])], [-lm])
AC_SEARCH_LIBS([N_VNew_Serial], [sundials_nvecserial], [],
  [AC_MSG_ERROR([libsundials_nvecserial not found: install the Debian package libsundials-dev])], [-lm])
AC_SEARCH_LIBS([SUNDenseMatrix], [sundials_sunmatrixdense], [],
  [AC_MSG_ERROR([libsundials_sunmatrixdense not found: install libsundials-dev])], [-lm])
AC_SEARCH_LIBS([SUNLinSol_Dense], [sundials_sunlinsoldense], [],
  [AC_MSG_ERROR([libsundials_sunlinsoldense not found: install libsundials-dev])], [-lm])
AC_SEARCH_LIBS([SUNContext_Create], [sundials_core], [],
  [AC_MSG_ERROR([SUNContext_Create not found (libsundials_core for SUNDIALS 7): install libsundials-dev])], [-lm])
SUNDIALS_LIBS=$LIBS
AC_SUBST([SUNDIALS_LIBS])
LIBS=$sand_save_LIBS

# Python with matplotlib, for the report only.
AC_ARG_VAR([PYTHON], [Python interpreter that imports matplotlib (reports)])
AC_CACHE_CHECK([for a Python that imports matplotlib], [ac_cv_path_PYTHON],
  [AC_PATH_PROGS_FEATURE_CHECK([PYTHON], [python3 python],
    [$ac_path_PYTHON -c 'import matplotlib, numpy' >/dev/null 2>&1 &&
       ac_cv_path_PYTHON=$ac_path_PYTHON ac_path_PYTHON_found=:],
    [ac_cv_path_PYTHON=no], [/usr/bin$PATH_SEPARATOR$PATH])])
PYTHON=$ac_cv_path_PYTHON
AS_IF([test "x$PYTHON" = xno],
  [AC_MSG_WARN([no Python with matplotlib and numpy: 'make report' will not work; install python3-matplotlib python3-numpy])
   PYTHON=false])
AM_CONDITIONAL([HAVE_PYTHON_MPL], [test "x$PYTHON" != xfalse])

# Symbol hygiene test (tests/test-symbols.sh).
AC_CHECK_TOOL([NM], [nm], [nm])
AC_CHECK_TOOL([READELF], [readelf], [readelf])

# help2man: the man pages from --help (the tarball carries them).
AC_PATH_PROG([HELP2MAN], [help2man], [no])

# LAMMPS, for the benchmark comparison only.
AC_PATH_PROGS([LMP], [lmp lmp_serial], [no])

# ---- issue 16: sand-lammps (lammps/), sand's contact law in LAMMPS ----
# Built when Debian's liblammps-dev (LAMMPS 2022), libfmt-dev and an MPI
# C++ compiler are found; otherwise skipped, with a line in the summary.
AC_PROG_CXX([mpicxx mpic++ g++ c++])
sand_lammps=no
sand_lammps_why="no MPI C++ compiler (openmpi-bin, libopenmpi-dev)"
AS_CASE([$CXX], [mpicxx*|mpic++*|*/mpicxx*|*/mpic++*], [
  AC_LANG_PUSH([C++])
  sand_save_CPPFLAGS=$CPPFLAGS
  sand_save_LIBS=$LIBS
  CPPFLAGS="$CPPFLAGS -I$srcdir/lammps/shim -I/usr/include/lammps -DOMPI_SKIP_MPICXX=1"
  sand_lammps_why="no liblammps-dev and libfmt-dev (the LAMMPS 2022 headers and fmt)"
  AC_CHECK_HEADER([fmt/format.h], [
    AC_CHECK_HEADER([pair.h], [
      LIBS="-llammps $LIBS"
      AC_MSG_CHECKING([for liblammps])
      AC_LINK_IFELSE([AC_LANG_PROGRAM([[#include "lammps.h"]],
          [[LAMMPS_NS::LAMMPS *l = nullptr; delete l;]])],
        [AC_MSG_RESULT([yes]); sand_lammps=yes],
        [AC_MSG_RESULT([no]); sand_lammps_why="liblammps does not link"])])])
  CPPFLAGS=$sand_save_CPPFLAGS
  LIBS=$sand_save_LIBS
  AC_LANG_POP([C++])])
LAMMPS_CPPFLAGS="-I\$(top_srcdir)/lammps/shim -I/usr/include/lammps -DOMPI_SKIP_MPICXX=1"
LAMMPS_LIBS="-llammps"
AC_SUBST([LAMMPS_CPPFLAGS])
AC_SUBST([LAMMPS_LIBS])
AM_CONDITIONAL([HAVE_SAND_LAMMPS], [test "x$sand_lammps" = xyes])
# ---- end issue 16 ----

# Sanitizers; float-cast-overflow is not part of GCC's "undefined" (an
# out-of-range double -> integer conversion is undefined behaviour in C).
AC_ARG_ENABLE([sanitize],
  [AS_HELP_STRING([--enable-sanitize], [build with -fsanitize=address,undefined,float-cast-overflow])],
  [], [enable_sanitize=no])
AS_IF([test "x$enable_sanitize" = xyes],
  [SAND_CFLAGS_SAN="-fsanitize=address,undefined,float-cast-overflow -fno-omit-frame-pointer -fno-sanitize-recover=all"])
AC_SUBST([SAND_CFLAGS_SAN])

WARN_CFLAGS="-Wall -Wextra -Wshadow -Wstrict-prototypes -Wmissing-prototypes"
AC_SUBST([WARN_CFLAGS])

AC_CONFIG_FILES([Makefile src/sand.pc reference/sandref.pc])
AC_OUTPUT
# issue 16: the one summary line
AS_IF([test "x$sand_lammps" = xyes],
  [AC_MSG_NOTICE([sand-lammps: built (pair_style sand for LAMMPS, MPI: $CXX)])],
  [AC_MSG_NOTICE([sand-lammps: skipped ($sand_lammps_why)])])
