#!/usr/bin/env bash
# findpath sweep under a real mpirun (OpenMPI), on this machine's cores, oversubscribed.
#   mpi_sweep.sh FINDPATH MPIEXEC SOURCE_DIR identical   3 ranks write what one process writes
#   mpi_sweep.sh FINDPATH MPIEXEC SOURCE_DIR killed      a worker rank killed: the sweep fails,
#                                                        keeps its rows, and resumes to the same
set -euo pipefail
findpath=$1 mpiexec=$2 src=$3 mode=$4
# What we checked on these machines: root needs leave, 3 ranks on 2 cores need oversubscription, and
# loopback transports avoid probing the machine's network.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_rmaps_base_oversubscribe=1 OMPI_MCA_pml=ob1 OMPI_MCA_btl=self,vader,tcp
export OMPI_MCA_btl_tcp_if_include=lo OMPI_MCA_btl_vader_single_copy_mechanism=none
# Under .ci/sanitize: OpenMPI keeps some 3300 allocations past MPI_Finalize, in components it
# dlopens, whose frames LeakSanitizer cannot name (so no suppression by library can match
# them). Ranks started by mpirun check memory errors but not leaks; the same sweep code is
# leak-checked by the single-process sweep tests.
mpi_env=()
if [ -n "${ASAN_OPTIONS:-}" ]; then mpi_env=(-x "ASAN_OPTIONS=$ASAN_OPTIONS:detect_leaks=0"); fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$src"
fail() { echo "FAIL: $*" >&2; exit 1; }

if [ "$mode" = identical ]; then
  grid=(assets/scenarios/example1.json --vary alpha=2,4,6,8 --vary beta=3,6,9)
  "$findpath" sweep "${grid[@]}" -q --out "$work/one"
  "$mpiexec" "${mpi_env[@]}" -np 3 "$findpath" sweep "${grid[@]}" -q --out "$work/mpi"
  diff -r "$work/one" "$work/mpi" || fail "mpirun -np 3 wrote other files than one process"
  [ "$(wc -l < "$work/mpi/sweep.csv")" -eq 13 ] || fail "expected 12 rows"
  echo "3 ranks: the same $(find "$work/mpi" -type f | wc -l) files, byte for byte"
  # tune hands its design's runs to the ranks: the same evaluations and the same answer.
  tune=(assets/scenarios/example1.json --vary convergence:A1=0.5:4 --vary convergence:A2=0.5:4
    --require 'min_clearance_solid>=2' --budget 20 --no-plots -q)
  "$findpath" tune "${tune[@]}" --out "$work/tune-one"
  "$mpiexec" "${mpi_env[@]}" -np 3 "$findpath" tune "${tune[@]}" --out "$work/tune-mpi"
  for f in tune.csv tuned.json; do
    cmp "$work/tune-one/$f" "$work/tune-mpi/$f" || fail "mpirun -np 3 tune wrote another $f"
  done
  echo "tune on 3 ranks: the same tune.csv and tuned.json"
  exit 0
fi

# killed: 48 runs of about 0.1 s each, so that a rank can be killed half-way.
grid=(assets/scenarios/cube-swap.json --vary alpha=2,3,4,5,6,7 --vary beta=2,3,4,5,6,7,8,9)
"$mpiexec" "${mpi_env[@]}" -np 3 "$findpath" sweep "${grid[@]}" -q --out "$work/mpi" > "$work/mpirun.log" 2>&1 &
launcher=$!
rows() { [ -f "$work/mpi/sweep.csv" ] && echo $(($(wc -l < "$work/mpi/sweep.csv") - 1)) || echo 0; }
for _ in $(seq 400); do [ "$(rows)" -ge 2 ] && break; sleep 0.05; done
victim=""
for p in $(pgrep -f "findpath sweep" || true); do
  if tr '\0' '\n' < "/proc/$p/environ" 2> /dev/null | grep -qx OMPI_COMM_WORLD_RANK=1; then
    victim=$p
  fi
done
[ -n "$victim" ] || fail "no rank 1 found to kill"
kill -9 "$victim"
status=0
wait "$launcher" || status=$?
cat "$work/mpirun.log"
[ "$status" -ne 0 ] || fail "the sweep succeeded though a rank was killed"
kept=$(rows)
[ "$kept" -ge 2 ] && [ "$kept" -lt 48 ] || fail "expected some of the 48 rows kept, got $kept"
grep -q '"interrupted": true' "$work/mpi/report.json" || fail "report.json does not say interrupted"
out=$("$findpath" sweep "${grid[@]}" --out "$work/mpi")
echo "$out"
echo "$out" | grep -q "($kept kept from before)" || fail "the resume did not keep the $kept rows"
"$findpath" sweep "${grid[@]}" -q --out "$work/one"
diff -r "$work/one" "$work/mpi" || fail "the resumed sweep differs from one process's"
echo "killed rank 1 after $kept rows: mpirun exited $status; resumed to the same files"
