#!/usr/bin/env bash
# The MPI checks of issue 17 (docs/mpi.md): runs of the MPI build on 1, 2
# and 4 ranks give every file the serial build writes, byte for byte; a
# restart of a 2-rank run on 4 ranks continues bit for bit; a rank killed
# with SIGKILL leaves the dumps written before it intact, and the run
# restarts from the last complete one to the serial run's files.
#
#   scripts/mpi_check.sh            build both binaries, run every check
#
# Needs mpirun (Debian: openmpi-bin libopenmpi-dev) and libclang-dev for the
# bindings; without mpirun it prints a note and exits 0. The serial binary
# is target/release/sphc, the MPI one target/mpi/release/sphc (its own
# target folder, so neither build overwrites the other). 4 ranks on a
# 2-core machine are oversubscribed, one thread each.
set -euo pipefail
cd "$(dirname "$0")/.."

if ! command -v mpirun >/dev/null 2>&1; then
    echo "mpi_check: skipped (no mpirun: apt-get install openmpi-bin libopenmpi-dev libclang-dev)"
    exit 0
fi

cargo build --release --quiet --bin sphc
cargo build --release --quiet --features mpi --target-dir target/mpi --bin sphc
SERIAL="$PWD/target/release/sphc"
PAR="$PWD/target/mpi/release/sphc"
# Open MPI refuses root without these; oversubscribe: more ranks than cores
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_rmaps_base_oversubscribe=1
mpi() { local n=$1; shift; mpirun --oversubscribe -n "$n" "$PAR" --threads 1 -q "$@"; }

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fails=0
passes=0
pass() { passes=$((passes + 1)); echo "mpi_check: ok   $*"; }
fail() { fails=$((fails + 1)); echo "mpi_check: FAIL $*"; }

