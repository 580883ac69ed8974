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
