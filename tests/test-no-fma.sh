#!/bin/sh
# test-no-fma.sh — the engine's kernels built for the baseline and for
# AVX2 (SIM_CLONES, the JKR roots' AVX2 lanes; issue 12) give the same
# bits because both round every product and sum on its own: no fused
# multiply-add anywhere in libsand (a contraction, from -ffp-contract=fast
# or an FMA target, would make the processor decide the last bits).
# Skipped without objdump or without the shared library.
set -u
NAME=no-fma
. "${top_srcdir:-.}/tests/tap.sh"
echo "1..2"
OBJDUMP=${OBJDUMP:-objdump}
la="$top_builddir/src/libsand.la"
dl=$(sed -n "s/^dlname='\(.*\)'\$/\1/p" "$la" 2>/dev/null)
lib="$top_builddir/src/.libs/$dl"
if ! command -v "$OBJDUMP" >/dev/null 2>&1 || [ -z "$dl" ] || [ ! -f "$lib" ]; then
    echo "ok 1 # SKIP no $OBJDUMP or no shared libsand"
    echo "ok 2 # SKIP no $OBJDUMP or no shared libsand"
    exit 0
fi
"$OBJDUMP" -d --no-show-raw-insn "$lib" > "$TMP/dis" 2>/dev/null
lines=$(wc -l < "$TMP/dis")
check "libsand disassembled ($lines lines)" test "$lines" -gt 1000
fma=$(grep -c -E '[[:space:]]v?f(n)?m(add|sub)(sub|add)?[0-9]*[ps][sd][[:space:]]' "$TMP/dis")
check "no fused multiply-add in libsand ($fma found)" test "$fma" -eq 0
test "$failed" -eq 0
