# reports: make report turns the results of make validate into
# reports/out/report.html (self-contained) and PNG figures.
EXTRA_DIST += reports/report.py reports/sandio.py
.PHONY: report
# The report always comes from a fresh validation run (seconds), and is
# written even when a case fails, so that the failure can be read in it;
# make report then fails too.
report: validation/sand-validate$(EXEEXT) src/sand$(EXEEXT)
	@if test "x$(PYTHON)" = xfalse; then \
	  echo "make report needs a Python with matplotlib and numpy:"; \
	  echo "  apt-get install python3-matplotlib python3-numpy, then rerun configure"; \
	  exit 1; fi
	$(MKDIR_P) results reports/out
	@status=0; $(VAL_RUN_ENV) ./validation/sand-validate$(EXEEXT) --out results > results/validate.tap || status=$$?; \
	grep -E '^(not ok|# [0-9]+ cases)' results/validate.tap || true; \
	$(PYTHON) $(top_srcdir)/reports/report.py results \
	  $(top_srcdir)/validation/data/poppe2000.csv reports/out || exit 1; \
	echo "report: $(abs_builddir)/reports/out/report.html"; \
	if test $$status -ne 0; then echo "validation failed: see the report and results/validate.tap"; exit 1; fi

clean-local: clean-report
.PHONY: clean-report
clean-report:
	-rm -rf reports/out
