# Sourced by the dempore case scripts: builds (through setup.sh), sets the
# MPI environment and defines
#   here  the case's folder        top  the repository
#   out   the output folder ($OUT, default $here/out), created
#   dempore                        the executable
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
top=$(cd "$here/../.." && pwd)
"$top/setup.sh" >/dev/null
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
out=${OUT:-$here/out}
mkdir -p "$out"
dempore="$top/build/coupler/dempore"
# get KEY: the value of KEY=... in $last, a run's key=value result line
get() { sed -n "s/.* $1=\([^ ]*\).*/\1/p" <<<" $last"; }
# progress LOG WHAT: from LOG's last progress line, the share of the step
# loop (percent, without the sign) of WHAT = coupler or network, or with
# WHAT = ms the wall time per coupling step in ms
progress() {
  case $2 in
  ms) grep '^t ' "$1" | tail -1 | sed 's/.* \([0-9.e+-]*\) ms\/coupling step.*/\1/' ;;
  *) grep '^t ' "$1" | tail -1 | sed "s/.*$2 *\([0-9.]*\)%.*/\1/" ;;
  esac
}
# seconds_since START: wall seconds from START (date +%s.%N) to now
seconds_since() { awk -v a="$1" -v b="$(date +%s.%N)" 'BEGIN { print b - a }'; }

# gas_runs [options]: reads one gas-fracture run per line of stdin,
# "DIR [options]", and runs them ${JOBS:-2} at a time, each with
# cases/gas_fracture/case.opts, the line's options and then these; a run's
# log is DIR/run.log, a failed run is named on stderr.
gas_run() {
  local o=$1
  shift
  mkdir -p "$o"
  "$dempore" -options_file "$top/cases/gas_fracture/case.opts" -dempore_out "$o" "$@" >"$o/run.log" 2>&1 || echo "$o: failed, see $o/run.log" >&2
}
gas_runs() {
  export -f gas_run
  export dempore top
  xargs -P "${JOBS:-2}" -L1 bash -c 'gas_run "$@" '"$(printf '%q ' "$@")" _
}
