#!/usr/bin/env bash
# `koopctl identify` and `koopctl validate` under MPI (ctest, when built with KOOPCTL_MPI).
#   mpi_identify_test.sh same|fail MPIEXEC NUMPROC_FLAG KOOPCTL SOURCE_DIR SCRATCH
# same: the recommended lift (problems/arm_identify.json) on the paper's training and test CSVs
#       (50 episodes: 50 chunks, more than one wave of the chunk tree), by mpiexec -np 2 and -np 3,
#       writes the same model bytes as one process (--threads 1) and as --threads 2, wall times
#       aside (fit.timing, fit.seconds: the one part of a model that differs between runs); and
#       validate of that model on the test CSV at 1, 10 and 50 steps writes the same report bytes.
# fail: a bad config, a data file missing on one rank only, and ranks that read different data
#       exit 2 under mpiexec with koopctl's one line (once), write nothing, and do not hang; so
#       does validate with a data file missing on one rank.
set -u
mode=$1 mpiexec=$2 np=$3 koopctl=$4 src=$5 scratch=$6
config=$src/problems/arm_identify.json
data=("$src/results/paper/identification/train.csv" "$src/results/paper/identification/test.csv")
flags=()
# OpenMPI refuses root without --allow-run-as-root (CI runs as root) and more ranks than cores
# without --oversubscribe.
if "$mpiexec" --version 2>&1 | grep -qiE "open ?mpi|openrte|open-mpi"; then flags=(--allow-run-as-root --oversubscribe); fi
rm -rf "$scratch" && mkdir -p "$scratch"
fail() { echo "mpi_identify_test: $*"; exit 1; }
# The model without its wall times, as canonical JSON.
strip() {
  python3 -c 'import json, sys
m = json.load(open(sys.argv[1]))
for k in ("timing", "seconds"): m["fit"].pop(k)
print(json.dumps(m, sort_keys=True))' "$1" > "$1.stripped" || fail "cannot read $1"
}

if [ "$mode" = same ]; then
  args=(identify "${data[@]}" --config "$config")
  "$koopctl" "${args[@]}" --threads 1 --out "$scratch/serial.json" 2> /dev/null || fail "serial run failed"
  "$koopctl" "${args[@]}" --threads 2 --out "$scratch/threads2.json" 2> /dev/null || fail "--threads 2 failed"
  for n in 2 3; do
    timeout 120 "$mpiexec" "${flags[@]}" "$np" "$n" "$koopctl" "${args[@]}" --threads 1 --out "$scratch/np$n.json" \
      2> "$scratch/np$n.err" || fail "-np $n failed: $(cat "$scratch/np$n.err")"
    # Rank 0 alone reports, and says how many ranks summed.
    [ "$(grep -c "koopctl identify:" "$scratch/np$n.err")" = 1 ] || fail "-np $n: expected one summary"
    grep -q "ranks: $n " "$scratch/np$n.err" || fail "-np $n: the summary does not name $n ranks"
  done
  for d in serial threads2 np2 np3; do strip "$scratch/$d.json"; done
  grep -q '"snapshots": 49950' "$scratch/serial.json" || fail "expected 49950 snapshot pairs in the serial model"
  for d in threads2 np2 np3; do
    cmp -s "$scratch/serial.json.stripped" "$scratch/$d.json.stripped" || fail "$d differs from one process"
  done
  echo "mpi_identify_test: same model bytes for 1 process, --threads 2, -np 2, -np 3"
  # validate: a block of the test episodes per rank, the sums added in episode order.
  val=(validate "$scratch/serial.json" "${data[1]}" --horizon 1,10,50)
  "$koopctl" "${val[@]}" --out "$scratch/val_serial.json" || fail "serial validate failed"
  for n in 2 3; do
    timeout 120 "$mpiexec" "${flags[@]}" "$np" "$n" "$koopctl" "${val[@]}" --out "$scratch/val_np$n.json" \
      2> "$scratch/val_np$n.err" || fail "validate -np $n failed: $(cat "$scratch/val_np$n.err")"
    cmp -s "$scratch/val_serial.json" "$scratch/val_np$n.json" || fail "validate -np $n differs from one process"
  done
  echo "mpi_identify_test: same validate report bytes for 1 process, -np 2, -np 3"
  exit 0
