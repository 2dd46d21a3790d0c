# ezlift::planner — OMPL integration: robust Dubins state space, validity checking, sound motion
# validation, planners by name, exact goal, verified results, path files.
add_library(ezlift_planner
  src/robust_dubins_state_space.cpp
  src/zone_validity_checker.cpp
  src/dubins_motion_validator.cpp
  src/planner_factory.cpp
  src/plan.cpp
  src/path_io.cpp
)
add_library(ezlift::planner ALIAS ezlift_planner)
set_target_properties(ezlift_planner PROPERTIES EXPORT_NAME planner OUTPUT_NAME ezlift_planner)
target_include_directories(ezlift_planner PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(ezlift_planner PUBLIC ezlift::geometry ezlift_ompl PRIVATE nlohmann_json::nlohmann_json Threads::Threads)
target_compile_options(ezlift_planner PRIVATE ${EZLIFT_WARNINGS})
install(TARGETS ezlift_planner EXPORT ezliftTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
