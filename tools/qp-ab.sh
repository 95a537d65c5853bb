#!/usr/bin/env bash
# A/B of the QP solver: builds REV (in a git worktree under /tmp) and the working tree, runs the
# benchmark of record (benches/qp.rs, the ratio harness only) on both, alternating A and B, and
# prints each run's ratios per case. quadprog is measured in every run, interleaved problem by
# problem, so the ratios compare across runs on a loaded machine where absolute times do not.
#
#   tools/qp-ab.sh REV [RUNS]      e.g. tools/qp-ab.sh main 3
#
# Both sides run the working tree's benches/qp.rs (copied into REV's worktree), so that they
# time the same cases (if it does not build against REV's lumbar-qp, REV's own benches/qp.rs is
# used, from commit 5769080 on). REV builds in its own target directory (QP_AB_TARGET, default
# /tmp/qp-ab-target, kept: the first A/B builds the dependencies once, several minutes; later
# ones rebuild the workspace crates only). It must not be the working tree's: cargo names a
# workspace crate's artifacts by its path inside the workspace, so two checkouts of the same
# workspace in one target directory overwrite each other's crates and bench binary.
set -euo pipefail

rev=${1:?usage: tools/qp-ab.sh REV [RUNS]}
runs=${2:-2}
root=$(git rev-parse --show-toplevel)
target_b=${QP_AB_TARGET:-/tmp/qp-ab-target}
# a fixed path, so that the next A/B rebuilds only what changed
wt=/tmp/qp-ab-wt-$(id -u)
sha=$(git -C "$root" rev-parse --short "$rev")

cleanup() { git -C "$root" worktree remove --force "$wt" >/dev/null 2>&1 || true; }
cleanup
rm -rf "$wt"
trap cleanup EXIT
git -C "$root" worktree add --detach "$wt" "$rev" >/dev/null 2>&1
cp "$root/benches/qp.rs" "$root/benches/Cargo.toml" "$wt/benches/"

# The bench executable of a tree (cargo's JSON messages name it); empty if the build failed.
log=$(mktemp /tmp/qp-ab-build.XXXXXX)
bench_exe() {
    local dir=$1 target=$2
    (cd "$dir" && CARGO_TARGET_DIR=$target cargo bench -p lumbar-benches --bench qp --no-run \
        --message-format=json 2>"$log") |
        grep -o '"executable":"[^"]*"' | grep '/qp-' | tail -1 | cut -d'"' -f4 || true
}

echo "building $rev ($sha) in $wt (target $target_b)..." >&2
exe_a=$(bench_exe "$wt" "$target_b")
if [ -z "$exe_a" ]; then
    # REV's lumbar-qp lacks something the working tree's harness calls: time REV with its
    # own benches/qp.rs (its cases may differ; the "ab:" lines must exist, from 5769080 on)
    echo "the working tree's harness does not build against $rev; using $rev's own benches/qp.rs" >&2
    git -C "$wt" checkout -- benches/qp.rs benches/Cargo.toml
    exe_a=$(bench_exe "$wt" "$target_b")
fi
[ -n "$exe_a" ] || { cat "$log" >&2; echo "qp-ab: $rev does not build" >&2; exit 1; }
bin=$(mktemp -d /tmp/qp-ab-bin.XXXXXX)
cp "$exe_a" "$bin/a"
echo "building the working tree..." >&2
exe_b=$(bench_exe "$root" "${CARGO_TARGET_DIR:-$root/target}")
[ -n "$exe_b" ] || { cat "$log" >&2; echo "qp-ab: the working tree does not build" >&2; exit 1; }
cp "$exe_b" "$bin/b"
rm -f "$log"
exe_a=$bin/a
exe_b=$bin/b
if cmp -s "$exe_a" "$exe_b"; then
    echo "qp-ab: A and B are the same binary (REV is the working tree?); nothing to compare" >&2
    exit 1
fi

out=$(mktemp -d /tmp/qp-ab-out.XXXXXX)
for i in $(seq 1 "$runs"); do
    for side in a b; do
        exe=exe_$side
        (cd "$root/benches" && LUMBAR_QP_HARNESS_ONLY=1 "${!exe}" --bench) >"$out/$side.$i.txt" 2>&1
    done
done

echo "# qp-ab: A = $rev ($sha), B = working tree ($(git -C "$root" rev-parse --short HEAD)$(git -C "$root" diff --quiet || echo ' + changes')); $runs runs each, alternating; load $(cut -d' ' -f1-3 /proc/loadavg)"
echo "# medians of per-problem ratios to quadprog (p90 after the slash); targets on (a) and (b): cold <= 0.5, warm <= 0.3, p90 cold / p90 quadprog <= 1.5, clarabel / cold >= 40"
printf '%-4s %-4s %-3s %-15s %-15s %-10s %-9s %s\n' case side run cold/quadprog warm/quadprog p90/p90 clarabel "cold, warm, quadprog (ns)"
for case in '(a)' '(b)' '(c)'; do
    for side in a b; do
        for i in $(seq 1 "$runs"); do
            grep -F "ab: $case " "$out/$side.$i.txt" | awk -v side="$(echo $side | tr ab AB)" -v run="$i" -v c="$case" '{
                # ab: (a) cold/quadprog M p90 P | warm/quadprog M p90 P | p90cold/p90quadprog R | clarabel/cold C | cold X ns warm Y ns quadprog Z ns
                printf "%-4s %-4s %-3s %-15s %-15s %-10s %-9s %s, %s, %s\n", c, side, run, $4 "/" $6, $9 "/" $11, $14, $17, $20, $23, $26
            }'
        done
    done
done
rm -rf "$out" "$bin"
