# sand-lammps (issue 16): LAMMPS with pair_style sand and fix
# sand/contacts, when configure found liblammps-dev, libfmt-dev and an MPI
# C++ compiler (HAVE_SAND_LAMMPS).
SAND_LAMMPS_SRC = lammps/sand_lammps.h lammps/pair_sand.cpp lammps/fix_sand_contacts.cpp \
	lammps/sand_lammps.cpp lammps/shim/fmt/format.h
EXTRA_DIST += $(SAND_LAMMPS_SRC)
if HAVE_SAND_LAMMPS
bin_PROGRAMS += lammps/sand-lammps
lammps_sand_lammps_SOURCES = $(SAND_LAMMPS_SRC)
lammps_sand_lammps_CPPFLAGS = $(LAMMPS_CPPFLAGS) -I$(top_srcdir)/src
lammps_sand_lammps_CXXFLAGS = -std=c++17 -Wall -Wextra $(SAND_CFLAGS_SAN)
lammps_sand_lammps_LDADD = src/libsand.la $(LAMMPS_LIBS) $(LIBCONFIG_LIBS) $(GSL_LIBS) -lm
# make validate runs the lammps-sand-* cases with it (validation/cases_lammps_sand.c)
VAL_RUN_ENV += SAND_LAMMPS_BIN='$(abs_top_builddir)/lammps/sand-lammps$(EXEEXT)'
endif
