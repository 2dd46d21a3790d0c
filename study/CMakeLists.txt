# ezlift::study — everything that runs many plans: the Monte Carlo study (protocol, trials,
# records, summaries, the trials file), the plan-level comparison of `ezlift compare --plan`, the
# risk trade-off sweep (ezlift risk), and the one way they run a planning job in a child process
# (child_process.h).
ezlift_add_module(study
  src/child_process.cpp
  src/trials_file.cpp
  src/monte_carlo_protocol.cpp
  src/monte_carlo_trial.cpp
  src/monte_carlo_records.cpp
  src/monte_carlo_study.cpp
  src/study_directory.cpp
  src/study_merge.cpp
  src/study_scheduler.cpp
  src/work_unit.cpp
  src/monte_carlo_summary.cpp
  src/plan_comparison.cpp
  src/risk_sweep.cpp
)
target_link_libraries(ezlift_study PUBLIC ezlift::geometry ezlift::planner ezlift::compare
                      PRIVATE ezlift::meshes nlohmann_json::nlohmann_json Threads::Threads)
# Precompiled headers: ezlift::planner's (same flags; build speed only).
target_precompile_headers(ezlift_study REUSE_FROM ezlift_planner)
