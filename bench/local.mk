# `make bench`: speed measurements (never timed tests). Each part adds its
# benchmark programs to EXTRA_PROGRAMS and BENCH, and scripts to BENCH_SH.
BENCH_SH =
.PHONY: bench
bench: all $(BENCH)
	@set -e; for b in $(BENCH); do echo "== $$b"; ./$$b; done; \
	for s in $(BENCH_SH); do echo "== $$s"; top_srcdir='$(top_srcdir)' top_builddir='$(top_builddir)' LMP='$(LMP)' PYTHON='$(PYTHON)' $(SHELL) $(top_srcdir)/$$s; done
