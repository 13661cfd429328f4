#!/bin/sh
# test-threads.sh — threads (issue 12): a run on 1, 2 and 3 threads
# writes every file byte for byte the same (the contacts are evaluated in
# parallel, every sum taken in the contacts' order: src/sim_internal.h);
# so does one whose thread count is the scene's (time.threads), beyond
# its header; and the comparison is sharp enough to see a run perturbed
# by one part in 1e12.
set -u
NAME=threads
. "${top_srcdir:-.}/tests/tap.sh"
same_set() {
    [ "$(ls -A "$1" | tr '\n' ' ')" = "$(ls -A "$2" | tr '\n' ' ')" ] || return 1
    for f in "$1"/*; do cmp -s "$f" "$2/$(basename "$f")" || return 1; done
}
# The same files, the same lines beyond the headers ('#' lines, the
# extended XYZ comment line) and scene.cfg, which name the run.
same_data() {
    for f in "$1"/*.csv; do
        b=$(basename "$f")
        [ "$(grep -v '^#' "$f" | cksum)" = "$(grep -v '^#' "$2/$b" | cksum)" ] || return 1
    done
}
echo "1..6"

# 864 grains of a CCP block hit by a kinematic wall grain at 5 m/s (the
# driven wall of sound-ccp-wallgrain made kinematic: no mass, no force):
# thousands of contacts made, broken and slipping (every path of the step), and
# above the size from which the loops run in parallel (SIM_PARALLEL_MIN, 512).
SCENE=sound-ccp-wallgrain
SET="--set geometry.nx=6 --set geometry.ny=6 --set geometry.nz=6
 --set walls[0].mass=0 --set walls[0].force=0 --set walls[0].speed=500
 --set output.event_kinds=[\"made\",\"broken\",\"roll\",\"slide\",\"twist\"]
 --set time.duration=6e-8 --set output.csv_interval=2e-9 --quiet"
# threads that sleep at a barrier: the machine may be busy (make -j)
OMP_WAIT_POLICY=passive
export OMP_WAIT_POLICY
for t in 1 2 3; do
    # shellcheck disable=SC2086
    OMP_NUM_THREADS=$t "$SAND" run $SCENE $SET --out "$TMP/t$t" >/dev/null 2>"$TMP/e$t"
    echo "# $t thread(s): exit $?"
done
nb=$(grep -c ',broken,' "$TMP/t1/events.csv" 2>/dev/null)
ns=$(grep -c ',slide,' "$TMP/t1/events.csv" 2>/dev/null)
check "one thread: the run writes its files, $nb breaks and $ns slides" \
    sh -c "test -s '$TMP/t1/series.csv' && test ${nb:-0} -gt 500 && test ${ns:-0} -gt 500"
if [ -z "${OPENMP_CFLAGS:-}" ]; then
    ok "# SKIP built without OpenMP: 2 threads"
    ok "# SKIP built without OpenMP: 3 threads"
    ok "# SKIP built without OpenMP: time.threads"
else
    check "2 threads: every file byte for byte that of 1" same_set "$TMP/t1" "$TMP/t2"
    check "3 threads: every file byte for byte that of 1" same_set "$TMP/t1" "$TMP/t3"
    # shellcheck disable=SC2086
    OMP_NUM_THREADS=1 "$SAND" run $SCENE $SET --set time.threads=2 --out "$TMP/f2" >/dev/null 2>&1
    if grep -q 'threads = 2;' "$TMP/f2/scene.cfg" && same_data "$TMP/t1" "$TMP/f2"; then
        ok "time.threads = 2: the same data as 1 thread, and the scene says 2"
    else
        not_ok "time.threads = 2: the same data as 1 thread, and the scene says 2"
    fi
fi
# The scene's own force-driven wall (integrated beside the grains) on 2 threads.
if [ -n "${OPENMP_CFLAGS:-}" ]; then
    for t in 1 2; do
        OMP_NUM_THREADS=$t "$SAND" run $SCENE --set geometry.nx=6 --set geometry.ny=6 --set geometry.nz=6 \
            --set time.duration=2e-8 --quiet --out "$TMP/d$t" >/dev/null 2>&1
    done
    check "a force-driven wall: 2 threads byte for byte 1" same_set "$TMP/d1" "$TMP/d2"
else
    ok "# SKIP built without OpenMP: a force-driven wall"
fi
# The comparison sees a difference of one part in 1e12 in the wall speed.
# shellcheck disable=SC2086
OMP_NUM_THREADS=1 "$SAND" run $SCENE $SET --set walls[0].speed=500.0000000005 --out "$TMP/p" >/dev/null 2>&1
if same_data "$TMP/t1" "$TMP/p"; then not_ok "a run perturbed by 1e-12 differs"; else ok "a run perturbed by 1e-12 differs"; fi
test "$failed" -eq 0
