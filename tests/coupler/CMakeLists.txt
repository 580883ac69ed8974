# coupler: the bond law and the analytical solutions alone (cmocka), then
# dempore itself on small samples.
add_executable(test_coupler_bond test_bond.c)
target_link_libraries(test_coupler_bond PRIVATE coupler PkgConfig::CMOCKA m)
add_test(NAME coupler_bond COMMAND test_coupler_bond)

# dempore on bad options and inputs, and -help.
add_test(NAME dempore_bad_input COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bad_input.sh $<TARGET_FILE:dempore>)
set_tests_properties(dempore_bad_input PROPERTIES TIMEOUT 120)

# One rank and two ranks agree (within the round-off a granular pack amplifies).
add_test(NAME dempore_ranks_agree COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ranks_agree.sh $<TARGET_FILE:dempore>)
set_tests_properties(dempore_ranks_agree PROPERTIES TIMEOUT 300)

# Uniaxial flow to steady state (T = 6) on 200 bonded grains: the mean of
# final inflow and outflow gives the permeability of the network as it is
# then (k_end) to 1e-3 (measured 1.3e-4: the steady flux is exact up to the
# skeleton's remaining creep, which the mean of the two cancels where the
# flow is uniform). Fast diffusion (mu 0.02) keeps it under a minute; the
# transient itself is checked at the case's scale (cases/uniaxial_flow).
add_test(NAME dempore_uniaxial_steady COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scene_check.sh $<TARGET_FILE:dempore> "k_back/k_end~0.001" --
         -dem_grains 200 -dem_youngs 1e8 -porenet_viscosity 0.02 -coupler_steps 300000 -coupler_report 10000 -dem_drained_tol 0.05)
set_tests_properties(dempore_uniaxial_steady PROPERTIES TIMEOUT 300)

# The drained test reads a sample at rest: a drained load step (brine 1e5
# times less viscous than the case's, so it drains within a DEM step)
# settles to q H / K_v of the test's reloading, and unloading and reloading
# give the same modulus. Each height is at rest within -dem_drained_tol
# (1e-3) of its stage's displacement, so each modulus is within 2e-3, their
# ratio within 4e-3 (measured: U_end 0.99994, the moduli within 8.5e-4).
add_test(NAME dempore_drained_step COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scene_check.sh $<TARGET_FILE:dempore> "U_end>0.996 U_end<1.004 Kv/Kv_unload~0.004" --
         -options_file ${CMAKE_SOURCE_DIR}/cases/terzaghi/case.opts -porenet_viscosity 1e-5 -coupler_steps 300000 -coupler_report 20000)
set_tests_properties(dempore_drained_step PROPERTIES TIMEOUT 300)

# Terzaghi on the homogeneous sample (cases/terzaghi, lattice.opts) with the
# issue's targets: max |U - U_theory| <= 0.01 over 0.01 <= T_v <= 2, c_v
# fitted to the settlement within 5 % of the one predicted from the DEM's
# K_v and the network's k and n, and the Skempton coefficient of the step
# within 1 % of alpha / (K_v S) (measured 0.0051, 0.982, 0.998 against
# 0.999; 70 s alone, 2.5 minutes beside another run).
add_test(NAME dempore_terzaghi_lattice COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scene_check.sh $<TARGET_FILE:dempore> "err_U<0.01 cv_fit/cv~0.05 B/B_theory~0.01" --
         -options_file ${CMAKE_SOURCE_DIR}/cases/terzaghi/case.opts -options_file ${CMAKE_SOURCE_DIR}/cases/terzaghi/lattice.opts)
set_tests_properties(dempore_terzaghi_lattice PROPERTIES TIMEOUT 900)

# A grain pushed out of the sample ends the run clearly, output readable.
add_test(NAME dempore_lost_grain COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/lost_grain.sh $<TARGET_FILE:dempore>)
set_tests_properties(dempore_lost_grain PROPERTIES TIMEOUT 300)

# The same stiff brine at the same interval with the undrained split: stable
# and still following diffusion.
add_test(NAME dempore_stiff_brine_split COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/stiff_split.sh $<TARGET_FILE:dempore>)
set_tests_properties(dempore_stiff_brine_split PROPERTIES TIMEOUT 300)

