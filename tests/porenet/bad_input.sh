#!/usr/bin/env bash
# porenet on bad input: every case must end with exit status 1 and a
# message on stderr that names the file, line or key; none may crash.
set -u
porenet=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
failures=0

# expect NAME PATTERN ARGS...: exit 1 and PATTERN (grep -E) in stderr
expect() {
  local name=$1 pattern=$2; shift 2
  timeout 60 "$porenet" "$@" >"$work/out" 2>"$work/err"
  local rc=$?
  if [ $rc -ne 1 ] || ! grep -qE -- "$pattern" "$work/err"; then
    echo "FAIL $name: exit $rc, stderr: $(head -c 300 "$work/err")"
    failures=$((failures + 1))
  else
    echo "ok   $name: $(head -n 1 "$work/err")"
  fi
}

printf '0 0 1\n3 0 1\n0 3 1\n3 3 1\n' >"$work/good.txt"
printf '0 0 1\n3 0\n' >"$work/two.txt"
printf '0 0 1\n3 0 abc\n' >"$work/word.txt"
printf '0 0 1\n3 0 nan\n0 3 1\n' >"$work/nan.txt"
printf '0 0 1\n3 0 -1\n0 3 1\n' >"$work/neg.txt"
printf '0 0 1\n3 0 1 7\n' >"$work/four.txt"
printf 'box 0 1 2\n0 0 1\n' >"$work/box.txt"
printf '# nothing\n' >"$work/empty.txt"
printf '0 0 1\n' >"$work/one.txt"
printf '0 0 1\n3 0 1\n0 3 1\n3 0 1\n' >"$work/dup.txt"
printf '0 0 1\n2 0 1\n4 0 1\n6 0 1\n' >"$work/line.txt"

expect missing-file "nofile.txt" perm "$work/nofile.txt"
expect two-numbers "two.txt:2" perm "$work/two.txt"
expect word "word.txt:2" perm "$work/word.txt"
expect nan "nan.txt:2" perm "$work/nan.txt"
expect negative-radius "neg.txt:2.*radius" perm "$work/neg.txt"
expect four-numbers "four.txt:2" perm "$work/four.txt"
expect bad-box "box.txt:1" perm "$work/box.txt"
expect empty-pack "three disks" perm "$work/empty.txt"
expect one-disk "three disks" perm "$work/one.txt"
expect duplicate-centres "same centre" perm "$work/dup.txt"
expect collinear "collinear" perm "$work/line.txt"
expect unknown-option "-porenet_thicknes" perm "$work/good.txt" -porenet_thicknes 1
expect unknown-ksp-option "-ksp_typo" perm "$work/good.txt" -ksp_typo 1
expect bad-boundary "-porenet_bc_xmin" perm "$work/good.txt" -porenet_bc_xmin wet
expect bad-model "unknown conductance model 'slot'" perm "$work/good.txt" -porenet_conductance slot
expect factor-and-pc "drop -pc_type" perm "$work/good.txt" -porenet_factor_updates -pc_type jacobi
expect factor-tol "-porenet_factor_update_tol 1.5 must lie between 0 and 1" perm "$work/good.txt" -porenet_factor_updates -porenet_factor_update_tol 1.5
expect unknown-command "unknown command 'prem'" prem "$work/good.txt"
expect gen-kind "unknown pack kind 'hexagonal'" gen hexagonal -gen_out "$work/x.txt"
expect gen-no-out "gen_out" gen square

# Two hundred randomly corrupted packs (fixed seed): a clean error or a
# clean run, never a crash, a hang or an error without a message. Most of a
# run is MPI start-up spent waiting, so eight run at once.
"$porenet" gen random -gen_n 60 -gen_seed 3 -gen_out "$work/base.txt" >/dev/null || exit 1
RANDOM=2026
size=$(stat -c %s "$work/base.txt")
mkdir -p "$work/corrupt"
for i in $(seq 1 200); do
  f="$work/corrupt/$i.txt"
  cp "$work/base.txt" "$f"
  for k in $(seq 1 $((1 + RANDOM % 3))); do
    pos=$(( (RANDOM * 32768 + RANDOM) % size ))
    printf "\\x$(printf %02x $((RANDOM % 256)))" | dd of="$f" bs=1 seek=$pos conv=notrunc status=none
  done
  [ $((RANDOM % 5)) -eq 0 ] && truncate -s $(( (RANDOM * 32768 + RANDOM) % size )) "$f"
done
check_one() {
  timeout 60 "$1" perm "$2" >"$2.out" 2>"$2.err"
  local rc=$?
  case $rc in
    0) echo ran ;;
    1) if grep -q "porenet: error: " "$2.err"; then echo refused; else echo "FAIL $2: exit 1 without a message"; fi ;;
    *) echo "FAIL $2: exit $rc: $(head -c 300 "$2.err")" ;;
  esac
}
export -f check_one
ls "$work"/corrupt/*.txt | xargs -P 8 -n 1 bash -c 'check_one "$0" "$1"' "$porenet" >"$work/results"
grep FAIL "$work/results" && failures=$((failures + $(grep -c FAIL "$work/results")))
echo "corrupted packs: $(grep -c '^ran' "$work/results") ran, $(grep -c '^refused' "$work/results") refused with a message, $(grep -c FAIL "$work/results") failed"

echo "bad input: $failures failure(s)"
[ $failures -eq 0 ]
