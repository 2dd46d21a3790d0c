# ezlift::compare — analytic against mesh collision checking: random query sampling, both
# checkers' answers, clearances, timing and the report (with the records of the plan-level
# comparison, which ezlift::study runs).
ezlift_add_module(compare
  src/query_sampling.cpp
  src/analytic_clearance.cpp
  src/checker_comparison.cpp
  src/comparison_report.cpp
)
target_link_libraries(ezlift_compare PUBLIC ezlift::geometry ezlift::meshes ezlift::planner
                      PRIVATE nlohmann_json::nlohmann_json)
# Precompiled headers: ezlift::planner's (same flags; build speed only).
target_precompile_headers(ezlift_compare REUSE_FROM ezlift_planner)
