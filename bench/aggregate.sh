#!/bin/sh
# aggregate.sh — ns per grain-step for ballistic aggregates (PCA) of 2,000
# and 20,000 grains of 0.6 um silica with every channel on, in sand and in
# LAMMPS (pair_style granular: jkr, mindlin, rolling sds, twisting marshall)
# on one core, the same scene and time step; the median of RUNS runs each
# and the ratio, measured in this one run.
# Environment: top_builddir, top_srcdir, LMP (default: lmp on PATH),
# BENCH_RUNS (default 5), BENCH_SIZES (default "2000 20000").
set -e
top_builddir=${top_builddir:-.}
top_srcdir=${top_srcdir:-.}
[ "${LMP:-no}" != no ] || LMP=$(command -v lmp || true)
RUNS=${BENCH_RUNS:-5}
SIZES=${BENCH_SIZES:-"2000 20000"}
SEED=1
datagen=$top_builddir/bench/lammps-data
sand=$top_builddir/bench/bench-sand
input=$top_srcdir/bench/aggregate.lmp
for p in "$datagen" "$sand"; do
    [ -x "$p" ] || { echo "aggregate.sh: $p is not built (run make bench)" >&2; exit 1; }
done
work=$(mktemp -d "${TMPDIR:-/tmp}/sand-bench.XXXXXX")
trap 'rm -rf "$work"' EXIT INT TERM

median() { sort -g | awk '{a[NR] = $1} END {if (NR == 0) exit 1; m = int((NR + 1) / 2); print (NR % 2) ? a[m] : (a[m] + a[m + 1]) / 2}'; }
minimum() { sort -g | head -1; }
kv() { sed -n "s/^$1=//p" "$2"; }

# one core for both: no OpenMP threads, one MPI rank, no accelerator suffix
OMP_NUM_THREADS=1
export OMP_NUM_THREADS

if [ -n "$LMP" ]; then
    lver=$("$LMP" -h 2>/dev/null | sed -n 's/^Large-scale Atomic.Molecular Massively Parallel Simulator - //p' | head -1)
else
    lver="not found"
fi
echo "PCA aggregate of 0.6 um silica, every channel on, dt = period/50, one core"
echo "sand: bench-sand; LAMMPS $lver: $input (loop time); median of $RUNS runs"
printf '%8s %7s %16s %16s %14s\n' grains steps 'sand ns/g-step' 'LAMMPS ns/g-step' 'LAMMPS/sand'
for n in $SIZES; do
    # about 4e6 grain-steps per run: ~1 s per run on either side
    steps=$(( 4000000 / n ))
    [ "$steps" -ge 50 ] || steps=50
    "$datagen" "$n" "$SEED" "$work/agg.data" > "$work/scene.kv"
    i=0; : > "$work/sand.t"; : > "$work/lmp.t"
    while [ "$i" -lt "$RUNS" ]; do
        "$sand" "$n" "$SEED" "$steps" > "$work/sand.kv"
        kv ns_per_grain_step "$work/sand.kv" >> "$work/sand.t"
        if [ -n "$LMP" ]; then
            "$LMP" -in "$input" -log "$work/lmp.log" -screen none -nocite \
                -var data "$work/agg.data" -var steps "$steps" \
                -var dt "$(kv dt "$work/scene.kv")" -var skin "$(kv skin "$work/scene.kv")" \
                -var E "$(kv E "$work/scene.kv")" -var nu "$(kv nu "$work/scene.kv")" \
                -var gamma "$(kv gamma "$work/scene.kv")" -var kroll "$(kv k_roll "$work/scene.kv")" \
                || { echo "aggregate.sh: LAMMPS failed, see its log:" >&2; tail -5 "$work/lmp.log" >&2; exit 1; }
            awk -v n="$n" -v s="$steps" '/^Loop time of/ {printf "%.6g\n", $4 * 1e9 / (n * s)}' \
                "$work/lmp.log" >> "$work/lmp.t"
        fi
        i=$((i + 1))
    done
    ts=$(median < "$work/sand.t")
    if [ -s "$work/lmp.t" ]; then
        tl=$(median < "$work/lmp.t")
        ratio=$(awk -v a="$tl" -v b="$ts" 'BEGIN {printf "%.2f", a / b}')
    else
        tl=n/a; ratio=n/a
    fi
    printf '%8s %7s %16.1f %16s %14s\n' "$n" "$steps" "$ts" "$tl" "$ratio"
    echo "#   sand runs: $(tr '\n' ' ' < "$work/sand.t")(min $(minimum < "$work/sand.t")) | energy drift $(kv energy_rel_drift "$work/sand.kv"), contacts $(kv contacts "$work/sand.kv")"
    if [ -s "$work/lmp.t" ]; then
        echo "#   LAMMPS runs: $(tr '\n' ' ' < "$work/lmp.t")(min $(minimum < "$work/lmp.t"))"
    fi
done
echo "(LAMMPS/sand > 1: sand is faster; runs alternate sand/LAMMPS, so a busy machine slows both)"