fi

# expect_failure NAME FRAGMENT LAUNCH...: exit 2, koopctl's line exactly once, nothing written.
expect_failure() {
  local name=$1 fragment=$2
  shift 2
  timeout 120 "$@" 2> "$scratch/$name.err"
  local status=$?
  [ "$status" = 124 ] && fail "$name: hung (timeout)"
  [ "$status" = 2 ] || fail "$name: exit $status, expected 2; stderr: $(cat "$scratch/$name.err")"
  [ "$(grep -c "^koopctl: " "$scratch/$name.err")" = 1 ] || fail "$name: expected koopctl's one line: $(cat "$scratch/$name.err")"
  grep "^koopctl: " "$scratch/$name.err" | grep -qF -- "$fragment" || fail "$name: no \"$fragment\" in: $(cat "$scratch/$name.err")"
  compgen -G "$scratch/*$name.json*" > /dev/null && fail "$name: wrote $(compgen -G "$scratch/*$name.json*")"
  return 0
}
# Every rank reads the bad key.
echo '{"method": "edmdc", "dictionary": [{"type": "identity"}], "regularisation": {}}' > "$scratch/bad.json"
expect_failure bad_config "regularisation" "$mpiexec" "${flags[@]}" "$np" 2 "$koopctl" identify "${data[@]}" \
  --config "$scratch/bad.json" --out "$scratch/bad_config.json"

# A file that one rank cannot read: the ranks run in folders of their own (mpiexec's -wdir, as on
# nodes with their own disks) and the data is named relative to them; rank 1's folder lacks it.
mkdir -p "$scratch/node0" "$scratch/node1" "$scratch/node2"
for d in node0 node1 node2; do cp "${data[1]}" "$scratch/$d/test.csv"; done
cp "${data[0]}" "$scratch/node0/train.csv"
cp "${data[0]}" "$scratch/node2/train.csv"
run=(identify train.csv test.csv --config "$config" --quiet)
expect_failure missing_on_rank1 "train.csv" "$mpiexec" "${flags[@]}" \
  "$np" 1 -wdir "$scratch/node0" "$koopctl" "${run[@]}" --out "$scratch/missing_on_rank1.json" : \
  "$np" 1 -wdir "$scratch/node1" "$koopctl" "${run[@]}" --out "$scratch/missing_on_rank1.json" : \
  "$np" 1 -wdir "$scratch/node2" "$koopctl" "${run[@]}" --out "$scratch/missing_on_rank1.json"

# Rank 1 reads other data (half the training episodes): the ranks' sums would not add up.
head -n 20001 "${data[0]}" > "$scratch/node1/train.csv"
expect_failure different_data "every rank must read the same data" "$mpiexec" "${flags[@]}" \
  "$np" 1 -wdir "$scratch/node0" "$koopctl" "${run[@]}" --out "$scratch/different_data.json" : \
  "$np" 1 -wdir "$scratch/node1" "$koopctl" "${run[@]}" --out "$scratch/different_data.json"
# validate, the test data missing on rank 1.
"$koopctl" identify "${data[1]}" --config "$config" --quiet --out "$scratch/node0/model.json" || fail "identify for validate failed"
rm "$scratch/node1/test.csv"
vrun=(validate "$scratch/node0/model.json" test.csv --horizon 10)
expect_failure validate_missing "test.csv" "$mpiexec" "${flags[@]}" \
  "$np" 1 -wdir "$scratch/node0" "$koopctl" "${vrun[@]}" --out "$scratch/validate_missing.json" : \
  "$np" 1 -wdir "$scratch/node1" "$koopctl" "${vrun[@]}" --out "$scratch/validate_missing.json"
echo "mpi_identify_test: failures exit 2, name the failure once and write nothing"
