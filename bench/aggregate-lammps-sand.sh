#!/bin/sh
# aggregate-lammps-sand.sh — the overhead of sand's contact law inside
# LAMMPS (issue 16): ns per grain-step for the benchmark aggregate (PCA,
# 0.6 um silica, every channel on, dt = period/50) in sand (bench-sand,
# one thread), LAMMPS's pair_style granular (aggregate.lmp, one rank) and
# sand-lammps (aggregate-sand.lmp) on 1 and 2 MPI ranks; the median of RUNS
# runs each, alternated, and the ratios measured in this one run.
# Environment: top_builddir, top_srcdir, LMP, BENCH_RUNS (default 3),
# BENCH_LAMMPS_SAND_SIZES (default 20000), MPIRUN (default mpirun).
set -e
top_builddir=${top_builddir:-.}
top_srcdir=${top_srcdir:-.}
[ "${LMP:-no}" != no ] || LMP=$(command -v lmp || true)
RUNS=${BENCH_RUNS:-3}
SIZES=${BENCH_LAMMPS_SAND_SIZES:-20000}
MPIRUN=${MPIRUN:-mpirun}
SEED=1
datagen=$top_builddir/bench/lammps-data
sand=$top_builddir/bench/bench-sand
sl=$top_builddir/lammps/sand-lammps
for p in "$datagen" "$sand" "$sl"; do
    [ -x "$p" ] || { echo "aggregate-lammps-sand.sh: $p is not built (run make bench)" >&2; exit 1; }
done
work=$(mktemp -d "${TMPDIR:-/tmp}/sand-bench-ls.XXXXXX")
trap 'rm -rf "$work"' EXIT INT TERM
median() { sort -g | awk '{a[NR] = $1} END {if (NR == 0) exit 1; m = int((NR + 1) / 2); print (NR % 2) ? a[m] : (a[m] + a[m + 1]) / 2}'; }
kv() { sed -n "s/^$1=//p" "$2"; }
loop_ns() { awk -v n="$1" -v s="$2" '/^Loop time of/ {printf "%.6g\n", $4 * 1e9 / (n * s)}' "$3"; }
OMP_NUM_THREADS=1
export OMP_NUM_THREADS

echo "PCA aggregate of 0.6 um silica, every channel on, dt = period/50; median of $RUNS runs"
printf '%8s %6s %10s %10s %12s %12s %14s %14s\n' grains steps 'sand' 'granular' 'sand-lmp x1' 'sand-lmp x2' \
    'x1/sand' 'x1/granular'
for n in $SIZES; do
    steps=$(( 4000000 / n ))
    [ "$steps" -ge 50 ] || steps=50
    "$datagen" "$n" "$SEED" "$work/agg.data" > "$work/scene.kv"
    dt=$(kv dt "$work/scene.kv"); skin=$(kv skin "$work/scene.kv"); r=$(kv radius "$work/scene.kv")
    : > "$work/s.t"; : > "$work/g.t"; : > "$work/l1.t"; : > "$work/l2.t"
    i=0
    while [ "$i" -lt "$RUNS" ]; do
        "$sand" "$n" "$SEED" "$steps" > "$work/sand.kv"
        kv ns_per_grain_step "$work/sand.kv" >> "$work/s.t"
        if [ -n "$LMP" ]; then
            "$LMP" -in "$top_srcdir/bench/aggregate.lmp" -log "$work/g.log" -screen none -nocite \
                -var data "$work/agg.data" -var steps "$steps" -var dt "$dt" -var skin "$skin" \
                -var E "$(kv E "$work/scene.kv")" -var nu "$(kv nu "$work/scene.kv")" \
                -var gamma "$(kv gamma "$work/scene.kv")" -var kroll "$(kv k_roll "$work/scene.kv")"
            loop_ns "$n" "$steps" "$work/g.log" >> "$work/g.t"
        fi
        for np in 1 2; do
            "$MPIRUN" --allow-run-as-root --oversubscribe -np "$np" "$sl" -in "$top_srcdir/bench/aggregate-sand.lmp" \
                -log "$work/l$np.log" -screen none -nocite -var data "$work/agg.data" -var steps "$steps" \
                -var dt "$dt" -var skin "$skin" -var radius "$r" -var law "$top_srcdir/bench/aggregate-sand.cfg" \
                || { echo "aggregate-lammps-sand.sh: sand-lammps failed:" >&2; tail -3 "$work/l$np.log" >&2; exit 1; }
            loop_ns "$n" "$steps" "$work/l$np.log" >> "$work/l$np.t"
        done
        i=$((i + 1))
    done
    ts=$(median < "$work/s.t"); t1=$(median < "$work/l1.t"); t2=$(median < "$work/l2.t")
    tg=n/a; [ -s "$work/g.t" ] && tg=$(median < "$work/g.t")
    printf '%8s %6s %10.1f %10s %12.1f %12.1f %14s %14s\n' "$n" "$steps" "$ts" "$tg" "$t1" "$t2" \
        "$(awk -v a="$t1" -v b="$ts" 'BEGIN {printf "%.2f", a / b}')" \
        "$(awk -v a="$t1" -v b="$tg" 'BEGIN {if (b + 0 > 0) printf "%.2f", a / b; else print "n/a"}')"
    echo "#   sand: $(tr '\n' ' ' < "$work/s.t")| granular: $(tr '\n' ' ' < "$work/g.t")| x1: $(tr '\n' ' ' < "$work/l1.t")| x2: $(tr '\n' ' ' < "$work/l2.t")"
done
echo "(ns per grain-step, wall clock; x2: 2 MPI ranks, the wall time of the run, so ideal scaling halves it)"
