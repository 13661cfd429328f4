#!/bin/sh
# The fast subset of the validation (sand-validate --quick): its TAP lines,
# then checks that the result files are complete and carry their columns.
dir=$(mktemp -d) || exit 1
trap 'rm -rf "$dir"' EXIT
v="${top_builddir:-.}/validation/sand-validate"
n=$("$v" --quick --list | wc -l)
echo "1..$((n + 3))"
"$v" --quick --out "$dir" | sed -n '2,$p'
head -1 "$dir/validation.csv" | grep -q '^id,quantity,unit,analytic,analytic_formula,reference,simulated,paper,tolerance,tolerance_source' \
  && echo "ok $((n + 1)) - validation.csv has its header" || echo "not ok $((n + 1)) - validation.csv header"
test "$(($(wc -l < "$dir/validation.csv") - 1))" -eq "$n" \
  && echo "ok $((n + 2)) - validation.csv has one row per case" || echo "not ok $((n + 2)) - validation.csv rows"
ls "$dir"/*.tmp >/dev/null 2>&1 \
  && echo "not ok $((n + 3)) - temporary files left behind" || echo "ok $((n + 3)) - no temporary files left"
