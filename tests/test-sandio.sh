#!/bin/sh
# test-sandio.sh — reports/sandio.py, the Python reader of sand's outputs:
# series, events, response, soundspeed and compression CSVs and
# frames.xyz into numpy arrays with their units and header, checked by
# tests/sandio_check.py against the files two short runs write. Needs
# configure's PYTHON (with numpy); skipped without it.
set -u
NAME=sandio
. "${top_srcdir:-.}/tests/tap.sh"
if [ "$PYTHON" = false ]; then echo "1..0 # SKIP no Python with numpy (configure's PYTHON)"; exit 0; fi

"$SAND" run chain50 --out "$TMP/chain" --quiet >/dev/null 2>&1; rc1=$?
"$SAND" run cake-compress --set time.duration=1e-6 --set walls[1].speed=300 --set output.xyz_interval=2e-7 \
    --out "$TMP/cake" --quiet >/dev/null 2>&1; rc2=$?
check "sand run chain50 (exit $rc1) and a short cake-compress (exit $rc2)" \
    sh -c "test $rc1 -eq 0 && test $rc2 -eq 0"
version=$("$SAND" --version | sed 's/^sand //')
"$PYTHON" "$top_srcdir/tests/sandio_check.py" "$top_srcdir" "$TMP/chain" "$TMP/cake" "$version" >"$TMP/tap" 2>&1
rc=$?
while IFS= read -r line; do
    case $line in
        "ok "*) ok "${line#* - }" ;;
        "not ok "*) not_ok "${line#* - }" ;;
        1..*) ;;
        *) echo "# $line" ;;
    esac
done <"$TMP/tap"
check "sandio_check.py ran to its end (exit $rc)" grep -q '^1\.\.' "$TMP/tap"
echo "1..$n"
test "$failed" -eq 0
