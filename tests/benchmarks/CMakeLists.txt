find_package(benchmark REQUIRED)
add_executable(bench_dubins bench_dubins.cpp)
target_link_libraries(bench_dubins PRIVATE ezlift::geometry benchmark::benchmark)
# (benchmarks added here)