# Gas-driven fracture under sigma_h = sigma_v / 2 (cases/gas_fracture,
# seed 1): the invaded region grows vertical and long. The issue's bounds
# for one realisation: major axis within 20 degrees of vertical, aspect
# ratio at least 2 (measured 11.6 degrees and 2.8). And brine mass: the
# brine in the network plus what has left it stays what it was, over the
# gas volume, to 2.4e-5 measured (the solver's tolerance does not move
# it: the storage term V^(n+1) dp / K_f of moving pores is not the change
# of V p / K_f, a difference of order p / K_f = 5e-5 of the pore volume
# change); the bound is 1e-3.
add_test(NAME dempore_gas_fracture COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scene_check.sh $<TARGET_FILE:dempore>
         "axis_angle_deg<20 aspect_ratio>2 invaded_pores>10 brine_balance<1e-3" -- -options_file ${CMAKE_SOURCE_DIR}/cases/gas_fracture/case.opts)
set_tests_properties(dempore_gas_fracture PROPERTIES TIMEOUT 300)

# The gas-invasion pattern against the coupling interval (2 and 5 steps).
add_test(NAME dempore_gas_interval COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/gas_interval.sh $<TARGET_FILE:dempore>)
set_tests_properties(dempore_gas_interval PROPERTIES TIMEOUT 300)

# A run continued from a checkpoint repeats the unbroken run bit for bit:
# gas injection on one rank and on two, and the uniaxial flow test. On two
# ranks coupled every 7 steps, so that the checkpoints fall between
# couplings, where only the ranks holding a bond have its state.
add_test(NAME dempore_restart_gas_np1 COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/restart.sh $<TARGET_FILE:dempore> 1 20000
         -options_file ${CMAKE_SOURCE_DIR}/cases/gas_fracture/case.opts -coupler_steps 60000)
add_test(NAME dempore_restart_gas_np2 COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/restart.sh $<TARGET_FILE:dempore> 2 20000
         -options_file ${CMAKE_SOURCE_DIR}/cases/gas_fracture/case.opts -coupler_steps 60000 -coupler_interval 7)
add_test(NAME dempore_restart_uniaxial COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/restart.sh $<TARGET_FILE:dempore> 1 30000
         -dem_grains 200 -dem_youngs 1e8 -porenet_viscosity 0.02 -coupler_steps 100000 -coupler_report 10000 -dem_drained_tol 0.05)
set_tests_properties(dempore_restart_gas_np1 dempore_restart_gas_np2 dempore_restart_uniaxial PROPERTIES TIMEOUT 300)

# One and two ranks invade the same pores.
add_test(NAME dempore_gas_ranks COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/gas_ranks.sh $<TARGET_FILE:dempore>)
set_tests_properties(dempore_gas_ranks PROPERTIES TIMEOUT 300)

# The two end members of the grain-size sweep (cases/gas_grain_size): with
# the capillary entry between touching grains p_e = 4 gamma / (beta d)
# against sigma_h = 50 kPa, N = p_e / sigma_h is 0.058 at d = 1 mm
# (capillary invasion: the gas percolates to the drained top through
# unbonded throats, which ends the run; measured no broken bond, none of
# the gas throats opened by one) and 2.9 at d = 20 um (fracturing:
# measured 2.0 bonds per invaded pore, 17.5 % of the gas throats opened by
# broken bonds). The bounds sit between the two modes, at least 3 times
# from the fine measurements.
set(GAS_CAPILLARY -options_file ${CMAKE_SOURCE_DIR}/cases/gas_fracture/case.opts -porenet_entry_law young-laplace-virtual -bond_fraction 0.5 -coupler_steps 400000)
add_test(NAME dempore_gas_coarse_capillary COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scene_check.sh $<TARGET_FILE:dempore>
         "bonds_per_pore<0.1 bond_opened_fraction<0.02 breakthrough>1 invaded_pores>100" -- ${GAS_CAPILLARY} -dem_rmin 4e-4 -dem_rmax 6e-4 -gas_rate 3e-8)
add_test(NAME dempore_gas_fine_fractures COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scene_check.sh $<TARGET_FILE:dempore>
         "bonds_per_pore>0.5 bond_opened_fraction>0.05" -- ${GAS_CAPILLARY} -dem_rmin 8e-6 -dem_rmax 1.2e-5 -gas_rate 1.2e-11)
set_tests_properties(dempore_gas_coarse_capillary dempore_gas_fine_fractures PROPERTIES TIMEOUT 300)
