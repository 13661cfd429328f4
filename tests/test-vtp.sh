#!/bin/sh
# test-vtp.sh — the ParaView output (output.vtp): a cake pushed fast
# writes frames-NNNNNN.vtp and frames.pvd beside frames.xyz, in its output
# set; tests/vtp_check.py parses them with Python's standard library and
# compares them with frames.xyz, and reads them with VTK where
# python3-vtk9 is installed. output.vtp without frames is refused.
set -u
NAME=vtp
. "${top_srcdir:-.}/tests/tap.sh"
if [ "$PYTHON" = false ]; then echo "1..0 # SKIP no Python (configure's PYTHON)"; exit 0; fi

"$SAND" run cake-compress --set time.duration=2e-6 --set walls[1].speed=300 --set output.xyz_interval=4e-7 \
    --set output.vtp=true --out "$TMP/run" --quiet >/dev/null 2>"$TMP/e"; rc=$?
nvtp=$(ls "$TMP/run" | grep -c '^frames-[0-9]*\.vtp$')
check "sand run cake-compress --set output.vtp=true: exit $rc, $nvtp .vtp frames and frames.pvd" \
    sh -c "test $rc -eq 0 && test $nvtp -gt 1 && test -s '$TMP/run/frames.pvd'"
"$PYTHON" "$top_srcdir/tests/vtp_check.py" "$TMP/run" >"$TMP/tap" 2>&1; rc=$?
# The checker's TAP, renumbered into this script's.
while IFS= read -r line; do
    case $line in
        "ok "*"# SKIP"*) n=$((n + 1)); echo "ok $n - ${line#* - }" ;;
        "ok "*) ok "${line#* - }" ;;
        "not ok "*) not_ok "${line#* - }" ;;
        1..*) ;;
        *) echo "# $line" ;;
    esac
done <"$TMP/tap"
check "vtp_check.py ran to its end (exit $rc)" grep -q '^1\.\.' "$TMP/tap"

# A rerun with fewer frames into the same directory: the earlier run's
# extra frames go (its manifest named them), beyond the 24 names the
# manifest reader once held. chain50: a cheap run of many frames.
"$SAND" run chain50 --set output.xyz_interval=5e-9 --set output.vtp=true --out "$TMP/re" --quiet >/dev/null 2>&1
many=$(ls "$TMP/re" | grep -c '\.vtp$')
"$SAND" run chain50 --set output.xyz_interval=5e-8 --set output.vtp=true --out "$TMP/re" --quiet >/dev/null 2>&1
rc=$?
few=$(ls "$TMP/re" | grep -c '\.vtp$')
check "a rerun writing $few frames where $many were: exit $rc, the earlier run's extra frames removed" \
    sh -c "test $rc -eq 0 && test $many -gt 30 && test $few -eq 6 && test ! -e '$TMP/re/frames-000030.vtp' &&
           test \"\$(grep -c '^frames-.*vtp\$' '$TMP/re/manifest.txt')\" -eq $few"

# All or nothing: a directory where a frame goes refuses the whole set.
mkdir -p "$TMP/blk/frames-000001.vtp"
"$SAND" run chain50 --set output.xyz_interval=5e-8 --set output.vtp=true --out "$TMP/blk" --quiet \
    >/dev/null 2>"$TMP/e"; rc=$?
check "a directory where frames-000001.vtp goes: exit $rc, nothing written ($(head -c 100 "$TMP/e"))" \
    sh -c "test $rc -eq 1 && grep -q 'frames-000001.vtp: is a directory' '$TMP/e' &&
           test \"\$(ls -A '$TMP/blk')\" = frames-000001.vtp"

"$SAND" run pair-flat --set output.vtp=true --out "$TMP/no" --quiet >/dev/null 2>"$TMP/e"; rc=$?
check "output.vtp without output.xyz_interval: exit $rc, $(head -1 "$TMP/e")" \
    sh -c "test $rc -eq 2 && grep -q \"field 'output.vtp'.*xyz_interval\" '$TMP/e' && test ! -e '$TMP/no/frames.pvd'"
echo "1..$n"
test "$failed" -eq 0
