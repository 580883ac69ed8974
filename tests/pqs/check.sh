#!/bin/sh
# Executable-level checks of pqs: check.sh CASE PQS [args]. Each case
# writes its inputs to a fresh directory and checks the exit status, the
# last line or the error message. Tolerances are stated with their reason.
set -u
what=$1; pqs=$2; shift 2
dir=$(mktemp -d "${TMPDIR:-/tmp}/pqs_check.XXXXXX")
trap 'rm -rf "$dir"' EXIT
cd "$dir" || exit 1

fail() { echo "FAIL: $*"; exit 1; }

# expect_error REGEX ARGS...: non-zero exit, one-line message matching
# REGEX on stderr, no PETSc traceback, no crash (signal exit > 128).
expect_error() {
  re=$1; shift
  "$pqs" "$@" > out.txt 2> err.txt
  rc=$?
  cat err.txt
  [ $rc -ne 0 ] || fail "exit status 0 for bad input"
  [ $rc -lt 128 ] || fail "killed by a signal (rc $rc)"
  grep -q -- "$re" err.txt || fail "message does not match '$re'"
  ! grep -q "Caught signal\|-------" err.txt || fail "traceback instead of a message"
  echo "ok: $(head -1 err.txt)"
}

# two disks of radii r1 (below) and r2 (above) with surface gap g, centres
# on x = 0, box two radii wide so the side walls are far from the throat
twodisk() {
  awk -v g="$1" -v a="$2" -v b="$3" 'BEGIN {
    w = (a > b ? a : b) * 1.2; y1 = -(a + g / 2); y2 = b + g / 2;
    printf "box %.17g %.17g %.17g %.17g\n", -w, w, y1 - a * 0.35, y2 + b * 0.35;
    printf "0 %.17g %.17g\n0 %.17g %.17g\n", y1, a, y2, b }' > pack.txt
}

# rotdisk A: unit disks, gap 0.3, the throat line turned by A degrees from
# the y axis; the bottom and top walls cut the disks, so the throat is the
# only path (cases/pqs_speed/rotated.sh)
rotdisk() {
  awk -v a="$1" 'BEGIN { t = a * 3.14159265358979 / 180; h = 1.15;
    print "box -1.8 1.8 -1.5 1.5";
    printf "%.17g %.17g 1\n%.17g %.17g 1\n", -h * sin(t), -h * cos(t), h * sin(t), h * cos(t) }' > pack.txt
}

# percolation curvature of pack.txt at R/cpr vs 2/g: the step refinement
# brackets it to -pqs_c_tol 1e-3 relative; the issue's target is 1% of 2/g
throat_within() {
  g=$1; cpr=$2
  exact=$(awk -v g="$g" 'BEGIN { print 2 / g }')
  "$pqs" -pqs_pack pack.txt -pqs_cells_per_radius "$cpr" -pqs_c_start $(awk -v e="$exact" 'BEGIN { print 0.8 * e }') \
    -pqs_c_step $(awk -v e="$exact" 'BEGIN { print 0.05 * e }') -pqs_c_max $(awk -v e="$exact" 'BEGIN { print 1.2 * e }') -pqs_out o > out.txt 2> err.txt \
    || { cat out.txt err.txt; fail "pqs failed"; }
  last=$(tail -1 out.txt)
  c=${last#percolation_curvature=}
  grep -q "NOT CONVERGED" out.txt && { cat out.txt; fail "a step did not converge"; }
  awk -v c="$c" -v e="$exact" 'BEGIN { err = (c - e) / e; printf "critical curvature %s, 2/g %g, relative error %+.2e\n", c, e, err; exit !(err < 0.01 && err > -0.01) }' \
    || fail "critical curvature not within 1% of 2/g"
}

case $what in
throat)
  twodisk "$1" "$2" "$3"
  throat_within "$1" "$4"
  ;;
rotated)
  # a throat turned against the grid: its neck, thinner than a cell near
  # 2/g, is cut into cells that touch only diagonally (the initial guess
  # once left the two sides apart there: +1.3 % at 30 degrees, R/40), and
  # at R/20 its meniscus of 3 cells' radius once crept through below 2/g
  # (-2.0 %, with a band of 6 cells)
  rotdisk "$1"
  throat_within 0.3 "$2"
  ;;
