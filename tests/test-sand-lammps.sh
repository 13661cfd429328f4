#!/bin/sh
# test-sand-lammps.sh — sand-lammps (issue 16) in a few seconds: an oblique
# pair with every channel on, exported by sand export-lammps, runs on 1
# and 2 MPI ranks and ends with sand run's energy terms (to round-off:
# the same law in the same order); the export refuses a plane. Skipped
# when configure did not build sand-lammps. (The full comparison, chains
# and a 2,000-grain aggregate, is make validate's lammps-sand-* rows.)
NAME=sand-lammps
. "$top_srcdir/tests/tap.sh"
SL="$top_builddir/lammps/sand-lammps"
[ -x "$SL" ] || { echo "1..0 # SKIP sand-lammps not built (configure's summary says why)"; exit 0; }
MPIRUN=${MPIRUN:-mpirun}
# Under --enable-sanitize: OpenMPI, hwloc and liblammps leave allocations at
# exit (LeakSanitizer counts 33, none in sand's code; test-contact-api
# checks the law's own); ASan's other checks stay on.
ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0"
export ASAN_OPTIONS
command -v "$MPIRUN" >/dev/null 2>&1 || { echo "1..0 # SKIP no $MPIRUN"; exit 0; }
echo "1..9"
set -- --set geometry.speed=40 --set geometry.impact=0.3e-4 --set channels.asperity.on=true \
    --set channels.asperity.h=3.3e-7 --set output.csv_interval=2.5e-7
check "sand export-lammps writes the deck, data file and scene" \
    "$SAND" export-lammps pair-equal "$TMP/l" "$@"
check "sand run of the same scene" "$SAND" run pair-equal --out "$TMP/s" --quiet "$@"
# sand run's last series row: time and the energy terms
last_sand=$(grep -v '^#' "$TMP/s/series.csv" | tail -1 | tr ',' ' ')
for np in 1 2; do
    if (cd "$TMP/l" && "$MPIRUN" --allow-run-as-root --oversubscribe -np $np "$OLDPWD/$SL" -in in.sand -var dir . \
            -log log.$np -screen none -nocite > out.$np 2>&1); then
        ok "sand-lammps runs the deck on $np rank(s)"
    else
        not_ok "sand-lammps runs the deck on $np rank(s): $(grep ERROR "$TMP/l/log.$np" | head -1)"
    fi
    # the last thermo row: step time, then the same terms in sand's order
    last_lmp=$(awk '/^ *Step /{on=1; next} /^Loop time/{on=0} on && NF > 2 {row=$0} END {print row}' "$TMP/l/log.$np")
    if echo "$last_sand | $last_lmp" | awk -F'|' '{
            ns = split($1, s, " "); nl = split($2, l, " "); worst = 0; scale = 0
            for (k = 2; k <= ns; k++) scale += (s[k] < 0 ? -s[k] : s[k])
            for (k = 2; k <= ns; k++) { d = s[k] - l[k + 1]; if (d < 0) d = -d; if (d > worst) worst = d }
            printf "# %d terms, largest difference %.3g of the energy scale %.3g erg\n", ns - 1, worst / scale, scale
            exit !(ns > 10 && worst <= 1e-12 * scale)
        }'; then
        ok "$np rank(s): every energy term is sand run's to 1e-12 of the energy scale"
    else
        not_ok "$np rank(s): the energy terms differ from sand run's"
    fi
done
# A restart halfway (write_restart, then read_restart in a new process)
# ends where the uninterrupted run does: the contacts' state, the books
# and the step's forces travel in the restart file (fix sand/contacts).
N=$(sed -n 's/^run *//p' "$TMP/l/in.sand")
H=$((N / 2))
sed "s/^run .*/run $H\nwrite_restart half.restart/" "$TMP/l/in.sand" > "$TMP/l/in.first"
{ sed -n '1,/^read_data/p' "$TMP/l/in.sand" | sed 's/^read_data.*/read_restart half.restart/'
  sed -n '/^read_data/,$p' "$TMP/l/in.sand" | sed '1d' | grep -v '^set \|^balance' | sed "s/^run .*/run $((N - H))/"
} > "$TMP/l/in.second"
for np in 1 2; do
    (cd "$TMP/l" && for d in first second; do
        "$MPIRUN" --allow-run-as-root --oversubscribe -np $np "$OLDPWD/$SL" -in in.$d -var dir . -log log.$d.$np \
            -screen none -nocite > out.$d.$np 2>&1 || exit 1; done)
    # every column but LAMMPS's time (read_restart starts it afresh)
    a=$(awk '/^ *Step /{on=1; next} /^Loop time/{on=0} on && NF > 2 {$2 = ""; row=$0} END {print row}' "$TMP/l/log.$np")
    b=$(awk '/^ *Step /{on=1; next} /^Loop time/{on=0} on && NF > 2 {$2 = ""; row=$0} END {print row}' "$TMP/l/log.second.$np")
    if [ -n "$a" ] && [ "$a" = "$b" ]; then
        ok "$np rank(s): a restart at step $H ends at the uninterrupted run's energies, digit for digit"
    else
        not_ok "$np rank(s): restart at step $H: '$b' against '$a'"
    fi
done
"$SAND" export-lammps pair-flat "$TMP/p" 2> "$TMP/p.err"; rc=$?
if [ $rc -eq 2 ] && grep -q "plane" "$TMP/p.err" && [ ! -e "$TMP/p/in.sand" ]; then
    ok "a plane is refused (exit 2, no deck): $(cat "$TMP/p.err")"
else
    not_ok "a plane is refused: exit $rc, $(cat "$TMP/p.err")"
fi
test "$failed" -eq 0
