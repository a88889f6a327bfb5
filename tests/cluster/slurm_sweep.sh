#!/usr/bin/env bash
# Submits assets/cluster/sweep.sbatch, as it ships, to the fixture's Slurm cluster; waits for
# its merge job; checks that the shards ran on both nodes and that the merged sweep is byte for
# byte what one `findpath sweep` writes.
#   slurm_sweep.sh FINDPATH SOURCE_DIR CLUSTER_DIR
set -euo pipefail
findpath=$1 src=$2 cluster=$3
export SLURM_CONF=$cluster/slurm.conf
work=$(mktemp -d)
chmod 0755 "$work"
trap 'rm -rf "$work"' EXIT
cd "$src"
fail() { echo "FAIL: $*" >&2; exit 1; }
grid=(assets/scenarios/example1.json --vary alpha=2,4,6,8 --vary beta=3,6,9)
FINDPATH=$findpath bash assets/cluster/sweep.sbatch 4 "$work/study" "${grid[@]}"
for _ in $(seq 1200); do
  [ -f "$work/study/index.html" ] && [ -z "$(squeue -h 2> /dev/null)" ] && break
  sleep 0.1
done
[ -f "$work/study/index.html" ] || { squeue || true; fail "the merge job did not finish in 120 s"; }
cat "$work/study/shards"/task-*.out
for node in n1 n2; do
  grep -q "on node $node\$" "$work/study/shards"/task-*.out || fail "no shard ran on node $node"
done
"$findpath" sweep "${grid[@]}" -q --out "$work/one"
diff -r -x shards -x merge.out "$work/one" "$work/study" ||
  fail "the merged sweep differs from one machine's"
echo "4 shards on nodes n1 and n2, merged: the same files as one sweep, byte for byte"
