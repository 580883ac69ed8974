# coupler: the bond law and the analytical solutions alone (cmocka), then
# dempore itself on small samples.
add_executable(test_coupler_bond test_bond.c)
target_link_libraries(test_coupler_bond PRIVATE coupler PkgConfig::CMOCKA m)
add_test(NAME coupler_bond COMMAND test_coupler_bond)
