#!/bin/sh
# sand-calibrate's input errors: exit 2 and a message naming file:line and
# the field (or the file, when it cannot be read); --yield in dyn/cm^2.
c="${top_builddir:-.}/validation/sand-calibrate"
dir=$(mktemp -d) || exit 1
trap 'rm -rf "$dir"' EXIT
n=0
ok() { n=$((n + 1)); if [ "$1" = 0 ]; then echo "ok $n - $2"; else echo "not ok $n - $2"; fi; }
hdr='radius_um,v_crit_m_s,sigma_m_s,target,material,source'

# expect_err NAME PATTERN: the last run exited 2 and said PATTERN
expect_err() {
  grep -q -- "$2" "$dir/err"; m=$?
  [ "$rc" = 2 ] && [ "$m" = 0 ]; ok $? "$1: exit $rc, $(head -1 "$dir/err")"
}

"$c" --data "$dir/none.csv" >/dev/null 2>"$dir/err"; rc=$?
expect_err "missing file" "$dir/none.csv: No such file"

printf '%s\n0.6,1.2,0.1,flat,silica,x\n0.25,1.x9,0.4,flat,silica,x\n' "$hdr" > "$dir/num.csv"
"$c" --data "$dir/num.csv" >/dev/null 2>"$dir/err"; rc=$?
expect_err "bad number" "num.csv:3: field 'v_crit_m_s'"

printf '# comment\n%s\n0.6,1.2,-0.1,flat,silica,x\n' "$hdr" > "$dir/neg.csv"
"$c" --data "$dir/neg.csv" >/dev/null 2>"$dir/err"; rc=$?
expect_err "negative sigma" "neg.csv:3: field 'sigma_m_s'"

printf 'radius_um,v_crit_m_s,sigma_m_s,target,material,colour\n0.6,1.2,0.1,flat,silica,x\n' > "$dir/col.csv"
"$c" --data "$dir/col.csv" >/dev/null 2>"$dir/err"; rc=$?
expect_err "unknown column" "col.csv:1: .*'colour'"

printf '%s\n0.6,1.2,0.1,wall,silica,x\n' "$hdr" > "$dir/tgt.csv"
"$c" --data "$dir/tgt.csv" >/dev/null 2>"$dir/err"; rc=$?
expect_err "unknown target" "tgt.csv:2: field 'target'"

# A line longer than the reader's buffer was read as two (the second with a wrong line number).
long=$(printf '%01100d' 0)
printf '%s\n0.6,1.2,0.1,flat,silica,%s\n0.6,1.2,0.1,flat,silica,x\n' "$hdr" "$long" > "$dir/long.csv"
"$c" --data "$dir/long.csv" >/dev/null 2>"$dir/err"; rc=$?
expect_err "over-long line" "long.csv:2: line longer than"

# Fuzz regression (tests/fuzz/): a radius of 1e131 um aborted in GSL (exit 134, half a table written).
"$c" --data "${top_srcdir:-.}/tests/data/fuzz-calib-radius.csv" >"$dir/out" 2>"$dir/err"; rc=$?
expect_err "radius 1e131 um" "fuzz-calib-radius.csv:2: field 'radius_um': expected a number in \[0.001, 100000\]"
[ ! -s "$dir/out" ]; ok $? "radius 1e131 um: nothing on standard output"
"$c" --data "${top_srcdir:-.}/tests/data/fuzz-calib-tiny.csv" >"$dir/out" 2>"$dir/err"; rc=$?
expect_err "radius 6.1e-301 um" "fuzz-calib-tiny.csv:2: field 'radius_um': expected a number in \\[0.001, 100000\\]"

"$c" --yield -3 >/dev/null 2>"$dir/err"; rc=$?
expect_err "negative --yield" "option --yield"

# --yield is dyn/cm^2: the preset's 104 MPa given explicitly is the default.
"$c" > "$dir/default.out" 2>&1
"$c" --yield 1.04e9 > "$dir/cgs.out" 2>&1; rc=$?
[ "$rc" = 0 ] && diff "$dir/default.out" "$dir/cgs.out" >/dev/null
ok $? "--yield 1.04e9 (dyn/cm^2) gives the default (preset 104 MPa) output"
grep -q 'Y = 1.04e+09 dyn/cm^2 (104 MPa)' "$dir/cgs.out"; ok $? "the output prints Y in dyn/cm^2 and MPa"
"$c" --help | grep -q -- '--yield Y .*dyn/cm^2'; ok $? "--help says --yield is in dyn/cm^2"
# help2man reads the name and version from --version's first line.
"$c" --version | grep -q '^sand-calibrate (sand) [0-9][0-9.]*$'; ok $? "--version prints 'sand-calibrate (sand) VERSION'"
"${top_builddir:-.}/validation/sand-validate" --version | grep -q '^sand-validate (sand) [0-9][0-9.]*$'
ok $? "sand-validate --version prints 'sand-validate (sand) VERSION'"

