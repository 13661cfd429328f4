#!/bin/sh
# test-run-outputs.sh — a run's output set is all or nothing (issue 13): a
# failed run leaves the directory as it was; a rerun replaces the earlier
# run's set, stale files included; every file names the run; a disk that
# fills names the file and errno (exit 1); one run at a time per
# directory; signals stop a run cleanly, in the builders and readers too,
# and what a killed run leaves is removed by the next run; --reuse leaves
# a finished run of the same scene as it is and repeats any other.
set -u
NAME=outputs
. "${top_srcdir:-.}/tests/tap.sh"
run() { "$SAND" run "$@" --quiet >/dev/null 2>"$TMP/e"; }
# What a directory holds, hidden files too, with each file's checksum.
state() { (cd "$1" && find . -type f | LC_ALL=C sort | xargs cksum) 2>/dev/null; }
echo "1..19"

# --- a failed commit leaves the earlier run's files as they were --------
O="$TMP/o"
run pair-flat --set time.duration=2e-8 --set output.xyz_interval=1e-8 --out "$O"
rm "$O/events.csv" && mkdir "$O/events.csv" && state "$O" >"$TMP/before"
run pair-flat --out "$O"; rc=$?
state "$O" >"$TMP/after"
check "a directory where events.csv goes: exit 1, nothing of this run committed, the earlier files untouched ($(head -c 150 "$TMP/e"))" \
    sh -c "test $rc -eq 1 && grep -q 'events.csv: is a directory, not a file: nothing of this run was written' '$TMP/e' && cmp -s '$TMP/before' '$TMP/after'"
rmdir "$O/events.csv"

# --- --reuse: the same finished run is not repeated; any other is --------
R="$TMP/reuse"
run pair-flat --set time.duration=2e-8 --out "$R"
state "$R" >"$TMP/r0"
"$SAND" run pair-flat --set time.duration=2e-8 --out "$R" --reuse >/dev/null 2>"$TMP/e"; rc=$?
state "$R" >"$TMP/r0b"
check "--reuse on the same scene: exit 0, 'not repeated', every file as it was ($(head -c 120 "$TMP/e"))" \
    sh -c "test $rc -eq 0 && grep -q 'holds this run, finished; not repeated' '$TMP/e' && cmp -s '$TMP/r0b' '$TMP/r0'"
run pair-flat --set time.duration=3e-8 --out "$R" --reuse; rc=$?
state "$R" >"$TMP/r1"
check "--reuse on another scene (another duration): it runs, a new run id (exit $rc)" \
    sh -c "test $rc -eq 0 && ! cmp -s '$TMP/r1' '$TMP/r0' && ! grep -q 'not repeated' '$TMP/e'"
rm "$R/series.csv"
run pair-flat --set time.duration=3e-8 --out "$R" --reuse; rc=$?
state "$R" >"$TMP/r2"
check "--reuse with a file the manifest names missing: the run is repeated, the set whole again (exit $rc)" \
    sh -c "test $rc -eq 0 && cmp -s '$TMP/r2' '$TMP/r1'"
"$SAND" run --resume "$R" --reuse >/dev/null 2>"$TMP/e"; rc=$?
check "--resume with --reuse is refused (exit $rc: $(head -c 100 "$TMP/e"))" \
    sh -c "test $rc -eq 2 && grep -q 'no --reuse with it' '$TMP/e'"

# --- a rerun replaces the set: no stale events.csv or frames.xyz --------
run pair-flat --set time.duration=2e-8 --set output.xyz_interval=1e-8 --out "$O"
run pair-flat --set time.duration=2e-8 --set output.events=false --out "$O"; rc=$?
check "a rerun without events or frames removes the earlier run's events.csv and frames.xyz (exit $rc: $(ls -A "$O" | tr '\n' ' '))" \
    sh -c "test $rc -eq 0 && test ! -e '$O/events.csv' && test ! -e '$O/frames.xyz' && test -s '$O/series.csv'"
check "manifest.txt names exactly the run's files" \
    sh -c "grep -v '^#' '$O/manifest.txt' | LC_ALL=C sort | tr '\n' ' ' | grep -qx 'scene.cfg series.csv '"
id=$(sed -n 's/^# run: //p' "$O/series.csv")
check "every file names the run ($id), and the manifest too" \
    sh -c "test -n '$id' && grep -q 'files of run $id' '$O/manifest.txt'"
run pair-flat --set time.duration=2e-8 --set output.xyz_interval=1e-8 --set seed=2 --out "$O"
id2=$(sed -n 's/^# run: //p' "$O/series.csv")
check "another scene, another run id in every header ($id2), the same in each of its files" \
    sh -c "test -n '$id2' && test '$id2' != '$id' && grep -q '^# run: $id2\$' '$O/events.csv' && grep -q 'run=\"$id2\"' '$O/frames.xyz'"

# --- a disk that fills: the file and errno, exit 1, nothing committed ---
# (a file size limit stands for the full disk; SIGXFSZ is ignored by sand)
rm -rf "$TMP/full"
(ulimit -f 40 && "$SAND" run pair-flat --out "$TMP/full" --quiet) >/dev/null 2>"$TMP/e"; rc=$?
check "writes failing (File too large): exit 1, the file and errno named, nothing written ($(head -c 150 "$TMP/e"))" \
    sh -c "test $rc -eq 1 && grep -q 'full/.sand-partial/series.csv: write failed: File too large' '$TMP/e' && test -z \"\$(ls -A '$TMP/full')\""

