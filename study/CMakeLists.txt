# ezlift::study — everything that runs many plans: the risk trade-off sweep (ezlift risk). The
# Monte Carlo study is to move here from planner/ (issue 15).
ezlift_add_module(study
  src/risk_sweep.cpp
)
target_link_libraries(ezlift_study PUBLIC ezlift::geometry ezlift::planner
                      PRIVATE nlohmann_json::nlohmann_json Threads::Threads)
