#!/usr/bin/env bash
# Mutation testing of lumbar's library crates with cargo-mutants (docs/reliability.md,
# "Mutation testing"): each crate's mutants are run against that crate's own tests, one crate
# at a time, and a table of viable, caught, missed and timed-out mutants is printed, with the
# commit and the time each run took.
#
#   tools/mutants.sh [--jobs N] [--timeout S] [CRATE...] [-- CARGO-MUTANTS-ARGS...]
#
# CRATE is a package name (lumbar-geom) or its short form (geom); the default is the four core
# crates geom, anatomy, kinematics and statics. Arguments after `--` go to every cargo-mutants
# run: `-- --shard 1/4`, `-- --file crates/lumbar-qp/src/active_set.rs`, `-- --re intersect`.
# Results: target/mutants/CRATE/mutants.out/ (missed.txt, caught.txt, timeout.txt,
# outcomes.json); the table is also written to target/mutants/table.md.
#
# Needs `cargo install cargo-mutants --locked`. The builds go to their own target directory
# (target/mutants/build) so that the dependencies are compiled once, not once per run, and
# the workspace's own target/ is left alone (MUTANTS_BUILD_DIR chooses another, for a second
# run at the same time: cargo locks a target directory while it builds). They use the dev profile at opt-level 1 without
# debug info: the property tests then run several times faster, and debug assertions and
# overflow checks stay on, so a mutant is caught exactly as in `cargo test`.
set -euo pipefail

jobs=1
timeout=120
crates=()
extra=()
while (($#)); do
    case "$1" in
        --jobs) jobs="$2"; shift 2 ;;
        --timeout) timeout="$2"; shift 2 ;;
        --) shift; extra=("$@"); break ;;
        -h|--help) sed -n '2,17p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
        *) crates+=("$1"); shift ;;
    esac
done
if ((${#crates[@]} == 0)); then
    crates=(geom anatomy kinematics statics)
fi

root="$(git rev-parse --show-toplevel)"
cd "$root"
command -v cargo-mutants >/dev/null || {
    echo "cargo-mutants is not installed: cargo install cargo-mutants --locked" >&2
    exit 2
}
out_root="$root/target/mutants"
mkdir -p "$out_root"
commit="$(git rev-parse --short HEAD)"
if ! git diff --quiet HEAD -- crates; then
    commit="$commit+dirty"
fi

rows=()
status=0
for c in "${crates[@]}"; do
    pkg="$c"
    [[ "$pkg" == lumbar-* ]] || pkg="lumbar-$pkg"
    [[ -d "crates/$pkg" ]] || { echo "no crate crates/$pkg" >&2; exit 2; }
    out="$out_root/$pkg"
    rm -rf "$out/mutants.out"
    mkdir -p "$out"
    echo "== $pkg: cargo mutants -p $pkg -j $jobs --timeout $timeout ${extra[*]:-}" >&2
    start=$(date +%s)
    # cargo-mutants exits 2 when a mutant is missed and 3 when one times out: not an error here.
    set +e
    CARGO_TARGET_DIR="${MUTANTS_BUILD_DIR:-$out_root/build}" CARGO_PROFILE_DEV_OPT_LEVEL=1 CARGO_PROFILE_DEV_DEBUG=0 \
        cargo mutants -p "$pkg" --test-tool cargo \
        -j "$jobs" --timeout "$timeout" --build-timeout 900 --no-shuffle \
        --output "$out" "${extra[@]}" >"$out/log.txt" 2>&1
    rc=$?
    set -e
    secs=$(($(date +%s) - start))
    if ((rc != 0 && rc != 2 && rc != 3)); then
        echo "cargo mutants failed for $pkg (exit $rc); see $out/log.txt" >&2
        tail -20 "$out/log.txt" >&2
        status=1
        continue
    fi
    count() { if [[ -f "$out/mutants.out/$1" ]]; then grep -c . "$out/mutants.out/$1" || true; else echo 0; fi; }
    caught=$(count caught.txt)
    missed=$(count missed.txt)
    timedout=$(count timeout.txt)
    unviable=$(count unviable.txt)
    viable=$((caught + missed + timedout))
    share="-"
    if ((viable > 0)); then
        # A mutant that hangs the tests is caught: the suite does not pass.
        share=$(awk -v k=$((caught + timedout)) -v v=$viable 'BEGIN { printf "%.1f%%", 100 * k / v }')
    fi
    scope="${extra[*]:-whole crate}"
    rows+=("| $pkg | $viable | $caught | $missed | $timedout | $unviable | $share | $scope | $commit | $((secs / 60)) min $((secs % 60)) s |")
    if ((missed > 0)); then
        echo "-- missed in $pkg:" >&2
        sed 's/^/   /' "$out/mutants.out/missed.txt" >&2
    fi
done

{
    echo "| crate | viable | caught | missed | timeout | unviable | caught share | covered | commit | time |"
    echo "| --- | ---: | ---: | ---: | ---: | ---: | ---: | --- | --- | ---: |"
    printf '%s\n' "${rows[@]}"
} | tee "$out_root/table.md"
exit $status
