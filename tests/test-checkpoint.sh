#!/bin/sh
# test-checkpoint.sh — checkpoint and restart (issue 13): a run killed with
# SIGKILL mid-way and resumed with sand run --resume writes every file
# byte for byte as the uninterrupted run does; so does one stopped by
# signals twice (each writes a checkpoint where it stands); a checkpoint
# from another version, of another scene, or damaged is refused with a
# message saying which; a fresh run does not discard a resumable one.
set -u
NAME=checkpoint
. "${top_srcdir:-.}/tests/tap.sh"
# Every file of directory $1 equal to its namesake in $2, and the same set.
same_set() {
    [ "$(ls -A "$1" | tr '\n' ' ')" = "$(ls -A "$2" | tr '\n' ' ')" ] || return 1
    for f in "$1"/*; do cmp -s "$f" "$2/$(basename "$f")" || return 1; done
}
echo "1..12"

# A cake pushed fast (contacts made, broken and slipping all the while, so
# that slip episodes are open at every checkpoint), every output on: the
# series, the event log with every kind, frames (XYZ and ParaView's, each
# .vtp written whole), the compression curve. The pushing wall is driven
# (a mass and a force, from 3 m/s): its velocity and travel are state the
# checkpoint must carry. 200 steps per period: the run lasts ~2 s on an
# idle core, so that the stops below fall inside it (at 50 it took 0.6 s
# and the resumed run had ended before its SIGTERM came).
SCENE="cake-compress"
SET="--set time.duration=3e-6 --set time.steps_per_period=200 --set walls[1].speed=300 --set walls[1].mass=1e-9 --set walls[1].force=1 --set output.csv_interval=1e-8 --set output.xyz_interval=2e-7
 --set output.vtp=true --set output.event_kinds=[\"made\",\"broken\",\"roll\",\"slide\",\"twist\"] --set output.checkpoint_interval=3e-7"
# shellcheck disable=SC2086
"$SAND" run $SCENE $SET --out "$TMP/A" --quiet >/dev/null 2>"$TMP/e"; rc=$?
slips=$(grep -c ',roll,\|,slide,\|,twist,' "$TMP/A/events.csv" 2>/dev/null)
check "the uninterrupted run (exit $rc): $slips slip rows, frames, compression rows" \
    sh -c "test $rc -eq 0 && test ${slips:-0} -gt 100 && test -s '$TMP/A/frames.xyz' && test -s '$TMP/A/compression.csv'"

# Killed past its first checkpoint, at a moment the kill chooses.
# shellcheck disable=SC2086
"$SAND" run $SCENE $SET --out "$TMP/B" --quiet >/dev/null 2>&1 &
pid=$!
wait_for "$TMP/B/.sand-partial/checkpoint" $pid 60
sleep 0.3
kill -KILL $pid 2>/dev/null
wait $pid 2>/dev/null
killed=$(test -e "$TMP/B/.sand-partial/checkpoint" && echo yes)
"$SAND" run --resume "$TMP/B" --quiet >/dev/null 2>"$TMP/e"; rc=$?
check "SIGKILL past a checkpoint (${killed:-no checkpoint}), then --resume: exit $rc ($(head -c 120 "$TMP/e"))" \
    sh -c "test '$killed' = yes && test $rc -eq 0 && test ! -e '$TMP/B/.sand-partial'"
check "the resumed run's files are the uninterrupted run's, byte for byte ($(ls "$TMP/B" | tr '\n' ' '))" \
    same_set "$TMP/A" "$TMP/B"

# Stopped by SIGINT, resumed and stopped by SIGTERM, resumed to the end:
# each stop writes a checkpoint where it stands.
# shellcheck disable=SC2086
"$SAND" run $SCENE $SET --out "$TMP/C" --quiet >/dev/null 2>"$TMP/e1" &
pid=$!
wait_for "$TMP/C/.sand-partial/series.csv" $pid 60
sleep 0.2
kill -INT $pid 2>/dev/null
wait $pid; rc1=$?
"$SAND" run --resume "$TMP/C" --quiet >/dev/null 2>"$TMP/e2" &
pid=$!
wait_caught $pid 15
sleep 0.3
kill -TERM $pid 2>/dev/null
wait $pid; rc2=$?
"$SAND" run "$SCENE" $SET --resume "$TMP/C" --quiet >/dev/null 2>"$TMP/e3"; rc3=$?
check "SIGINT, resume, SIGTERM, resume (with the scene named): exit $rc1, $rc2, $rc3; each stop keeps a checkpoint ($(head -c 100 "$TMP/e1"))" \
    sh -c "test $rc1 -eq 1 && test $rc2 -eq 1 && test $rc3 -eq 0 && grep -q 'kept: continue with .sand run --resume' '$TMP/e1' && grep -q 'kept' '$TMP/e2'"
check "... and its files are the uninterrupted run's, byte for byte" same_set "$TMP/A" "$TMP/C"

# Refusals. A stopped run to refuse against:
# shellcheck disable=SC2086
"$SAND" run $SCENE $SET --out "$TMP/D" --quiet >/dev/null 2>&1 &
pid=$!
wait_for "$TMP/D/.sand-partial/series.csv" $pid 60
sleep 0.2
kill -INT $pid 2>/dev/null
wait $pid
CK="$TMP/D/.sand-partial/checkpoint"
cp "$CK" "$TMP/ck.saved"
"$SAND" run pair-flat --out "$TMP/D" --quiet >/dev/null 2>"$TMP/e"; rc=$?
check "a fresh run into a directory with a resumable run is refused, naming --resume (exit $rc)" \
    sh -c "test $rc -eq 2 && grep -q \"holds an unfinished run with a checkpoint.*sand run --resume\" '$TMP/e' && test -e '$CK'"
"$SAND" run pair-flat --resume "$TMP/D" --quiet >/dev/null 2>"$TMP/e"; rc=$?
check "another scene's checkpoint is refused (exit $rc: $(head -c 160 "$TMP/e"))" \
    sh -c "test $rc -eq 2 && grep -q 'the checkpoint of run [0-9a-f]*, not of this scene (run [0-9a-f]*)' '$TMP/e'"
# Damaged: one byte changed in its middle.
size=$(wc -c <"$CK")
printf 'X' | dd of="$CK" bs=1 seek=$((size / 2)) conv=notrunc 2>/dev/null
"$SAND" run --resume "$TMP/D" --quiet >/dev/null 2>"$TMP/e"; rc=$?
check "a damaged checkpoint is refused (exit $rc: $(head -c 160 "$TMP/e"))" \
    sh -c "test $rc -eq 2 && grep -q 'damaged (its hash does not match its contents)' '$TMP/e'"
# Another version: the header's version string changed and the hash made
# to match, as that version would have written it.
cp "$TMP/ck.saved" "$CK"
if "$PYTHON" -c 'import sys' 2>/dev/null; then
    "$PYTHON" - "$CK" <<'EOF'
import struct, sys
p = sys.argv[1]
b = bytearray(open(p, "rb").read())
n = struct.unpack_from("<I", b, 12)[0]          # after "SANDCKPT" and the format
b[16:16 + n] = b"9.9.9".ljust(n, b"0")[:n]       # same length, another version
h = 0xcbf29ce484222325
for c in b[:-8]:
    h = ((h ^ c) * 0x100000001b3) & 0xffffffffffffffff
b[-8:] = struct.pack("<Q", h)
open(p, "wb").write(bytes(b))
EOF
    "$SAND" run --resume "$TMP/D" --quiet >/dev/null 2>"$TMP/e"; rc=$?
    check "another version's checkpoint is refused (exit $rc: $(head -c 160 "$TMP/e"))" \
        sh -c "test $rc -eq 2 && grep -q 'written by sand 9.9.9, this is sand [0-9.]*: a checkpoint resumes only in the version that wrote it' '$TMP/e'"
else
    ok "# SKIP no Python to write another version's checkpoint"
fi
cp "$TMP/ck.saved" "$CK"
"$SAND" run --resume "$TMP/D" --quiet >/dev/null 2>"$TMP/e"; rc=$?
check "the checkpoint put back resumes (exit $rc), as the uninterrupted run" \
    sh -c "test $rc -eq 0 && for f in '$TMP'/A/*; do cmp -s \"\$f\" '$TMP/D/'\$(basename \"\$f\") || exit 1; done"

# The shrinking periodic box (issue 14): its lengths, the lengths at the
# last rebuild and the last virial are state; killed mid-shrink and
# resumed, the series (box lengths, pressure, W_box) is the same bytes.
SETB="--set time.duration=2e-6 --set output.csv_interval=2e-8 --set output.checkpoint_interval=2e-7"
# shellcheck disable=SC2086
"$SAND" run box-compress $SETB --out "$TMP/E" --quiet >/dev/null 2>"$TMP/e"; rc=$?
# shellcheck disable=SC2086
"$SAND" run box-compress $SETB --out "$TMP/F" --quiet >/dev/null 2>&1 &
pid=$!
wait_for "$TMP/F/.sand-partial/checkpoint" $pid 60
sleep 0.3
kill -KILL $pid 2>/dev/null
wait $pid 2>/dev/null
killed=$(test -e "$TMP/F/.sand-partial/checkpoint" && echo yes)
"$SAND" run --resume "$TMP/F" --quiet >/dev/null 2>"$TMP/e2"; rc2=$?
check "box-compress killed mid-shrink (${killed:-no checkpoint}) and resumed: exit $rc, $rc2 ($(head -c 120 "$TMP/e2"))" \
    sh -c "test '$killed' = yes && test $rc -eq 0 && test $rc2 -eq 0"
check "... its files are the uninterrupted run's, byte for byte ($(ls "$TMP/F" | tr '\n' ' '))" same_set "$TMP/E" "$TMP/F"

test "$failed" -eq 0
