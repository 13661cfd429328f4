#!/bin/sh
# aggregate.sh — ns per grain-step for aggregates of 0.6 um silica with
# every channel on, in sand and in LAMMPS (pair_style granular: jkr,
# mindlin, rolling sds, twisting marshall), the same scene and time step:
# ballistic aggregates (PCA, a tree: one contact per grain) and dense ones
# (simple cubic, 5.5-5.8 contacts per grain: the per-contact cost), sand on
# 1 and 2 threads beside LAMMPS on 1 and 2 MPI ranks; the median of RUNS
# runs each and the ratio, measured side by side in this one run (runs
# alternate, so a busy machine slows both sides alike). Then the cost's
# growth with N (PCA, one thread) and the peak memory per grain.
# Writes $top_builddir/results/bench.csv (whole or not at all). On a
# machine busy with other work, threads (and MPI ranks) that spin while
# they wait for each other run many times slower than one (bench/PROFILE.md);
# OMP_WAIT_POLICY=passive in the environment is passed on to sand.
# Environment: top_builddir, top_srcdir, LMP (default: lmp on PATH), MPIRUN
# (default: mpirun on PATH), BENCH_RUNS (default 3), BENCH_SIZES (default
# "2000 20000"), BENCH_KINDS (default "pca sc"), BENCH_THREADS (default
# "1 2"), BENCH_SCALING (default "1000 10000 100000"; empty: none).
set -e
top_builddir=${top_builddir:-.}
top_srcdir=${top_srcdir:-.}
[ "${LMP:-no}" != no ] || LMP=$(command -v lmp || true)
[ -n "${MPIRUN:-}" ] || MPIRUN=$(command -v mpirun || true)
RUNS=${BENCH_RUNS:-3}
SIZES=${BENCH_SIZES:-"2000 20000"}
KINDS=${BENCH_KINDS:-"pca sc"}
THREADS=${BENCH_THREADS:-"1 2"}
SCALING=${BENCH_SCALING-"1000 10000 100000"}
SEED=1
datagen=$top_builddir/bench/lammps-data
sand=$top_builddir/bench/bench-sand
input=$top_srcdir/bench/aggregate.lmp
for p in "$datagen" "$sand"; do
    [ -x "$p" ] || { echo "aggregate.sh: $p is not built (run make bench)" >&2; exit 1; }
done
work=$(mktemp -d "${TMPDIR:-/tmp}/sand-bench.XXXXXX")
trap 'rm -rf "$work"' EXIT INT TERM
mkdir -p "$top_builddir/results"
csv=$top_builddir/results/bench.csv
nproc=$(nproc 2>/dev/null || echo 1)
date=$(date -u +%Y-%m-%dT%H:%MZ)

median() { sort -g | awk '{a[NR] = $1} END {if (NR == 0) exit 1; m = int((NR + 1) / 2); print (NR % 2) ? a[m] : (a[m] + a[m + 1]) / 2}'; }
kv() { sed -n "s/^$1=//p" "$2"; }

if [ -n "$LMP" ]; then
    lver=$("$LMP" -h 2>/dev/null | sed -n 's/^Large-scale Atomic.Molecular Massively Parallel Simulator - //p' | head -1)
else
    lver="not found"
fi
# LAMMPS on R ranks: its loop time per grain-step, appended to file $1.
lammps() { # lammps FILE RANKS N STEPS
    out=$1 ranks=$2 n=$3 steps=$4
    if [ "$ranks" -gt 1 ]; then
        [ -n "$MPIRUN" ] || return 0
        set -- "$MPIRUN" --allow-run-as-root --oversubscribe -np "$ranks" "$LMP"
    else
        set -- "$LMP"
    fi
    OMP_NUM_THREADS=1 "$@" -in "$input" -log "$work/lmp.log" -screen none -nocite \
        -var data "$work/agg.data" -var steps "$steps" \
        -var dt "$(kv dt "$work/scene.kv")" -var skin "$(kv skin "$work/scene.kv")" \
        -var E "$(kv E "$work/scene.kv")" -var nu "$(kv nu "$work/scene.kv")" \
        -var gamma "$(kv gamma "$work/scene.kv")" -var kroll "$(kv k_roll "$work/scene.kv")" \
        >/dev/null 2>&1 || { echo "aggregate.sh: LAMMPS failed, see its log:" >&2; tail -5 "$work/lmp.log" >&2; exit 1; }
    awk -v n="$n" -v s="$steps" '/^Loop time of/ {printf "%.6g\n", $4 * 1e9 / (n * s)}' "$work/lmp.log" >> "$out"
}

