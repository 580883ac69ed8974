# The coupler library (C, plus the one C++ bridge LIGGGHTS needs) and dempore.
enable_language(CXX)
find_path(LIGGGHTS_INCLUDE_DIR library.h PATH_SUFFIXES liggghts REQUIRED)
find_library(LIGGGHTS_LIBRARY liggghts REQUIRED)

add_library(coupler coupler.c checkpoint.c output.c bond.c bond_linear_brittle.c walls.c theory.c scene.c scene_util.c scene_uniaxial_flow.c scene_terzaghi.c scene_hold.c scene_gas_injection.c liggghts_bridge.cpp)
target_include_directories(coupler PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# LIGGGHTS headers as system headers: their warnings are not ours.
target_include_directories(coupler SYSTEM PRIVATE ${LIGGGHTS_INCLUDE_DIR})
# The LIGGGHTS headers include mpi.h; OpenMPI's C++ bindings would not compile.
target_compile_definitions(coupler PRIVATE OMPI_SKIP_MPICXX DEMPORE_INPUTS_DIR="${CMAKE_SOURCE_DIR}/liggghts_inputs")
target_link_libraries(coupler PUBLIC porenet pnpack PkgConfig::PETSC MPI::MPI_C PRIVATE ${LIGGGHTS_LIBRARY} m)

add_executable(dempore main.c)
target_link_libraries(dempore PRIVATE coupler)
