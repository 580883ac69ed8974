# Benchmarks and figure cases that need compiled drivers.
add_subdirectory(porenet_bench)
