#!/usr/bin/env bash
# Regenerate the shock-tube speed-against-error table of docs/validation.md:
# inputs/shock.inp (manual §4.1) at N ∈ {200,400,800,1600} × err_tol ∈
# {1e-3,1e-4,1e-5}, each run by the release binary, then compared with the
# exact Riemann solution by examples/shock_exact.rs.
#
# Usage (from anywhere): scripts/validation_table.sh [WORKDIR]
# WORKDIR (default: a fresh mktemp folder) keeps every run's dumps; the N=500,
# err_tol 1e-4 run for the figure is kept in WORKDIR/fig (see plot_shock.py).
# Prints a Markdown table on stdout.
set -euo pipefail

root=$(cd "$(dirname "$0")/.." && pwd)
work=${1:-$(mktemp -d)}
mkdir -p "$work"
cargo build --release --quiet --manifest-path "$root/Cargo.toml" --bin sphc --example shock_exact
sphc="$root/target/release/sphc"
cmp="$root/target/release/examples/shock_exact"
deck="$root/inputs/shock.inp"
grep -q 'nparticles = 500' "$deck" && grep -q 'err_tol = 1.e-4' "$deck" ||
    { echo "inputs/shock.inp changed: update the sed edits below" >&2; exit 1; }

# run N TOL DIR: one run of the deck with nparticles = N and err_tol = TOL.
run() {
    local n=$1 tol=$2 dir=$3
    rm -rf "$dir" && mkdir -p "$dir"
    sed -e "s/nparticles = 500/nparticles = $n/" -e "s/err_tol = 1.e-4/err_tol = $tol/" \
        "$deck" >"$dir/shock.inp"
    local t0 t1
    t0=$(date +%s.%N)
    (cd "$dir" && "$sphc" i shock.inp >screen.txt)
    t1=$(date +%s.%N)
    echo "$t0 $t1" >"$dir/wall.txt"
}

# status KEY DIR: a value of status_final.txt
status() { sed -n "s/^$1 = //p" "$2/status_final.txt"; }

echo "| N | err_tol | L1(ρ) g/cc | L1(u) cm/s | L1(p) dyn/cm² | KE err % | Echeck % | steps | retries | wall s | total s | io s | grind s/(particle·step) |"
echo "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
for n in 200 400 800 1600; do
    for tol in 1e-3 1e-4 1e-5; do
        dir="$work/n${n}_tol${tol}"
        run "$n" "$tol" "$dir"
        read -r _ _ l1r l1u l1p _ _ keerr < <("$cmp" "$dir/s.15")
        steps=$(status step "$dir")
        retries=$(status retries "$dir")
        echk=$(status Echeck_percent "$dir")
        total=$(sed -n 's/.*total time = *\([0-9.eE+-]*\) s.*/\1/p' "$dir/screen.txt")
        io=$(sed -n 's/^ *io *= *\([0-9.eE+-]*\) s.*/\1/p' "$dir/screen.txt")
        read -r t0 t1 <"$dir/wall.txt"
        awk -v n="$n" -v tol="$tol" -v l1r="$l1r" -v l1u="$l1u" -v l1p="$l1p" \
            -v ke="$keerr" -v e="$echk" -v s="$steps" -v r="$retries" \
            -v t0="$t0" -v t1="$t1" -v tot="$total" -v io="$io" 'BEGIN {
            printf "| %d | %s | %.3e | %.0f | %.3e | %+.3f | %+.1e | %d | %d | %.2f | %.2f | %.2f | %.2e |\n",
                n, tol, l1r, l1u, l1p, ke, e, s, r, t1 - t0, tot, io, tot / (s * n) }'
    done
done
run 500 1e-4 "$work/fig"
"$cmp" "$work/fig/s.15" --profile "$work/fig/exact.txt" >/dev/null
echo
echo "machine: $(nproc) cores, $(sed -n 's/^model name[^:]*: //p' /proc/cpuinfo | head -1); load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "runs kept in $work"
