# pqs verification. The slow grid-convergence runs carry the label `long`:
# `./setup.sh test` (ctest -LE long) leaves them out, `ctest -L long` runs
# them.

add_executable(test_pqs_kernels test_kernels.c)
target_link_libraries(test_pqs_kernels PRIVATE pqslib PkgConfig::CMOCKA)
add_test(NAME pqs_kernels COMMAND test_pqs_kernels)

add_executable(test_pqs_solver test_solver.c)
target_link_libraries(test_pqs_solver PRIVATE pqslib PkgConfig::CMOCKA PkgConfig::HDF5)
# trapping and the HDF5 round trip
add_test(NAME pqs_trapping COMMAND test_pqs_solver)

set(PQS_EXE $<TARGET_FILE:pqs>)
set(CHECK ${CMAKE_CURRENT_SOURCE_DIR}/check.sh)

# Critical curvature of a two-disk throat: 2/g for any radii (DESIGN 7).
foreach(case "0.2;1;1;20" "0.3;1;1;20" "0.5;1;1;20" "0.1;1;1;40" "0.3;1;0.5;40")
  list(GET case 0 gap)
  list(GET case 1 r1)
  list(GET case 2 r2)
  list(GET case 3 cpr)
  add_test(NAME pqs_throat_g${gap}_r${r1}_${r2} COMMAND sh ${CHECK} throat ${PQS_EXE} ${gap} ${r1} ${r2} ${cpr})
endforeach()
# The gap-0.3 throat turned against the grid.
foreach(case "30;20" "30;40" "45;40")
  list(GET case 0 angle)
  list(GET case 1 cpr)
  add_test(NAME pqs_throat_rotated${angle}_r${cpr} COMMAND sh ${CHECK} rotated ${PQS_EXE} ${angle} ${cpr})
endforeach()
# The two throats between a disk and the walls (gap 0.3, R/20 and R/40).
foreach(cpr 20 40)
  add_test(NAME pqs_wall_throat_g0.3_r${cpr} COMMAND sh ${CHECK} wall ${PQS_EXE} 0.3 ${cpr})
endforeach()
add_test(NAME pqs_meniscus_arc COMMAND sh ${CHECK} arc ${PQS_EXE})
add_test(NAME pqs_steady_cycle_converges COMMAND sh ${CHECK} steady_cycle ${PQS_EXE} ${CMAKE_SOURCE_DIR}/cases/pqs_fig8_9/fig8.pack)
add_test(NAME pqs_underresolved_warns COMMAND sh ${CHECK} underresolved ${PQS_EXE})
add_test(NAME pqs_touching_grains COMMAND sh ${CHECK} touching ${PQS_EXE})
add_test(NAME pqs_bad_pack COMMAND sh ${CHECK} badpack ${PQS_EXE})
add_test(NAME pqs_disk_outside_box COMMAND sh ${CHECK} outside ${PQS_EXE})
add_test(NAME pqs_grid_too_coarse COMMAND sh ${CHECK} coarse ${PQS_EXE})
add_test(NAME pqs_unknown_option COMMAND sh ${CHECK} unknown ${PQS_EXE})
add_test(NAME pqs_help COMMAND sh ${CHECK} help ${PQS_EXE})
# the stationary triangular lattice at R/20 and R/40
add_test(NAME pqs_lattice_overshoot_edge COMMAND sh ${CHECK} lattice ${PQS_EXE})
add_test(NAME pqs_throat_convergence COMMAND sh ${CHECK} convergence ${PQS_EXE})
set_tests_properties(pqs_throat_convergence PROPERTIES LABELS long TIMEOUT 3600)
