#!/usr/bin/env bash
# Run a dempore scene and check key=value results of its last line:
#   scene_check.sh DEMPORE "key<max ..." -- [dempore options]
# A check "a/b~tol" asserts |a/b - 1| <= tol; "key<max" asserts key <= max;
# "key>min" asserts key >= min.
set -u
dempore=$1
checks=$2
shift 3
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$dempore" -dempore_out "$tmp" "$@" >"$tmp/log" 2>&1 || { tail -20 "$tmp/log"; exit 1; }
last=$(grep -E '^[a-zA-Z_]+=' "$tmp/log" | tail -1)
echo "$last"
fail=0
for c in $checks; do
  if [[ $c == *"~"* ]]; then
    ratio=${c%~*} tol=${c#*~} a=${ratio%/*} b=${ratio#*/}
    va=$(sed -n "s/.* $a=\([^ ]*\).*/\1/p" <<<" $last") vb=$(sed -n "s/.* $b=\([^ ]*\).*/\1/p" <<<" $last")
    ok=$(awk -v a="$va" -v b="$vb" -v t="$tol" 'BEGIN { d = a / b - 1; if (d < 0) d = -d; print (d <= t) ? 1 : 0 }')
    echo "check |$a/$b - 1| = $(awk -v a="$va" -v b="$vb" 'BEGIN { d = a / b - 1; print (d < 0 ? -d : d) }') <= $tol: $([ "$ok" = 1 ] && echo ok || echo FAIL)"
  elif [[ $c == *">"* ]]; then
    key=${c%>*} min=${c#*>}
    v=$(sed -n "s/.* $key=\([^ ]*\).*/\1/p" <<<" $last")
    ok=$(awk -v v="$v" -v m="$min" 'BEGIN { print (v != "" && v >= m) ? 1 : 0 }')
    echo "check $key = $v >= $min: $([ "$ok" = 1 ] && echo ok || echo FAIL)"
  else
    key=${c%<*} max=${c#*<}
    v=$(sed -n "s/.* $key=\([^ ]*\).*/\1/p" <<<" $last")
    ok=$(awk -v v="$v" -v m="$max" 'BEGIN { print (v != "" && v <= m) ? 1 : 0 }')
    echo "check $key = $v <= $max: $([ "$ok" = 1 ] && echo ok || echo FAIL)"
  fi
  [ "$ok" = 1 ] || fail=1
done
exit $fail