# Issue 13 item 10: a binary file's bytes are not echoed to the terminal.
# Control characters and bytes that are not UTF-8 come out as \xHH (the
# scene parser's convention); UTF-8 text stays as it is.
printf '%s\n0.6,1.2,0.1,fl\033[31mat\377,silica,x\n' "$hdr" > "$dir/bin.csv"
"$c" --data "$dir/bin.csv" >/dev/null 2>"$dir/err"; rc=$?
expect_err "control bytes in a field" 'bin.csv:2: field .target.: expected flat or equal, got .fl\\x1b\[31mat\\xff.$'
# Nothing but printable ASCII and the newline (LC_ALL=C: bytes, not characters).
! LC_ALL=C grep -q '[^ -~]' "$dir/err"; ok $? "binary bytes: the message is printable ASCII"
printf '%s\n0.6,1.2,0.1,flat,sil\303\251ca,x\n' "$hdr" > "$dir/utf8.csv"
"$c" --data "$dir/utf8.csv" >/dev/null 2>"$dir/err"; rc=$?
expect_err "UTF-8 text is kept" "utf8.csv:2: field 'material': unknown material 'siléca'"
# A NUL byte hid the newline from fgets: the line was "longer than 1022 characters".
printf '%s\n0.6,1.2,0.1\000,flat,silica,x\n' "$hdr" > "$dir/nul.csv"
"$c" --data "$dir/nul.csv" >/dev/null 2>"$dir/err"; rc=$?
expect_err "a NUL byte" "nul.csv:2: column 12: a NUL byte"
# An ELF file: the program itself (libtool's, behind its wrapper script).
elf="$(dirname "$c")/.libs/$(basename "$c")"; [ -f "$elf" ] || elf=$c
head -c 4096 "$elf" > "$dir/elf.csv"
"$c" --data "$dir/elf.csv" >/dev/null 2>"$dir/err"; rc=$?
expect_err "an executable as data" "elf.csv:1: column [0-9]*: a NUL byte (not a text file?)"
"$c" --data "$dir" >/dev/null 2>"$dir/err"; rc=$?
expect_err "a directory as data" "Is a directory"

# A UTF-8 byte order mark before the header is accepted: the same output
# as without it (it was an invisible character in "column 1: expected ...").
printf '%s\n0.6,1.2,0.1,flat,silica,x\n' "$hdr" > "$dir/plain.csv"
printf '\357\273\277%s\n0.6,1.2,0.1,flat,silica,x\n' "$hdr" > "$dir/bom.csv"
"$c" --data "$dir/plain.csv" --root 1 | sed 1d > "$dir/plain.out"
"$c" --data "$dir/bom.csv" --root 1 | sed 1d > "$dir/bom.out"; rc=$?
[ $rc = 0 ] && [ -s "$dir/plain.out" ] && cmp -s "$dir/plain.out" "$dir/bom.out"
ok $? "a byte order mark before the header: exit $rc, the output of the file without it"
# Elsewhere U+FEFF is invisible: shown as \xef\xbb\xbf.
printf '%s\n0.6,1.2,0.1,\357\273\277flat,silica,x\n' "$hdr" > "$dir/bom2.csv"
"$c" --data "$dir/bom2.csv" >/dev/null 2>"$dir/err"; rc=$?
expect_err "U+FEFF inside a field" 'got .\\xef\\xbb\\xbfflat.$'

# Issue 8: the material error was formatted into its own buffer and came
# out doubled ("bad.csv:2: field 'material': bad.csv:2: field 'material': ...").
printf '%s\n0.6,1.2,0.1,flat,marble,x\n' "$hdr" > "$dir/bad.csv"
"$c" --data "$dir/bad.csv" >/dev/null 2>"$dir/err"; rc=$?
expect_err "unknown material" "^sand-calibrate: [^ ]*bad.csv:2: field 'material': unknown material 'marble'"
[ "$(grep -o "field 'material'" "$dir/err" | wc -l)" -eq 1 ]; ok $? "the material message is not doubled"
echo "1..$n"
