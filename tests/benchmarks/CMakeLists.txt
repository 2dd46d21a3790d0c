find_package(benchmark REQUIRED)
# Benchmarks print figures; they are built with the suite but run by hand (see docs/benchmarks.md):
#   build/bin/bench_collision
add_executable(bench_collision bench_collision.cpp)
target_link_libraries(bench_collision PRIVATE ezlift::meshes ezlift::geometry benchmark::benchmark)
add_executable(bench_dubins bench_dubins.cpp)
target_link_libraries(bench_dubins PRIVATE ezlift::geometry benchmark::benchmark)
add_executable(bench_risk bench_risk.cpp)
target_link_libraries(bench_risk PRIVATE ezlift::planner ezlift::geometry benchmark::benchmark)
add_executable(bench_planning_scale bench_planning_scale.cpp)
target_link_libraries(bench_planning_scale PRIVATE ezlift::meshes ezlift::planner ezlift::geometry)
# (benchmarks added here)
# The planner benchmark on the paper's distribution is `ezlift montecarlo` (docs/montecarlo.md).
