#!/usr/bin/env bash
# `koopctl sweep` under MPI (ctest, when built with KOOPCTL_MPI).
#   mpi_sweep_test.sh same|fail MPIEXEC NUMPROC_FLAG KOOPCTL SOURCE_DIR SCRATCH
# same: mpiexec -np 2 and -np 3 write the same bytes as one process (--threads 1) and as
#       --threads 2 (7 scenarios x 3 controllers, dealt one pair at a time to whichever rank is
#       free, so that which rank runs which pair changes from run to run).
# fail: a bad problem, and a scenario that fails on one rank only, exit 2 under mpiexec with
#       koopctl's one line (once), write nothing, and do not hang (timeout).
set -u
mode=$1 mpiexec=$2 np=$3 koopctl=$4 src=$5 scratch=$6
problem=$src/tests/app/data/sweep_small.json
flags=()
# OpenMPI refuses root without --allow-run-as-root (CI runs as root) and more ranks than cores
# without --oversubscribe.
if "$mpiexec" --version 2>&1 | grep -qiE "open ?mpi|openrte|open-mpi"; then flags=(--allow-run-as-root --oversubscribe); fi
rm -rf "$scratch" && mkdir -p "$scratch"
fail() { echo "mpi_sweep_test: $*"; exit 1; }

if [ "$mode" = same ]; then
  args=(sweep "$problem" --scenarios 7 --seed 4 --quiet)
  "$koopctl" "${args[@]}" --threads 1 --out "$scratch/serial" > /dev/null || fail "serial run failed"
  "$koopctl" "${args[@]}" --threads 2 --out "$scratch/threads2" > /dev/null || fail "--threads 2 failed"
  for n in 2 3; do
    timeout 120 "$mpiexec" "${flags[@]}" "$np" "$n" "$koopctl" "${args[@]}" --threads 1 --out "$scratch/np$n" \
      > "$scratch/np$n.out" || fail "-np $n failed"
    # Rank 0 alone reports.
    [ "$(grep -c "koopctl sweep:" "$scratch/np$n.out")" = 1 ] || fail "-np $n: expected one report line"
  done
  [ "$(ls "$scratch/serial" | wc -l)" -gt 10 ] || fail "serial run wrote too few files"
  for d in threads2 np2 np3; do
    diff -r "$scratch/serial" "$scratch/$d" > /dev/null || fail "$d differs from one process"
  done
  echo "mpi_sweep_test: same bytes for 1 process, --threads 2, -np 2, -np 3"
  exit 0
fi

# expect_failure NAME FRAGMENT NP ARGS...: exit 2, koopctl's line exactly once, nothing written.
expect_failure() {
  local name=$1 fragment=$2 n=$3
  shift 3
  timeout 120 "$mpiexec" "${flags[@]}" "$np" "$n" "$koopctl" "$@" --out "$scratch/$name" 2> "$scratch/$name.err"
  local status=$?
  [ "$status" = 124 ] && fail "$name: hung (timeout)"
  [ "$status" = 2 ] || fail "$name: exit $status, expected 2; stderr: $(cat "$scratch/$name.err")"
  [ "$(grep -c "^koopctl: " "$scratch/$name.err")" = 1 ] || fail "$name: expected koopctl's one line: $(cat "$scratch/$name.err")"
  grep "^koopctl: " "$scratch/$name.err" | grep -qF -- "$fragment" || fail "$name: no \"$fragment\" in: $(cat "$scratch/$name.err")"
  [ ! -e "$scratch/$name" ] || fail "$name: wrote $scratch/$name"
}
# Every rank reads the bad key.
expect_failure bad_problem "simulation.t_finale" 2 sweep "$problem" --quiet --set simulation.t_finale=1
# One of 3 ranks is dealt the scenario that cannot be built (the last of 5 listed scenarios); the
# others stop taking pairs once it has failed, or have finished.
list='scenarios={"list": [{"name": "a"}, {"name": "b"}, {"name": "c"}, {"name": "d"}, {"name": "heavy", "set": ["plant.m2=-1"]}]}'
expect_failure last_rank "scenarios[4] (heavy)" 3 sweep "$problem" --quiet --set "$list"

# A rank killed mid-run: the launcher ends the job, non-zero, nothing written, no hang. The runs
# are made long enough (20 s at 0.1 ms) that rank 1 is still running when it is killed. Rank 1 is
# found by OpenMPI's OMPI_COMM_WORLD_RANK.
if [ ${#flags[@]} -eq 0 ]; then echo "mpi_sweep_test: not OpenMPI, no kill case"; exit 0; fi
timeout 120 "$mpiexec" "${flags[@]}" "$np" 2 "$koopctl" sweep "$problem" --quiet --threads 1 \
  --set simulation.t_final=20 --set simulation.control_period=1e-4 --out "$scratch/killed" 2> "$scratch/killed.err" &
launcher=$!
victim=""
for _ in $(seq 1 100); do
  for pid in $(pgrep -f "koopctl sweep .*$scratch/killed" || true); do
    if tr '\0' '\n' < "/proc/$pid/environ" 2>/dev/null | grep -qx "OMPI_COMM_WORLD_RANK=1"; then victim=$pid; fi
  done
  [ -n "$victim" ] && break
  sleep 0.1
done
[ -n "$victim" ] || fail "killed: rank 1 never started"
sleep 0.5
kill -9 "$victim"
wait "$launcher"
status=$?
[ "$status" = 124 ] && fail "killed: hung (timeout)"
[ "$status" != 0 ] || fail "killed: exit 0 after a rank was killed"
[ ! -e "$scratch/killed" ] || fail "killed: wrote $scratch/killed"
echo "mpi_sweep_test: failures exit non-zero, name the failure and write nothing"