echo "aggregates of 0.6 um silica, every channel on, dt = period/50; sand: bench-sand (threads),"
echo "LAMMPS $lver: $input (loop time, MPI ranks); median of $RUNS runs; $nproc cores"
echo "system,grains,contacts,threads,sand_ns_per_grain_step,lammps_ns_per_grain_step,lammps_over_sand,peak_rss_kb,date,nproc,vcpu_alone_ns,vcpu_together_ns" > "$work/bench.csv"
# Each vCPU's own speed just before a row on several threads: one thread of
# the 20,000-grain PCA aggregate pinned to each (taskset), in turn (alone)
# and on all at once (together), ns per grain-step joined by '/'. On this
# shared host two threads ran 1.85-1.99x in some minutes and 1.4-1.5x in
# others; one vCPU was slow alone in one such spell, in another neither
# was, alone or together (bench/PROFILE.md): the columns tell them apart.
vcpu() { OMP_NUM_THREADS=1 taskset -c "$1" "$sand" 20000 "$SEED" 100 pca 1 2>/dev/null | sed -n 's/^ns_per_grain_step=//p'; }
vcpus() { # vcpus alone|together
    command -v taskset >/dev/null 2>&1 || return 0
    c=0
    while [ "$c" -lt "$nproc" ]; do
        if [ "$1" = alone ]; then vcpu "$c" > "$work/vcpu.$c"; else vcpu "$c" > "$work/vcpu.$c" & fi
        c=$((c + 1))
    done
    wait
    c=0 out=
    while [ "$c" -lt "$nproc" ]; do
        v=$(cat "$work/vcpu.$c"); out=${out:+$out/}${v:-n/a}
        c=$((c + 1))
    done
    echo "$out"
}
printf '%-6s %7s %8s %7s %6s %14s %16s %11s\n' system grains contacts threads steps 'sand ns/g-step' 'LAMMPS ns/g-step' LAMMPS/sand
row() { # row KIND N THREADS STEPS: runs sand (and LAMMPS on as many ranks), prints and records
    kind=$1 n=$2 th=$3 steps=$4
    i=0; : > "$work/sand.t"; : > "$work/lmp.t"
    va=; vt=; [ "$th" -le 1 ] || { va=$(vcpus alone); vt=$(vcpus together); }
    while [ "$i" -lt "$RUNS" ]; do
        OMP_NUM_THREADS=$th "$sand" "$n" "$SEED" "$steps" "$kind" "$th" > "$work/sand.kv"
        kv ns_per_grain_step "$work/sand.kv" >> "$work/sand.t"
        [ -z "$LMP" ] || [ "$5" = nolammps ] || lammps "$work/lmp.t" "$th" "$n" "$steps"
        i=$((i + 1))
    done
    ts=$(median < "$work/sand.t")
    if [ -s "$work/lmp.t" ]; then
        tl=$(median < "$work/lmp.t")
        ratio=$(awk -v a="$tl" -v b="$ts" 'BEGIN {printf "%.2f", a / b}')
    else
        tl=; ratio=
    fi
    nn=$(kv n "$work/sand.kv"); nc=$(kv contacts "$work/sand.kv"); rss=$(kv peak_rss_kb "$work/sand.kv")
    printf '%-6s %7s %8s %7s %6s %14.1f %16s %11s\n' "$kind" "$nn" "$nc" "$th" "$steps" "$ts" "${tl:-n/a}" "${ratio:-n/a}"
    echo "#   sand runs: $(tr '\n' ' ' < "$work/sand.t")| LAMMPS runs: $(tr '\n' ' ' < "$work/lmp.t")| energy drift $(kv energy_rel_drift "$work/sand.kv"), peak RSS $rss kB${va:+; each vCPU, one thread pinned: alone $va, together $vt}"
    echo "$kind,$nn,$nc,$th,$ts,$tl,$ratio,$rss,$date,$nproc,$va,$vt" >> "$work/bench.csv"
}
for kind in $KINDS; do
    for n in $SIZES; do
        # about 4e6 grain-steps per run: ~1 s per run on either side
        steps=$(( 4000000 / n ))
        [ "$steps" -ge 50 ] || steps=50
        "$datagen" "$n" "$SEED" "$work/agg.data" "$kind" > "$work/scene.kv"
        for th in $THREADS; do row "$kind" "$n" "$th" "$steps"; done
    done
done
if [ -n "$SCALING" ]; then
    echo "cost against N: PCA, one thread (sand alone)"
    for n in $SCALING; do
        steps=$(( 4000000 / n ))
        [ "$steps" -ge 20 ] || steps=20
        row pca "$n" 1 "$steps" nolammps
    done
fi
mv "$work/bench.csv" "$csv.tmp" && mv "$csv.tmp" "$csv"
echo "(LAMMPS/sand > 1: sand is faster; threads = sand's threads = LAMMPS's ranks; written: $csv)"
