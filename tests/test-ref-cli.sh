#!/bin/sh
# test-ref-cli.sh — sand-ref's command line: bad input of each kind gives
# exit status 2 and one line naming the option; good input works.
REF=${top_builddir:-.}/sand-ref
n=0
fail=0
echo "1..26"
ok() { n=$((n + 1)); if [ "$1" = 0 ]; then echo "ok $n - $2"; else echo "not ok $n - $2"; fail=1; fi; }

# expect_bad NAME-IN-MESSAGE ARGS...: exit 2, one stderr line containing NAME, no stdout.
expect_bad() {
    want=$1; shift
    out=$("$REF" "$@" 2>/tmp/sand-ref-err.$$); st=$?
    err=$(cat /tmp/sand-ref-err.$$)
    lines=$(printf '%s\n' "$err" | wc -l)
    case "$err" in *"$want"*) named=0 ;; *) named=1 ;; esac
    [ $st -eq 2 ] && [ $named -eq 0 ] && [ "$lines" -eq 1 ] && [ -z "$out" ]
    ok $? "sand-ref $* -> exit 2 naming '$want' (got $st: $err)"
}

expect_bad "MODE" bounce --v 10
expect_bad "MODE"
expect_bad "--material" collide --v 10 --material marble
expect_bad "--r1" collide --v 10 --r1 -1e-4
expect_bad "--r2" collide --v 10 --r2 0
expect_bad "--v" collide --v -5
expect_bad "--v" collide
expect_bad "--v" collide --v abc
expect_bad "--rtol" collide --v 10 --rtol 1e-20
expect_bad "--rtol" collide --v 10 --rtol 0.5
expect_bad "--atol" collide --v 10 --atol -1
expect_bad "--E" collide --v 10 --E -3
expect_bad "--nu" collide --v 10 --nu 0.7
expect_bad "--gamma" collide --v 10 --gamma 1x
expect_bad "--t-max" collide --v 10 --t-max -1
expect_bad "--h-asp" collide --v 10 --h-asp -1e-9
expect_bad "--yield" collide --v 10 --material ice --h-asp 1e-9
expect_bad "--damp-fraction" vibrate --damp-fraction 1.5
expect_bad "--vtol" vcrit --vtol 0
expect_bad "--frobnicate" collide --v 10 --frobnicate 3
expect_bad "--format" collide --v 10 --format xml
# Fuzz regressions (tests/fuzz/fuzz-ref-cli.sh): a newline inside a value
# stays on the message's one line; a gap of 1e300 cm ran for ever.
err=$("$REF" collide --v "$(printf '1\n2')" 2>&1 >/dev/null); st=$?
[ $st -eq 2 ] && [ "$(printf '%s\n' "$err" | wc -l)" -eq 1 ] && case "$err" in *"--v: '1\x0a2'"*) true ;; *) false ;; esac
ok $? "sand-ref collide --v '1<newline>2' -> exit 2, one line (got $st: $err)"
err=$(timeout 60 "$REF" collide --v 50 --gap 1e300 2>&1 >/dev/null); st=$?
case "$err" in *--gap*"at most 10 cm"*) named=0 ;; *) named=1 ;; esac
[ $st -eq 2 ] && [ $named -eq 0 ]; ok $? "sand-ref collide --v 50 --gap 1e300 -> exit 2 naming '--gap' (got $st: $err)"

"$REF" --help | grep -q -- "--damp-fraction" ; ok $? "--help documents the options"
out=$("$REF" collide --v 30 --format kv); st=$?
echo "$out" | grep -q '^outcome=bounce$'; ok $(( st + $? )) "collide --v 30 --format kv: outcome=bounce"
tmp=/tmp/sand-ref-out.$$
"$REF" restitution --n 3 --out "$tmp" && [ "$(grep -c 'bounce\|stick' "$tmp")" -eq 3 ]
ok $? "restitution --out writes the CSV (3 rows)"
rm -f "$tmp" /tmp/sand-ref-err.$$
exit $fail