# --- one run at a time per directory --------------------------------------
rm -rf "$TMP/lock"
"$SAND" run cake-compress --out "$TMP/lock" --quiet >/dev/null 2>&1 &
pid=$!
wait_for "$TMP/lock/.sand-partial" $pid
run pair-flat --out "$TMP/lock"; rc=$?
kill -TERM $pid 2>/dev/null; wait $pid
check "a second run into a directory being written is refused (exit $rc: $(head -c 120 "$TMP/e"))" \
    sh -c "test $rc -eq 1 && grep -q 'another sand run is writing into this directory' '$TMP/e'"

# --- signals ---------------------------------------------------------------
for sig in QUIT USR1 ALRM; do
    rm -rf "$TMP/sig"
    "$SAND" run cake-compress --out "$TMP/sig" --quiet >/dev/null 2>"$TMP/e" &
    pid=$!
    wait_for "$TMP/sig/.sand-partial/series.csv" $pid
    kill -$sig $pid 2>/dev/null
    wait $pid; rc=$?
    check "SIG$sig: exit 1, 'interrupted', no file left at all ($(head -c 80 "$TMP/e"))" \
        sh -c "test $rc -eq 1 && grep -q 'interrupted by signal' '$TMP/e' && test -z \"\$(ls -A '$TMP/sig')\""
done
rm -rf "$TMP/kill"
"$SAND" run cake-compress --out "$TMP/kill" --quiet >/dev/null 2>&1 &
pid=$!
wait_for "$TMP/kill/.sand-partial/series.csv" $pid
kill -KILL $pid 2>/dev/null
wait $pid 2>/dev/null
left=$(ls -A "$TMP/kill/.sand-partial" 2>/dev/null | tr '\n' ' ')
run pair-flat --set time.duration=2e-8 --out "$TMP/kill"; rc=$?
check "SIGKILL leaves its partial files apart in .sand-partial ($left); the next run removes them (exit $rc: $(ls -A "$TMP/kill" | tr '\n' ' '))" \
    sh -c "test -n '$left' && test $rc -eq 0 && test ! -e '$TMP/kill/.sand-partial' && test -s '$TMP/kill/series.csv'"
# A signal while a builder runs (a 200,000-grain PCA takes minutes): it
# stops at the next grain, and says where it was.
"$SAND" run cake-compress --set geometry.n=200000 --set geometry.cut_diameter=0 --set geometry.cut_height=0 --out "$TMP/pca" --quiet \
    >/dev/null 2>"$TMP/e" &
pid=$!
wait_caught $pid 2
sleep 1
kill -INT $pid 2>/dev/null
wait $pid; rc=$?
check "SIGINT while the PCA is built: exit 1, 'while building the PCA', nothing written ($(head -c 150 "$TMP/e"))" \
    sh -c "test $rc -eq 1 && grep -q 'cancelled while building the PCA (.* of 200000 grains)' '$TMP/e' && test ! -e '$TMP/pca'"
# While the grains file is read.
awk 'BEGIN { n = 3000000; print n; print "Properties=pos:R:3"; for (i = 0; i < n; i++) print i * 1.3e-4, 0, 0 }' >"$TMP/long.xyz"
printf 'name = "long"; geometry = { kind = "file"; path = "long.xyz"; radius = 6e-5; }; time = { duration = 1e-8; };\n' >"$TMP/long.cfg"
"$SAND" run "$TMP/long.cfg" --out "$TMP/long-out" --quiet >/dev/null 2>"$TMP/e" &
pid=$!
wait_caught $pid 15
sleep 0.5
kill -TERM $pid 2>/dev/null
wait $pid; rc=$?
check "SIGTERM while a 3e6-grain XYZ file is read: exit 1, stopped where it was ($(head -c 150 "$TMP/e"))" \
    sh -c "test $rc -eq 1 && grep -q 'interrupted by signal 15: cancelled while reading .*long.xyz' '$TMP/e' && test ! -e '$TMP/long-out'"

# The progress line, on a terminal only (script(1) gives the run one): the
# estimate once, then the line; a compression that stops at a pressure
# says its times are upper bounds and shows the pressure.
if command -v script >/dev/null 2>&1; then
    script -q -c "'$SAND' run cake-compress --set time.duration=4e-6 --out '$TMP/prog'" "$TMP/tty" >/dev/null 2>&1
    tr '\r' '\n' <"$TMP/tty" >"$TMP/lines"
    check "on a terminal: the steps, the estimate and the progress line ($(grep -m1 'about' "$TMP/lines" | cut -c1-120))" \
        sh -c "grep -q '^cake-compress: [0-9]* steps of dt = [0-9.e+-]* s to t = 4e-06 s, [0-9]* grains' '$TMP/lines' && grep -q '^cake-compress: about .* for the run' '$TMP/lines' && grep -q '^cake-compress: t = .* elapsed, .* to go' '$TMP/lines'"
    check "a compression with a stop pressure: 'at most', and P against the stop ($(grep -m1 'to go' "$TMP/lines" | cut -c1-140))" \
        sh -c "grep -q 'for the run at most: it stops when P reaches 1e+05 Pa' '$TMP/lines' && grep -q 'to go at most, P = -\{0,1\}[0-9.e+-]* Pa (stops at 1e+05)' '$TMP/lines'"
else
    ok "# SKIP no script(1): the progress line needs a terminal"
    ok "# SKIP no script(1)"
fi

test "$failed" -eq 0