wall)
  # a unit disk with gaps g to the bottom and top walls: walls are perfectly
  # wetting solids, so the NW passes at 2/g as between two disks (ghost
  # cells that mirrored phi made them meet the NW at 90 degrees: 3.58 at
  # R/20 for g = 0.3, about 1/g)
  awk -v g="$1" 'BEGIN { printf "box -1.2 1.2 %.17g %.17g\n0 0 1\n", -1 - g, 1 + g }' > pack.txt
  throat_within "$1" "$2"
  ;;
arc)
  # below critical the meniscus is an arc of radius 1/C tangent to both
  # disks, centred at x = -sqrt((1 + 1/C)^2 - 1.15^2) on the axis. Compared
  # cell by cell on the rows |y| < 0.75 (away from the corners where the
  # walls cut the disks, which keep wetting phase of their own): a cell may
  # differ only within 1.5 cells of the arc, and the NW counts by at most
  # half the cells the arc crosses
  twodisk 0.3 1 1
  "$pqs" -pqs_pack pack.txt -pqs_cells_per_radius 20 -pqs_c_start 4 -pqs_c_step 1 -pqs_c_max 4 -pqs_hdf5 -pqs_out o > out.txt 2>&1 || fail "pqs failed"
  grep -q "NOT CONVERGED" out.txt && fail "not converged"
  ${PY:-/usr/bin/python3} - o/pqs.h5 <<'PY' || fail "meniscus differs from the circular arc"
import math, sys
import h5py
f = h5py.File(sys.argv[1], "r")
st = f["step_0000"]; phi = st["phi"][:]; psi = st["psi"][:]
dx = float(f.attrs["dx"]); x0 = float(f.attrs["x0"]); y0 = float(f.attrs["y0"])
R = 1 / float(st.attrs["curvature"]); xc = -math.sqrt((1 + R) ** 2 - 1.15 ** 2)
bad = crossed = nw_ls = nw_exact = 0
for j in range(phi.shape[0]):
    y = y0 + (j + 0.5) * dx
    if abs(y) >= 0.75: continue
    for i in range(phi.shape[1]):
        x = x0 + (i + 0.5) * dx
        if psi[j, i] >= 0: continue
        d = math.hypot(x - xc, y)
        exact = x < xc or d < R
        on_arc = abs(d - R) < 1.5 * dx and x > xc
        crossed += abs(d - R) < dx / math.sqrt(2) and x > xc
        nw_ls += phi[j, i] < 0
        nw_exact += exact
        if (phi[j, i] < 0) != exact and not on_arc: bad += 1
print("NW cells level set %d, arc %d, cells the arc crosses %d, differing away from it %d" % (nw_ls, nw_exact, crossed, bad))
sys.exit(0 if bad == 0 and abs(nw_ls - nw_exact) <= 0.5 * crossed else 1)
PY
  ;;
lattice)
  # stationary triangular lattice (3 rows x 4 unit disks, gap 0.3) drains
  # at 2/g = 6.667 within 1 % at R/20 and at R/40; the box cuts the bottom
  # and top rows (grains on the domain edge), and the single step from
  # C = 2 to 12 overshoots every throat at once, so only the step
  # refinement can find 2/g
  awk 'BEGIN { g = 0.3; s = 2 + g; dy = s * sqrt(3) / 2;
    printf "box 0 %.17g 0.3 %.17g\n", 4 * s + s / 2, 2 + 2 * dy - 0.3;
    for (j = 0; j < 3; j++) for (i = 0; i < 4; i++) printf "%.17g %.17g 1\n", 1 + i * s + (j % 2 ? s / 2 : 0), 1 + j * dy }' > pack.txt
  for cpr in 20 40; do
    "$pqs" -pqs_pack pack.txt -pqs_cells_per_radius $cpr -pqs_c_start 2 -pqs_c_step 10 -pqs_c_max 12 -pqs_out o > out.txt 2> err.txt \
      || { cat out.txt err.txt; fail "pqs failed at R/$cpr"; }
    grep -q "NOT CONVERGED" out.txt && { cat out.txt; fail "a step did not converge at R/$cpr"; }
    c=$(tail -1 out.txt | sed 's/percolation_curvature=//')
    awk -v c="$c" -v n=$cpr 'BEGIN { e = 2 / 0.3; err = (c - e) / e; printf "lattice R/%d percolation %s, 2/g %g, relative error %+.2e\n", n, c, e, err; exit !(err < 0.01 && err > -0.01) }' \
      || { cat out.txt; fail "lattice percolation not within 1% of 2/g at R/$cpr"; }
  done
  ;;
