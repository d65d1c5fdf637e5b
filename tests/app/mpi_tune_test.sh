#!/usr/bin/env bash
# `koopctl tune` under MPI (ctest, when built with KOOPCTL_MPI).
#   mpi_tune_test.sh same|fail MPIEXEC NUMPROC_FLAG KOOPCTL SOURCE_DIR SCRATCH
# same: mpiexec -np 2 and -np 3 write the same bytes as one process (--threads 1) and as
#       --threads 2: PID on the small sweep problem's 5 sampled scenarios (blocks of 3+2 and
#       2+2+1 scenarios per evaluation), a chain of a global stage and a local stage with 2
#       starts (run in parallel with --threads 2, one after another under mpiexec). tune.json's
#       `timing` (wall times, thread count) is the one part that differs and is compared without.
# fail: a bad problem and a bad --seed exit 2 under mpiexec with koopctl's one line (once), write
#       nothing, and do not hang (timeout).
set -u
mode=$1 mpiexec=$2 np=$3 koopctl=$4 src=$5 scratch=$6
problem=$src/tests/app/data/sweep_small.json
flags=()
# OpenMPI refuses root without --allow-run-as-root (CI runs as root) and more ranks than cores
# without --oversubscribe.
if "$mpiexec" --version 2>&1 | grep -qiE "open ?mpi|openrte|open-mpi"; then flags=(--allow-run-as-root --oversubscribe); fi
rm -rf "$scratch" && mkdir -p "$scratch"
fail() { echo "mpi_tune_test: $*"; exit 1; }
tuning='tuning.pid={"algorithm": ["GN_DIRECT_L", "LN_BOBYQA"], "budget": 24, "starts": 2, "seed": 3,
  "parameters": [{"key": "kp", "lower": 5, "upper": 400, "log": true}, {"key": "kd", "lower": 1, "upper": 100, "log": true}]}'
args=(tune "$problem" --controller pid --quiet --set simulation.t_final=0.3 --set "$tuning")

# The folder's files byte for byte, tune.json without its timing.
same_as_serial() {
  local d=$1
  [ "$(ls "$scratch/serial")" = "$(ls "$scratch/$d")" ] || fail "$d: other files than one process's"
  for f in $(ls "$scratch/serial"); do
    [ "$f" = tune.json ] && continue
    cmp -s "$scratch/serial/$f" "$scratch/$d/$f" || fail "$d/$f differs from one process's"
  done
  python3 - "$scratch/serial/tune.json" "$scratch/$d/tune.json" <<'PY' || fail "$d/tune.json differs from one process's (timing aside)"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
for t in (a, b):
    t.pop("timing")
sys.exit(0 if json.dumps(a, sort_keys=True) == json.dumps(b, sort_keys=True) else 1)
PY
}

if [ "$mode" = same ]; then
  "$koopctl" "${args[@]}" --threads 1 --out "$scratch/serial" > /dev/null || fail "serial run failed"
  "$koopctl" "${args[@]}" --threads 2 --out "$scratch/threads2" > /dev/null || fail "--threads 2 failed"
  for n in 2 3; do
    timeout 120 "$mpiexec" "${flags[@]}" "$np" "$n" "$koopctl" "${args[@]}" --threads 1 --out "$scratch/np$n" \
      > "$scratch/np$n.out" || fail "-np $n failed"
    [ "$(grep -c "koopctl tune:" "$scratch/np$n.out")" = 1 ] || fail "-np $n: expected one report line"
  done
  # A real search: both stages ran, the local one with 2 starts, and it found a better point.
  python3 -c "import json,sys; t=json.load(open(sys.argv[1])); sys.exit(0 if t['evaluations'] == 24 and
    [len(s['status']) for s in t['stages']] == [1, 2] and t['best']['cost'] < t['initial']['cost'] else 1)" \
    "$scratch/serial/tune.json" || fail "serial run: expected 24 evaluations over 1 + 2 searches and a lower cost"
  for d in threads2 np2 np3; do same_as_serial "$d"; done
  echo "mpi_tune_test: same bytes for 1 process, --threads 2, -np 2, -np 3"
  exit 0
fi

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
expect_failure bad_problem "simulation.t_finale" 2 "${args[@]}" --set simulation.t_finale=1
expect_failure bad_seed "--seed" 2 "${args[@]}" --seed x
echo "mpi_tune_test: failures exit 2, name the failure once and write nothing"
