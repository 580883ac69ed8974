# Disk packs (format, reader, generators), the option check and the HDF5
# helpers: shared by porenet, pqs and the coupler.
add_library(pnpack pack.c options_check.c h5util.c registry.c)
target_include_directories(pnpack PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pnpack PUBLIC PkgConfig::PETSC MPI::MPI_C PkgConfig::GSL PkgConfig::HDF5 m)

# The pore network library and its command line.
add_library(porenet network.c triangulate.c topology.c geometry.c solve.c output.c
            conductance.c conductance_aperture.c conductance_bond_gated.c
            entry.c entry_young_laplace.c entry_young_laplace_virtual.c twophase.c checkpoint.c undrained.c factor.c)
target_include_directories(porenet PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(porenet PUBLIC pnpack PkgConfig::PETSC MPI::MPI_C PkgConfig::HDF5 PRIVATE PkgConfig::QHULL ${CHOLMOD_LIBRARY})
target_include_directories(porenet PRIVATE ${CHOLMOD_INCLUDE_DIR})

add_executable(porenet_exe main.c)
set_target_properties(porenet_exe PROPERTIES OUTPUT_NAME porenet)
target_link_libraries(porenet_exe PRIVATE porenet)
