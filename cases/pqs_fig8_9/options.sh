# Sourced by run.sh and sweep.sh from this directory: writes fig8.pack and
# defines fig8_options DC, the pqs options of every Figure 8 run but C_kin,
# for curvature steps of DC from the seed's first curvature, 2.36 (its
# snapshot curvatures, 6.36 and 8.56, lie on steps of 0.1 or 0.2 from
# there; which it used is not stated), at CPR cells per radius (default 20:
# gap = 3.6 cells).
PY=${PY:-/usr/bin/python3}  # needs matplotlib (Debian python3-matplotlib)
$PY make_pack.py fig8.pack
fig8_options() {
  echo "-pqs_pack fig8.pack -pqs_cells_per_radius ${CPR:-20} -pqs_c_start 2.36 -pqs_c_step $1 -pqs_c_max 12 -pqs_c_tol 5e-3 -pqs_sw_jump 0.05"
}
