# reports: make report turns the results of make validate into
# reports/out/report.html (self-contained) and PNG figures.
EXTRA_DIST += reports/report.py
.PHONY: report
report: results/validation.csv
	@if test "x$(PYTHON)" = xfalse; then \
	  echo "make report needs a Python with matplotlib and numpy:"; \
	  echo "  apt-get install python3-matplotlib python3-numpy, then rerun configure"; \
	  exit 1; fi
	$(MKDIR_P) reports/out
	$(PYTHON) $(top_srcdir)/reports/report.py results \
	  $(top_srcdir)/validation/data/poppe2000.csv reports/out

results/validation.csv:
	$(MAKE) $(AM_MAKEFLAGS) validate

clean-local: clean-report
.PHONY: clean-report
clean-report:
	-rm -rf reports/out
