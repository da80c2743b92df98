#!/usr/bin/env bash
# Speed against error of the two time integrators (docs/performance.md, "The
# Bogacki–Shampine pair"): each deck run by `regress` (its truths) on one
# thread for each err_tol and both time_integrator values, alternating.
#
#   scripts/integrators.sh OUT "shock sod2d noh sedov3d" "1e-3 1e-4 1e-5" [LINE]
#
# LINE (optional) is one more deck line, e.g. "max_cou_mult = 1.0". Per run
# one line on stdout: deck, integrator, err_tol, steps, retries, evaluations
# (1 + 3 × (steps + retries): no event of these decks makes the rates stale),
# wall and CPU seconds, the load average at the start, the final Echeck % and
# regress's figures; the tables and runs stay in OUT.
set -euo pipefail
cd "$(dirname "$0")/.."
out=$1 decks=$2 tols=$3 extra=${4:-}
cargo build --release --quiet --bin regress
regress=$PWD/target/release/regress
for deck in $decks; do
    for tol in $tols; do
        for integ in rkf23 bs32; do
            tag=${integ}_$tol
            mkdir -p "$out/decks/$tag" "$out/runs/$tag"
            sed -e '/^ *err_tol *=/d' \
                -e "s/^\( *\)max_time = .*/&\n\1err_tol = $tol\n\1time_integrator = $integ${extra:+\n\1$extra}/" \
                "inputs/$deck.inp" > "$out/decks/$tag/$deck.inp"
            load=$(cut -d' ' -f1 /proc/loadavg)
            times=$( { RAYON_NUM_THREADS=1 /usr/bin/time -f "%e %U" "$regress" --only "$deck" \
                --inputs "$out/decks/$tag" --work "$out/runs/$tag" > "$out/runs/$tag/$deck.table"; } 2>&1 | tail -1)
            st=$out/runs/$tag/$deck/status_final.txt
            steps=$(awk '$1 == "step" {print $3}' "$st")
            retries=$(awk '$1 == "retries" {print $3}' "$st")
            echeck=$(awk '$1 == "Echeck_percent" {print $3}' "$st")
            figures=$(grep '^| ' "$out/runs/$tag/$deck.table" | grep -v '^| deck \|^|---' |
                awk -F'|' '{printf "%s=%s;", $3, $4}')
            echo "$deck $integ $tol steps $steps retries $retries evaluations $((1 + 3 * (steps + retries))) wall_cpu $times load $load echeck $echeck :: $figures"
        done
    done
done
