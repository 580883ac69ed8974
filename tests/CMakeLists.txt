# Unit tests (cmocka) and verification cases, one subdirectory per library.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/porenet/CMakeLists.txt)
  add_subdirectory(porenet)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/pqs/CMakeLists.txt)
  add_subdirectory(pqs)
endif()
