cmake_minimum_required(VERSION 3.18)
project(gasfrac C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()
set(CMAKE_C_FLAGS_RELWITHDEBINFO "-O2 -g")
add_compile_options(-Wall -Wextra)

# Every dependency is a Debian package installed by setup.sh.
find_package(MPI REQUIRED COMPONENTS C)
find_package(PkgConfig REQUIRED)
pkg_check_modules(PETSC REQUIRED IMPORTED_TARGET PETSc)
pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET hdf5-openmpi)
pkg_check_modules(GSL REQUIRED IMPORTED_TARGET gsl)
pkg_check_modules(QHULL REQUIRED IMPORTED_TARGET qhull_r)
pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)
# CHOLMOD directly (not only through PETSc) for the factor that follows
# the matrix by rank updates: Debian's SuiteSparse ships no pkg-config file
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)

enable_testing()
add_subdirectory(porenet)
add_subdirectory(coupler)
if(EXISTS ${CMAKE_SOURCE_DIR}/pqs/CMakeLists.txt)
  add_subdirectory(pqs)
endif()
add_subdirectory(tests)
add_subdirectory(cases)
