find_package(benchmark REQUIRED)
# Benchmarks print figures; they are built with the suite but run by hand (see README):
#   build/bin/bench_collision
add_executable(bench_collision bench_collision.cpp)
target_link_libraries(bench_collision PRIVATE ezlift::meshes ezlift::geometry benchmark::benchmark)
add_executable(bench_dubins bench_dubins.cpp)
target_link_libraries(bench_dubins PRIVATE ezlift::geometry benchmark::benchmark)
# (benchmarks added here)
# Planner benchmark on the paper's distribution (minutes; resumable JSONL):
#   build/bin/bench_planning --zones 8,24 --scenarios 20 --out out/bench_planning.jsonl
add_executable(bench_planning bench_planning.cpp)
target_link_libraries(bench_planning PRIVATE ezlift::planner ezlift::meshes ezlift::geometry nlohmann_json::nlohmann_json)
