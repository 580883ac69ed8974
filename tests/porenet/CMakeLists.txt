# porenet: cmocka unit tests and verification cases.
foreach(name network flow transient update twophase)
  add_executable(test_porenet_${name} test_${name}.c)
  target_link_libraries(test_porenet_${name} PRIVATE porenet PkgConfig::CMOCKA m)
  add_test(NAME porenet_${name} COMMAND test_porenet_${name})
  set_tests_properties(porenet_${name} PROPERTIES TIMEOUT 300)
endforeach()

# The command line on malformed input: a clear message naming the file or
# key, exit status 1, never a crash.
add_test(NAME porenet_bad_input COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bad_input.sh $<TARGET_FILE:porenet_exe>)
set_tests_properties(porenet_bad_input PROPERTIES TIMEOUT 300)

# HDF5 output and XDMF sidecar consistency (Debian's python3 with h5py).
add_test(NAME porenet_output COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_output.py $<TARGET_FILE:porenet_exe>)
