# Unit tests (cmocka) and verification cases, one subdirectory per library.
add_subdirectory(porenet)
add_subdirectory(coupler)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/pqs/CMakeLists.txt)
  add_subdirectory(pqs)
endif()
