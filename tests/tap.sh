# tap.sh — the TAP helpers of the sand run test scripts, sourced after
# NAME is set: a scratch directory $TMP removed at exit, ok / not_ok /
# check, and wait_for. The script prints its plan and ends with
# test "$failed" -eq 0.
: "${top_srcdir:=.}" "${top_builddir:=.}" "${PYTHON:=false}"
SAND="$top_builddir/src/sand"
TMP=$(mktemp -d "${TMPDIR:-/tmp}/sand-test-$NAME-XXXXXX") || exit 99
trap 'rm -rf "$TMP"' EXIT
n=0
failed=0
ok() { n=$((n + 1)); echo "ok $n - $1"; }
not_ok() { n=$((n + 1)); failed=$((failed + 1)); echo "not ok $n - $1"; }
check() { # check DESCRIPTION COMMAND...
    d=$1; shift
    if "$@"; then ok "$d"; else not_ok "$d"; fi
}
# Wait (at most $3 s, default 20) until path $1 exists (a file: not empty),
# or process $2 ends.
wait_for() {
    i=0
    while [ ! -s "$1" ] && [ ! -d "$1" ] && kill -0 "$2" 2>/dev/null && [ $i -lt $((${3:-20} * 20)) ]; do
        sleep 0.05
        i=$((i + 1))
    done
}
# Wait (at most 20 s) until process $1 catches signal number $2 (Linux:
# /proc/PID/status, SigCgt; elsewhere 0.3 s): a signal sent sooner, while
# a loaded machine still starts the program, kills it unhandled.
wait_caught() {
    if [ -r "/proc/$1/status" ]; then
        i=0
        while kill -0 "$1" 2>/dev/null && [ $i -lt 400 ]; do
            m=$(sed -n 's/^SigCgt:[[:space:]]*//p' "/proc/$1/status" 2>/dev/null)
            [ -n "$m" ] && [ $(( (0x$m >> ($2 - 1)) & 1 )) -eq 1 ] && return 0
            sleep 0.05
            i=$((i + 1))
        done
    else
        sleep 0.3
    fi
}
