add_executable(porenet_bench bench.c)
target_link_libraries(porenet_bench PRIVATE porenet PkgConfig::GSL)
