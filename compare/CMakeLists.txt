# ezlift::compare — analytic against mesh collision checking: random query sampling, both
# checkers' answers, clearances, timing, plan-level comparison and the report.
ezlift_add_module(compare
  src/query_sampling.cpp
  src/analytic_clearance.cpp
  src/checker_comparison.cpp
  src/plan_comparison.cpp
  src/comparison_report.cpp
)
target_link_libraries(ezlift_compare PUBLIC ezlift::geometry ezlift::meshes ezlift::planner
                      PRIVATE nlohmann_json::nlohmann_json)
# Precompiled headers: ezlift::planner's (same flags; build speed only).
target_precompile_headers(ezlift_compare REUSE_FROM ezlift_planner)
