# `make bench`: speed measurements (never timed tests). Each part adds its
# benchmark programs to EXTRA_PROGRAMS and BENCH, and scripts to BENCH_SH.
BENCH_SH =
.PHONY: bench
bench: all $(BENCH)
	@set -e; for b in $(BENCH); do echo "== $$b"; ./$$b; done; \
	for s in $(BENCH_SH); do echo "== $$s"; top_srcdir='$(top_srcdir)' top_builddir='$(top_builddir)' LMP='$(LMP)' PYTHON='$(PYTHON)' $(SHELL) $(top_srcdir)/$$s; done

# Builders' part: the aggregate benchmark against LAMMPS (bench/aggregate.sh).
EXTRA_PROGRAMS += bench/lammps-data bench/bench-sand
noinst_HEADERS += bench/bench_scene.h
EXTRA_DIST += bench/aggregate.lmp bench/aggregate.sh bench/PROFILE.md
bench_lammps_data_LDADD = src/libsand.la $(GSL_LIBS) -lm
bench_bench_sand_LDADD = src/libsand.la $(GSL_LIBS) $(LIBCONFIG_LIBS) -lm
BENCH_SH += bench/aggregate.sh
CLEANFILES += bench/lammps-data$(EXEEXT) bench/bench-sand$(EXEEXT)
bench: bench/lammps-data$(EXEEXT) bench/bench-sand$(EXEEXT)
