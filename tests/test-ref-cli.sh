#!/bin/sh
# test-ref-cli.sh — sand-ref's command line: bad input of each kind gives
# exit status 2 and one line naming the option; good input works; at the
# edges of the model and of the numbers (issue 13 item 9) it refuses with
# a reason or runs correctly, never prints nonsense with exit 0.
REF=${top_builddir:-.}/sand-ref
n=0
fail=0
tmpd=$(mktemp -d "${TMPDIR:-/tmp}/test-ref-cli-XXXXXX") || exit 99
trap 'rm -rf "$tmpd"' EXIT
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
case "$err" in *--gap*"[0, 10] cm"*) named=0 ;; *) named=1 ;; esac
[ $st -eq 2 ] && [ $named -eq 0 ]; ok $? "sand-ref collide --v 50 --gap 1e300 -> exit 2 naming '--gap' (got $st: $err)"

# Issue 13 item 9. The right option is blamed, with the range that works.
expect_bad "--r2: must lie in [1e-07, 10] cm" collide --v 10 --r2 1e-300
expect_bad "--E: must lie in [10000, 1e+14]" collide --v 10 --E 1e300
expect_bad "--damp: must lie in [0, " collide --v 10 --damp 1e300
expect_bad "--t-max: must be 0 (automatic) or lie in [1e-20" collide --v 10 --t-max 1e-300
expect_bad "--nu: must lie in [-0.9, 0.5)" collide --v 50 --nu -0.9999999999
expect_bad "--periods: the CSV would have 2e+08 rows" vibrate --csv - --periods 10000000
expect_bad "--E, --gamma, --r1, --r2: the contact is too large" collide --v 10 --E 1e4
expect_bad "--damp-periods: removing 0.5 in 1e-06 periods" vibrate --damp-fraction 0.5 --damp-periods 1e-6
# Beyond the JKR model: a compression past R/4 (1e7 cm/s on a flat gave
# e = 1.000000014 at 27 R), in each mode.
expect_bad "--v: at 1e+06 cm/s the compression passes R/4" collide --flat --v 1e6
expect_bad "--v-max: at 1e+06 cm/s the compression passes R/4" restitution --n 2 --v-min 10 --v-max 1e6
expect_bad "--amp-rel: delta0 + amplitude must lie in" vibrate --amp-rel 1e5
expect_bad "vcrit: the pair sticks at every speed up to" vcrit --h-asp 1e-3
# Repeated, ignored or contradictory options are refused, not silently resolved.
expect_bad "--v: given twice" collide --v 10 --v 20
expect_bad "--flat: given twice" collide --v 10 --flat --flat
expect_bad "--damp-periods: only with --damp-fraction" vibrate --damp-periods 3
expect_bad "--samples: only with --csv" vibrate --samples 3
expect_bad "--yield: only with --h-asp" collide --v 10 --yield 1e9
expect_bad "--amplitude: give either --amplitude or --amp-rel" vibrate --amplitude 1e-9 --amp-rel 0.1
expect_bad "--vtol: has no effect in mode collide" collide --v 10 --vtol 1e-3
expect_bad "--format: has no effect in mode restitution" restitution --format kv
expect_bad "--gap: has no effect in mode vibrate" vibrate --gap 1e-6
expect_bad "--csv: '$tmpd/x' is also the --out file" vibrate --csv "$tmpd/x" --out "$tmpd/x"
expect_bad "--out: '$tmpd/' names a directory" collide --v 30 --out "$tmpd/"

# The limit the refusal names holds: just below it the run is within R/4.
lim=$("$REF" collide --flat --v 1e6 2>&1 | sed -n 's/.*speeds up to \([0-9.e+]*\) cm\/s.*/\1/p')
v=$(awk -v l="$lim" 'BEGIN { printf "%.10g", 0.99 * l }')
dmax=$("$REF" collide --flat --v "$v" --format kv | sed -n 's/^delta_max=//p')
awk -v d="$dmax" 'BEGIN { exit !(d > 0 && d <= 0.25 * 6e-5) }'
ok $? "collide --flat at 0.99 x the named limit $lim cm/s: delta_max $dmax cm <= R/4 = 1.5e-05"

# 1e-6 cm/s over 10 cm (1e7 s of flight): the contact kept no time (time to
# turn 0 s) and a residual of 2.4e5 E_in. Its times now match the same
# impact from the default gap (test-ref-limits: to 1e-8).
kv() { "$REF" collide --format kv "$@" | sed -n "s/^$KEY=//p"; }
KEY=t_contact; t_far=$(kv --v 1e-6 --gap 10); t_near=$(kv --v 1e-6)
awk -v a="$t_far" -v b="$t_near" 'BEGIN { exit !(a > 0 && (a - b) / b < 1e-8 && (b - a) / b < 1e-8) }'
ok $? "collide --v 1e-6 --gap 10: time to turn $t_far s = $t_near s from the default gap"
KEY=E_err; e_err=$(kv --v 1e-6 --gap 10); KEY=E_scale; e_scale=$(kv --v 1e-6 --gap 10)
awk -v e="$e_err" -v s="$e_scale" 'BEGIN { exit !(e / s < 1e-6 && -e / s < 1e-6) }'
ok $? "collide --v 1e-6 --gap 10: residual $e_err erg of the largest kinetic energy $e_scale"

