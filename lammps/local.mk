# sand-lammps (issue 16): LAMMPS with pair_style sand and fix
# sand/contacts, when configure found liblammps-dev, libfmt-dev and an MPI
# C++ compiler (HAVE_SAND_LAMMPS).
SAND_LAMMPS_SRC = lammps/sand_lammps.h lammps/pair_sand.cpp lammps/fix_sand_contacts.cpp \
	lammps/sand_lammps.cpp lammps/shim/fmt/format.h
EXTRA_DIST += $(SAND_LAMMPS_SRC) lammps/sand_lammps_phi.c lammps/compare-compression.py
if HAVE_SAND_LAMMPS
bin_PROGRAMS += lammps/sand-lammps
lammps_sand_lammps_SOURCES = $(SAND_LAMMPS_SRC)
lammps_sand_lammps_CPPFLAGS = $(LAMMPS_CPPFLAGS) -I$(top_srcdir)/src
lammps_sand_lammps_CXXFLAGS = -std=c++17 -Wall -Wextra $(SAND_CFLAGS_SAN)
lammps_sand_lammps_LDADD = src/libsand.la $(LAMMPS_LIBS) $(LIBCONFIG_LIBS) $(GSL_LIBS) -lm
# the filling factor of a compression run's frames, as sand's observer measures it
bin_PROGRAMS += lammps/sand-lammps-phi
lammps_sand_lammps_phi_SOURCES = lammps/sand_lammps_phi.c
lammps_sand_lammps_phi_LDADD = src/libsand.la $(LIBCONFIG_LIBS) $(GSL_LIBS) -lm
# make validate runs the lammps-sand-* cases with it (validation/cases_lammps_sand.c)
VAL_RUN_ENV += SAND_LAMMPS_BIN='$(abs_top_builddir)/lammps/sand-lammps$(EXEEXT)'
endif
# make bench: the adapter's overhead beside sand and pair_style granular
EXTRA_DIST += bench/aggregate-lammps-sand.sh bench/aggregate-sand.lmp bench/aggregate-sand.cfg
if HAVE_SAND_LAMMPS
BENCH_SH += bench/aggregate-lammps-sand.sh
endif
# make check: a pair on 1 and 2 ranks (skipped when sand-lammps is not built)
TESTS += tests/test-sand-lammps.sh
EXTRA_DIST += tests/test-sand-lammps.sh