# deck NAME FILE SED...: a reduced copy of inputs/FILE in $work/NAME.inp
deck() {
    local name=$1 file=$2
    shift 2
    local args=()
    for e in "$@"; do args+=(-e "$e"); done
    # with no edits sed would take the deck's name for its script
    [ ${#args[@]} -gt 0 ] || args=(-e '')
    sed "${args[@]}" "inputs/$file" >"$work/$name.inp"
}

# same REF DIR WHAT: every file of REF is in DIR with the same bytes, and DIR
# has no file REF lacks (temporary files aside)
same() {
    local ref=$1 dir=$2 what=$3 bad=""
    for f in "$ref"/*; do
        local b
        b=$(basename "$f")
        cmp -s "$f" "$dir/$b" || bad="$bad $b"
    done
    for f in "$dir"/*; do
        local b
        b=$(basename "$f")
        case "$b" in *.tmp.*) continue ;; esac
        [ -e "$ref/$b" ] || bad="$bad +$b"
    done
    if [ -z "$bad" ]; then pass "$what ($(ls "$ref" | wc -l) files identical)"; else fail "$what: differ:$bad"; fi
}

# the decks, reduced so the whole script takes about a minute
deck sod2d sod2d.inp 's/max_time = 1.5e-6/max_time = 3.e-7/'
deck sedov3d sedov3d.inp 's/do_shell 0.02 0.24/do_shell 0.02 0.12/' 's/max_time = 1.e-8/max_time = 1.e-9/' \
    's/restart_dumps = 2/restart_dumps = 4/'
deck rotrod rotrod.inp 's|dx = 0.1/6|dx = 0.1/4|' 's/max_time = 2.0e-4/max_time = 2.0e-5/' \
    's/restart_dumps = 20/restart_dumps = 4/'

# the hydro options whose per-particle pre-passes are shared among the
# ranks too (Balsara, the shear limiter, Cullen & Dehnen's two passes) and
# the options of the other split phases (XSPH, thermal diffusion, the
# switch's rate, total_energy's combine, pstab)
deck opts1 sod2d.inp 's/max_time = 1.5e-6/max_time = 1.e-7/' \
    's/    smooth_vars = 1/    smooth_vars = 1\n    balsara\n    x_sph\n    visc_switch\n    total_energy\n    av_g1 = 0.5\n    av_g2 = 0.5/'
deck opts2 sod2d.inp 's/max_time = 1.5e-6/max_time = 1.e-7/' \
    's/    smooth_vars = 1/    smooth_vars = 1\n    visc_switch\n    visc_switch_kind = cd\n    visc_shear_limiter\n    pstab/'

# the strength decks: VSP bonds in 1D (flyer_ep) and in RZ (taylor_rz),
# the tensor form (its pass split by the lists' share) in 1D and 2D; and
# the iad gradient, whose matrices are a shared pre-pass
deck flyer flyer_ep.inp 's/max_time = 4.0e-6/max_time = 1.0e-6/'
deck flyert flyer_ep.inp 's/max_time = 4.0e-6/max_time = 1.0e-6/' \
    's/    strength_model = elas_perf_plas/    strength_model = elas_perf_plas\n    strength_form = tensor/'
deck rodt rotrod.inp 's|dx = 0.1/6|dx = 0.1/4|' 's/max_time = 2.0e-4/max_time = 2.0e-5/' \
    's/restart_dumps = 20/restart_dumps = 2/' 's/    strength_model = elastic/    strength_model = elastic\n    strength_form = tensor/'
deck taylorz taylor_rz.inp 's|dx = 0.381/8|dx = 0.381/4|' 's/max_time = 1.0e-4/max_time = 4.0e-6/' \
    's/restart_dumps = 10/restart_dumps = 2/'
deck iad sod2d.inp 's/max_time = 1.5e-6/max_time = 1.e-7/' \
    's/    smooth_vars = 1/    smooth_vars = 1\n    gradient_kind = iad\n    x_sph/'
# the bond pass's shares: fracture (spall, 1D: the scab breaks off before
# 4e-6 s, 11 fragments) and the bond ensemble in RZ (taylor_rz with
# yield_ensemble and the quiet-start decay, whose strains are gathered)
deck spall spall.inp 's/restart_dumps = 8/restart_dumps = 4/'
deck taylore taylor_rz.inp 's|dx = 0.381/8|dx = 0.381/4|' 's/max_time = 1.0e-4/max_time = 4.0e-6/' \
    's/restart_dumps = 10/restart_dumps = 2/' 's/    quiet_decay = false/    yield_ensemble = true/'

for d in sod2d sedov3d rotrod opts1 opts2 flyer flyert rodt taylorz iad spall taylore; do
    "$SERIAL" -q i "$work/$d.inp" "$work/$d-serial" >/dev/null 2>&1 || fail "$d: the serial run exited $?"
    ranks="1 2 4"
    case $d in opts* | flyert | rodt | iad | spall | taylore) ranks="2 4" ;; esac
    for n in $ranks; do
        mpi "$n" i "$work/$d.inp" "$work/$d-n$n" >/dev/null 2>"$work/$d-n$n.err" || fail "$d on $n ranks exited $?"
        # the ranks really were one run of n (not n serial copies)
        if [ "$n" -gt 1 ] && ! grep -q "MPI run on $n ranks" "$work/$d-n$n.err"; then
            fail "$d: no 'MPI run on $n ranks' from rank 0"
        fi
        same "$work/$d-serial" "$work/$d-n$n" "$d: $n ranks against the serial build"
    done
done

# stage DIR K NEW: the restart folder of dump K of DIR (docs/restart.md)
stage() {
    local from=$1 k=$2 to=$3
    mkdir -p "$to"
    cp "$from"/history "$to"/
    for j in $(seq 0 "$k"); do
        local s
        s=$(printf 's.%02d' "$j")
        for f in "$s" "$s.par" "$s.nbr"; do [ -e "$from/$f" ] && cp "$from/$f" "$to/"; done
    done
    local s
    s=$(printf 's.%02d' "$k")
    cp "$from/$s" "$to/rs"
    cp "$from/$s.par" "$to/rs.par"
    if [ -e "$from/$s.nbr" ]; then cp "$from/$s.nbr" "$to/rs.nbr"; fi
}

# restart of the 2-rank runs from dump 1 on 4 ranks: the serial run's files
for d in sod2d rotrod; do
    stage "$work/$d-n2" 1 "$work/$d-r4"
    mpi 4 r i "$work/$d.inp" "$work/$d-r4" >/dev/null 2>&1 || fail "$d restart on 4 ranks exited $?"
    rm -f "$work/$d-r4/rs" "$work/$d-r4/rs.par" "$work/$d-r4/rs.nbr"
    same "$work/$d-serial" "$work/$d-r4" "$d: 2-rank run restarted on 4 ranks from s.01"
done

# a rank killed (SIGKILL) during a 2-rank run of sod2d with ten dumps
deck kill sod2d.inp 's/max_time = 1.5e-6/max_time = 6.e-7/' 's/restart_dumps = 3/restart_dumps = 10/'
"$SERIAL" -q i "$work/kill.inp" "$work/kill-serial" >/dev/null 2>&1
mkdir -p "$work/kill-n2"
mpi 2 i "$work/kill.inp" "$work/kill-n2" >/dev/null 2>&1 &
launcher=$!
victim=""
for _ in $(seq 1 1800); do
    if [ -e "$work/kill-n2/s.03.par" ]; then
        # the process of rank 1 (Open MPI puts the rank in its environment)
        for d in /proc/[0-9]*; do
            tr '\0' ' ' <"$d/cmdline" 2>/dev/null | grep -q "^$PAR " || continue
            if tr '\0' '\n' <"$d/environ" 2>/dev/null | grep -qx 'OMPI_COMM_WORLD_RANK=1'; then victim=${d#/proc/}; fi
        done
        break
    fi
    sleep 0.1
done
if [ -n "$victim" ]; then
    kill -9 "$victim"
    status=0
    wait "$launcher" || status=$?
    last=-1
    for j in $(seq 0 10); do
        s=$(printf 's.%02d' "$j")
        [ -e "$work/kill-n2/$s" ] && [ -e "$work/kill-n2/$s.par" ] && last=$j
    done
    if [ "$status" -eq 0 ] || [ "$last" -ge 10 ]; then
        fail "kill: the run was not interrupted (exit $status, last dump $last)"
    else
        bad=""
        for j in $(seq 0 "$last"); do
            s=$(printf 's.%02d' "$j")
            for f in "$s" "$s.par"; do cmp -s "$work/kill-serial/$f" "$work/kill-n2/$f" || bad="$bad $f"; done
        done
        if [ -z "$bad" ]; then pass "kill -9 of rank 1: exit $status, s.00..s.$(printf %02d "$last") intact"; else fail "kill: damaged:$bad"; fi
        stage "$work/kill-n2" "$last" "$work/kill-r2"
        mpi 2 r i "$work/kill.inp" "$work/kill-r2" >/dev/null 2>&1 || fail "kill: restart exited $?"
        rm -f "$work/kill-r2/rs" "$work/kill-r2/rs.par"
        same "$work/kill-serial" "$work/kill-r2" "kill: restart on 2 ranks from s.$(printf %02d "$last")"
    fi
else
    wait "$launcher" || true
    fail "kill: rank 1 was not found running after s.03"
fi

echo "mpi_check: $passes passed, $fails failed"
[ "$fails" -eq 0 ]
