# Man pages, generated from each command's --help by help2man. They are in
# the tarball, so that a build without help2man installs them; each page
# depends on the source of its --help text and on configure.ac (the
# version); the program is an order-only prerequisite (GNU make), so that
# the tarball's pages stay current after a build and are never rewritten
# in a distcheck's read-only source tree.
dist_man1_MANS = doc/sand.1 doc/sand-ref.1 doc/sand-validate.1 doc/sand-calibrate.1
EXTRA_DIST += doc/see-also.h2m
# The recipe of each page (shell variables prog, desc). The
# installed measurements' directory stands in for the build's in --help.
MAN_FROM_HELP = \
	if test "x$(HELP2MAN)" = xno; then \
	  if test -f $@; then echo "$@: help2man not found; keeping the page as it is" >&2; touch $@; \
	  else echo "$@: help2man not found: apt-get install help2man, then rerun configure" >&2; exit 1; fi; \
	else \
	  $(MKDIR_P) doc && \
	  SAND_DATADIR='$(pkgdatadir)' $(HELP2MAN) --no-info --no-discard-stderr \
	    --include=$(srcdir)/doc/see-also.h2m --name="$$desc" --output=$@-t ./$$prog && \
	  mv -f $@-t $@; \
	fi
doc/sand.1: $(top_srcdir)/src/main.c $(top_srcdir)/configure.ac $(top_srcdir)/doc/see-also.h2m | src/sand$(EXEEXT)
	$(AM_V_GEN)prog=src/sand$(EXEEXT); desc='simulate micron-sized dust aggregates held by JKR adhesion'; $(MAN_FROM_HELP)
doc/sand-ref.1: $(top_srcdir)/reference/main.c $(top_srcdir)/configure.ac $(top_srcdir)/doc/see-also.h2m | sand-ref$(EXEEXT)
	$(AM_V_GEN)prog=sand-ref$(EXEEXT); desc='two-body JKR collision reference solver (CVODE)'; $(MAN_FROM_HELP)
doc/sand-validate.1: $(top_srcdir)/validation/sand-validate.c $(top_srcdir)/configure.ac $(top_srcdir)/doc/see-also.h2m | validation/sand-validate$(EXEEXT)
	$(AM_V_GEN)prog=validation/sand-validate$(EXEEXT); desc='validate sand against closed forms, the reference solver and the paper'; $(MAN_FROM_HELP)
doc/sand-calibrate.1: $(top_srcdir)/validation/sand-calibrate.c $(top_srcdir)/configure.ac $(top_srcdir)/doc/see-also.h2m | validation/sand-calibrate$(EXEEXT)
	$(AM_V_GEN)prog=validation/sand-calibrate$(EXEEXT); desc='fit the asperity dissipation to measured sticking velocities'; $(MAN_FROM_HELP)

# Installed, `man sand` (and the others) find and render the pages.
installcheck-local: installcheck-man
.PHONY: installcheck-man
installcheck-man:
	@if ! command -v man >/dev/null 2>&1; then \
	  echo "installcheck: man not found (Debian: man-db); the pages are not checked"; exit 0; fi; \
	for p in sand sand-ref sand-validate sand-calibrate; do \
	  MANPATH='$(DESTDIR)$(mandir)' MANWIDTH=80 man $$p 2>&1 | grep -q "^SYNOPSIS" && \
	  MANPATH='$(DESTDIR)$(mandir)' MANWIDTH=80 man $$p 2>&1 | grep -q "^ *$$p  *- " || \
	  { echo "installcheck: man $$p does not show the installed page"; exit 1; }; \
	done; echo "installcheck: man sand, sand-ref, sand-validate and sand-calibrate show the installed pages"