# A failed run: one line, what to change, and the options that led to it.
err=$("$REF" collide --v 10 --t-max 1e-12 2>&1 >/dev/null); st=$?
[ $st -eq 1 ] && [ "$(printf '%s\n' "$err" | wc -l)" -eq 1 ] &&
    case "$err" in *"(raise --t-max) [sand-ref collide --v 10 --t-max 1e-12]") true ;; *) false ;; esac
ok $? "a failed run: exit 1, one line with the advice and the options (got $st: $err)"

# --out through libsand's sand_file: complete or not at all, no temporary left.
"$REF" collide --v 30 --out "$tmpd/res.txt" && [ "$(ls -A "$tmpd")" = res.txt ] &&
    grep -q '^outcome  *bounce$' "$tmpd/res.txt"
ok $? "collide --out writes the file and leaves no temporary beside it"
"$REF" collide --v 10 --t-max 1e-12 --out "$tmpd/res.txt" 2>/dev/null
[ $? -eq 1 ] && grep -q '^outcome  *bounce$' "$tmpd/res.txt" && [ "$(ls -A "$tmpd")" = res.txt ]
ok $? "a failed run leaves the earlier --out file as it was"
# What is not a regular file is written in place, never renamed over: a
# fuzzing run's "--out /dev/full" had replaced the device with a file.
mkfifo "$tmpd/fifo" && { timeout 20 cat "$tmpd/fifo" > "$tmpd/fifo.got" & }
"$REF" collide --v 30 --out "$tmpd/fifo"; st=$?
wait
[ $st -eq 0 ] && [ -p "$tmpd/fifo" ] && grep -q '^outcome  *bounce$' "$tmpd/fifo.got"
ok $? "--out FIFO: written through, still a FIFO (exit $st)"
echo old > "$tmpd/target.txt" && ln -s target.txt "$tmpd/link"
"$REF" collide --v 30 --out "$tmpd/link" && [ -L "$tmpd/link" ] && grep -q '^outcome  *bounce$' "$tmpd/target.txt"
ok $? "--out symbolic link: its target is written, the link stays"
ln -s /dev/full "$tmpd/full"
err=$("$REF" collide --v 30 --out "$tmpd/full" 2>&1); st=$?
[ $st -eq 1 ] && [ -L "$tmpd/full" ] && [ -c /dev/full ] && case "$err" in *"No space left"*) true ;; *) false ;; esac
ok $? "--out a link to /dev/full: exit 1 with the reason, the device untouched ($err)"
rm -f "$tmpd/fifo" "$tmpd/fifo.got" "$tmpd/link" "$tmpd/target.txt" "$tmpd/full"
"$REF" vibrate --periods 2 --csv "$tmpd/v.csv" --samples 4 --out "$tmpd/v.txt" &&
    [ "$(grep -c '^[0-9]' "$tmpd/v.csv")" -ge 9 ] && grep -q '^period ' "$tmpd/v.txt"
ok $? "vibrate --csv and --out write both files"

# The corners of the material and radius bounds (nu at -0.9 and 0.4999:
# toward -1 the reduced modulus diverges): each pair is refused as
# too large for JKR (exit 2, one line) or its restitution at twice its
# v_crit is the energy balance's sqrt(1 - 1/4) (E_hyst = E_in / 4), to the
# bisection's vtol 1e-6 and the energy drift (~1e-7; test-ref-energy).
for r in 1e-7 10; do for E in 1e4 1e14; do for g in 1e-2 1e4; do for rho in 1e-3 100; do for nu in -0.9 0.4999; do
for fl in "" --flat; do
    set -- --r1 $r --E $E --gamma $g --rho $rho --nu $nu $fl
    out=$("$REF" vcrit --format kv "$@" 2>"$tmpd/err"); st=$?
    if [ $st -eq 2 ]; then
        [ "$(wc -l <"$tmpd/err")" -eq 1 ] && grep -q 'too large for the JKR model' "$tmpd/err"
        ok $? "corner $*: refused ($(cut -c1-80 "$tmpd/err"))"
        continue
    fi
    vc=$(printf '%s\n' "$out" | sed -n 's/^v_crit=//p')
    v=$(awk -v c="$vc" 'BEGIN { printf "%.15g", 2 * c }')
    if awk -v v="$v" 'BEGIN { exit !(v > 3e6) }'; then continue; fi
    e=$("$REF" collide --format kv --v "$v" "$@" | sed -n 's/^e=//p')
    awk -v e="$e" 'BEGIN { d = e / (sqrt(3) / 2) - 1; exit !(d < 1e-6 && -d < 1e-6) }'
    ok $? "corner $*: v_crit $vc cm/s, e(2 v_crit) = $e = sqrt(3)/2"
done; done; done; done; done; done

"$REF" --help | grep -q -- "--damp-fraction" ; ok $? "--help documents the options"
# help2man reads the name and version from --version's first line.
"$REF" --version | grep -q '^sand-ref (sand) [0-9][0-9.]*$'; ok $? "--version prints 'sand-ref (sand) VERSION'"
out=$("$REF" collide --v 30 --format kv); st=$?
echo "$out" | grep -q '^outcome=bounce$'; ok $(( st + $? )) "collide --v 30 --format kv: outcome=bounce"
"$REF" restitution --n 3 --out "$tmpd/r.csv" && [ "$(grep -c 'bounce\|stick' "$tmpd/r.csv")" -eq 3 ]
ok $? "restitution --out writes the CSV (3 rows)"
rm -f /tmp/sand-ref-err.$$
echo "1..$n"
exit $fail
