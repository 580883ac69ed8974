# pqs: level-set PQS drainage with kinematic grain displacement.
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)

add_library(pqslib kernels.c solver.c png.c h5.c)
target_include_directories(pqslib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pqslib PUBLIC pnpack PkgConfig::PETSC PkgConfig::PNG m PRIVATE PkgConfig::HDF5)

add_executable(pqs main.c)
target_link_libraries(pqs PRIVATE pqslib)
