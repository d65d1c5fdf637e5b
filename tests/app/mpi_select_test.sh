#!/usr/bin/env bash
# `koopctl select` under MPI (ctest, when built with KOOPCTL_MPI).
#   mpi_select_test.sh same|fail MPIEXEC NUMPROC_FLAG KOOPCTL SOURCE_DIR SCRATCH
# same: mpiexec -np 2 and -np 3 write the same bytes as one process (--threads 1) and as
#       --threads 2: 6 candidates x 2 folds of a small EDMDc fit, dealt one job at a time to
#       whichever rank is free.
# fail: a bad grid key and a missing data file exit 2 under mpiexec with koopctl's one line
#       (once), write nothing, and do not hang (timeout).
set -u
mode=$1 mpiexec=$2 np=$3 koopctl=$4 src=$5 scratch=$6
flags=()
# OpenMPI refuses root without --allow-run-as-root (CI runs as root) and more ranks than cores
# without --oversubscribe.
if "$mpiexec" --version 2>&1 | grep -qiE "open ?mpi|openrte|open-mpi"; then flags=(--allow-run-as-root --oversubscribe); fi
rm -rf "$scratch" && mkdir -p "$scratch"
fail() { echo "mpi_select_test: $*"; exit 1; }
"$koopctl" collect "$src/problems/arm_collect.json" --set collect.episodes=4 --set collect.samples=150 \
  --out "$scratch/d.csv" > /dev/null || fail "collect failed"
cat > "$scratch/config.json" <<'JSON'
{"method": "edmdc", "state": ["q1", "q2", "dq1", "dq2"], "input": ["tau1", "tau2"],
 "dictionary": [{"type": "identity"}, {"type": "trig", "of": ["q1", "q2"]}],
 "regularization": {"type": "ridge", "lambda": 1e-8}, "solver": "closed_form"}
JSON
args=(select "$scratch/d.csv" --config "$scratch/config.json" --grid "regularization.lambda=[1e-10,1e-6,1e-2]"
      --grid 'dictionary[1].of=[["q1"],["q1","q2"]]' --folds 2 --horizon 5 --quiet)

if [ "$mode" = same ]; then
  "$koopctl" "${args[@]}" --threads 1 --out "$scratch/serial" > /dev/null || fail "serial run failed"
  "$koopctl" "${args[@]}" --threads 2 --out "$scratch/threads2" > /dev/null || fail "--threads 2 failed"
  for n in 2 3; do
    timeout 120 "$mpiexec" "${flags[@]}" "$np" "$n" "$koopctl" "${args[@]}" --threads 1 --out "$scratch/np$n" \
      > /dev/null || fail "-np $n failed"
  done
  python3 -c "import json,sys; t=json.load(open(sys.argv[1])); sys.exit(0 if len(t['table']) == 6 else 1)" \
    "$scratch/serial/select.json" || fail "serial run: expected 6 candidates"
  for d in threads2 np2 np3; do
    diff -r "$scratch/serial" "$scratch/$d" > /dev/null || fail "$d differs from one process"
  done
  echo "mpi_select_test: same bytes for 1 process, --threads 2, -np 2, -np 3"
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
expect_failure bad_grid "nothere" 2 "${args[@]}" --grid "nothere.x=[1]"
expect_failure missing_data "missing.csv" 3 select "$scratch/d.csv" "$scratch/missing.csv" \
  --config "$scratch/config.json" --grid "regularization.lambda=[1e-8]" --folds 2 --quiet
echo "mpi_select_test: failures exit 2, name the failure once and write nothing"
