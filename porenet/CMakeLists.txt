# Disk packs (format, reader, generators): shared by porenet and pqs.
add_library(pnpack pack.c)
target_include_directories(pnpack PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pnpack PUBLIC PkgConfig::PETSC MPI::MPI_C PkgConfig::GSL m)
