find_package(benchmark REQUIRED)
# (benchmarks added here)
