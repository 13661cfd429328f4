#!/bin/sh
# test-compress-periodic.sh — the cake that repeats across the walls' axis
# (scenes/cake-compress-periodic.cfg): its compression.csv takes S as the
# box's cross-section, phi over the whole slab between the planes (its
# error: against the slab a grain radius in from each), A/A0 = 1; its
# first window's phi is the grains' volume
# over S times the gap, counted from the first frame (10 steps earlier:
# the grains move < 1e-8 cm, and the planes' contact lenses are < 1e-5 of
# a grain: phi to 1e-4); and the scene's own rules refuse a box that is
# not the deposit's square, a slab without a periodic box, a cylinder in
# one, and a slab in a fitted box.
set -u
NAME=compress-periodic
. "${top_srcdir:-.}/tests/tap.sh"
echo "1..8"
O="$TMP/p"
"$SAND" run cake-compress-periodic --set time.duration=3e-6 --out "$O" --quiet >/dev/null 2>"$TMP/e"; rc=$?
check "cake-compress-periodic runs (exit $rc: $(head -c 100 "$TMP/e"))" test "$rc" -eq 0
C="$O/compression.csv"
# the columns by name, the first row
first() { grep -v '^#' "$C" | awk -F, -v want="$1" 'NR == 1 { for (k = 1; k <= NF; k++) if ($k == want) c = k } NR == 2 { print $c }'; }
L=$(sed -n 's/^  *length_x = \([0-9.e+-]*\);.*/\1/p' "$O/scene.cfg")
h=$(first height_cm)
phi=$(first filling_factor)
# the first frame: count, radii (column 2) -> phi = sum 4/3 pi r^3 / (L^2 h)
want=$(awk -v L="$L" -v h="$h" 'NR == 1 { n = $1 } NR > 2 && NR <= n + 2 { v += 4.18879020478639 * $2 * $2 * $2 }
        NR == n + 2 { printf "%.10g\n", v / (L * L * h); exit }' "$O/frames.xyz")
check "phi of the whole slab: the first window's $phi, the first frame's grains over S h $want (L = $L cm, h = $h cm)" \
    awk -v a="$phi" -v b="$want" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(a > 0.1 && d < 1e-4 * b) }'
# the slab a radius in from each plane, from the same frame
r=$(awk 'NR == 3 { print $2; exit }' "$O/frames.xyz")
lo=$(awk -v r="$r" 'NR == 1 { n = $1 } NR > 2 && NR <= n + 2 { z = $5 - $2; if (NR == 3 || z < m) m = z } NR == n + 2 { printf "%.17g\n", m; exit }' "$O/frames.xyz")
err=$(first filling_factor_err)
inner=$(awk -v L="$L" -v h="$h" -v r="$r" -v lo="$lo" 'function cap(r, a, b) { if (a < -r) a = -r; if (b > r) b = r; return b > a ? 3.14159265358979 * (r * r * (b - a) - (b * b * b - a * a * a) / 3) : 0 }
        NR == 1 { n = $1 } NR > 2 && NR <= n + 2 { z[NR] = $5; rr[NR] = $2 }
        NR == n + 2 { for (k in z) v += cap(rr[k], lo + r - z[k], lo + h - r - z[k]); printf "%.10g\n", v / (L * L * (h - 2 * r)); exit }' "$O/frames.xyz")
check "its error: against the slab a grain radius in from each plane, $err; the first frame's $phi - $inner (the fixed plane at the lowest grain's surface)" \
    awk -v a="$phi" -v b="$inner" -v e="$err" 'BEGIN { d = a - b; if (d < 0) d = -d; x = d - e; if (x < 0) x = -x; exit !(e > 0.005 && x < 2e-4 * a) }'
check "area_ratio 1 in every row; pressure = 0.1 force / L^2 (S = the box's)" \
    sh -c "grep -v '^#' '$C' | awk -F, -v L='$L' 'NR == 1 { for (k = 1; k <= NF; k++) c[\$k] = k; next }
        { p = 0.1 * \$c[\"force_dyn\"] / (L * L); d = p - \$c[\"pressure_Pa\"]; if (d < 0) d = -d
          if (\$c[\"area_ratio\"] != 1 || d > 1e-9 * (p < 0 ? -p : p) + 1e-12) bad++ }
        END { exit !(NR > 10 && bad == 0) }'"
"$SAND" run cake-compress-periodic --set box.length_x=12e-4 --out "$TMP/bad" --quiet >/dev/null 2>"$TMP/e"; rc=$?
check "a box not the deposit's square: exit $rc, the field named ($(head -c 160 "$TMP/e"))" \
    sh -c "test $rc -ne 0 && grep -q \"field 'box.length_x'\" '$TMP/e' && grep -q 'expected box.length_x = geometry.side' '$TMP/e' && test ! -e '$TMP/bad/compression.csv'"
"$SAND" run cake-compress-rbd --set geometry.cut_diameter=0 --out "$TMP/bad2" --quiet >/dev/null 2>"$TMP/e"; rc=$?
check "a slab cut (cut_height alone) without a periodic box: exit $rc, the field named ($(head -c 160 "$TMP/e"))" \
    sh -c "test $rc -ne 0 && grep -q \"field 'geometry.cut_diameter'\" '$TMP/e' && grep -q 'only in a box periodic along x and y' '$TMP/e'"
"$SAND" run cake-compress-periodic --set geometry.cut_diameter=6e-4 --out "$TMP/bad4" --quiet >/dev/null 2>"$TMP/e"; rc=$?
check "a cylinder cut in a box periodic along x and y: exit $rc, the field named ($(head -c 160 "$TMP/e"))" \
    sh -c "test $rc -eq 2 && grep -q \"field 'geometry.cut_diameter'\" '$TMP/e' && grep -q 'would not fill' '$TMP/e'"
printf 'geometry = { kind = "pca"; n = 50; radius = 6e-5; cut_height = 5e-4; };\nbox = { periodic = [ "x", "y" ]; fit = true; };\ntime = { duration = 1e-8; };\n' >"$TMP/fit.cfg"
"$SAND" run "$TMP/fit.cfg" --out "$TMP/bad3" --quiet >/dev/null 2>"$TMP/e"; rc=$?
check "a slab cut in a fitted box: exit $rc, the field named ($(head -c 160 "$TMP/e"))" \
    sh -c "test $rc -eq 2 && grep -q \"field 'box.fit'\" '$TMP/e'"
test "$failed" -eq 0