steady_cycle)
  # the Figure 8 pack at C = 10.5 (below 2/g = 11) and R/20: the menisci
  # fill the 3.6-cell throats and the cells beside the first column's
  # grains cycle by ~4e-4 cell over three steps without end. 6e22bc1, which
  # judged the one-step speed, ran this command to the cap (and to 50000).
  # Control: with a window of one step the step does not converge either;
  # with the default window of 20 it must, within 1000 steps (420 measured),
  # with Sw above 0.87 (0.878: only the pores at the inlet drained)
  for every in 1 20; do
    "$pqs" -pqs_pack "$1" -pqs_cells_per_radius 20 -pqs_c_start 10.5 -pqs_c_max 10.5 -pqs_max_it 2000 -pqs_check_every $every -pqs_out o \
      > out.txt 2> err.txt || { cat out.txt err.txt; fail "pqs failed"; }
    echo "window $every: $(grep "^step" out.txt)"
    if [ $every = 1 ]; then
      grep -q "NOT CONVERGED" out.txt || fail "control: the cycle is gone, this test no longer tests it"
    else
      grep -q "NOT CONVERGED" out.txt && fail "the step did not converge"
      awk '/^step/ { exit !($10 <= 1000 && $6 > 0.87) }' out.txt || fail "more than 1000 steps, or drained past the inlet pores"
      [ "$(tail -1 out.txt)" = "percolation_curvature=none" ] || fail "percolated below 2/g"
    fi
  done
  ;;
underresolved)
  twodisk 0.08 1 1
  "$pqs" -pqs_pack pack.txt -pqs_dx 0.05 -pqs_c_start 10 -pqs_c_max 10 -pqs_out o > out.txt 2> err.txt || fail "pqs failed"
  cat err.txt
  grep -q "under-resolved" err.txt || fail "no under-resolution warning"
  ;;
touching)
  # touching disks seal the throat: no percolation up to C = 8 (1/C = 6 cells)
  twodisk 0 1 1
  "$pqs" -pqs_pack pack.txt -pqs_cells_per_radius 20 -pqs_c_start 2 -pqs_c_step 2 -pqs_c_max 8 -pqs_out o > out.txt 2>&1 || { cat out.txt; fail "pqs failed"; }
  tail -1 out.txt
  [ "$(tail -1 out.txt)" = "percolation_curvature=none" ] || fail "NW passed touching grains"
  ;;
badpack)
  printf '0 0 1\n1 2\n' > pack.txt
  expect_error "pack.txt:2: expected three numbers" -pqs_pack pack.txt
  ;;
outside)
  printf '0 0 1\n10 10 1\n' > pack.txt
  expect_error "lies entirely outside the box" -pqs_pack pack.txt -pqs_box -2,2,-2,2
  ;;
coarse)
  printf '0 0 1\n3 0 0.05\n' > pack.txt
  expect_error "too coarse for disk 2" -pqs_pack pack.txt -pqs_dx 0.05
  ;;
unknown)
  printf '0 0 1\n' > pack.txt
  expect_error "unknown option -pqs_c_strat" -pqs_pack pack.txt -pqs_c_strat 3
  ;;
help)
  "$pqs" -help > out.txt 2>&1 || fail "-help failed"
  for k in pqs_pack pqs_box pqs_dx pqs_cells_per_radius pqs_inlet pqs_outlet pqs_c_start pqs_c_step pqs_c_max pqs_c_tol pqs_sw_jump pqs_sw_tol \
    pqs_ckin pqs_tol pqs_max_it pqs_check_every pqs_reinit_shift pqs_band pqs_cfl pqs_overlap pqs_guess pqs_snapshots pqs_out pqs_hdf5; do
    grep -qE -- "-$k([^a-z_]|\$)" out.txt || fail "-help does not list -$k"
  done
  echo "ok: -help lists every option"
  ;;
convergence)
  # error of the critical curvature vs dx for gap 0.3 (2/g = 6.667)
  for cpr in 10 20 40 80; do
    sh "$0" throat "$pqs" 0.3 1 1 $cpr > conv.txt || { cat conv.txt; fail "R/$cpr"; }
    tail -1 conv.txt
  done
  ;;
*) fail "unknown case $what" ;;
esac
