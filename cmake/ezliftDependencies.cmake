# Finds ezlift's dependencies. Used both by the build and by the installed package config, so a
# consumer of find_package(ezlift) gets the same imported targets.
include(CMakeFindDependencyMacro)
if(NOT COMMAND ezlift_find)
  macro(ezlift_find)
    if(EZLIFT_FINDING_AS_DEPENDENCY)
      find_dependency(${ARGV})
    else()
      find_package(${ARGV} REQUIRED)
    endif()
  endmacro()
endif()

ezlift_find(Eigen3 3.3)
ezlift_find(fcl)
ezlift_find(assimp)
ezlift_find(nlohmann_json 3)
ezlift_find(ompl)
find_package(Threads REQUIRED)

# OMPL 1.5.2 exports no target and its OMPL_LIBRARIES names Boost libraries by absolute path.
# Wrap libompl alone in an imported target with a path found on this machine.
if(NOT TARGET ezlift_ompl)
  find_library(EZLIFT_OMPL_LIBRARY NAMES ompl HINTS ${OMPL_LIBRARY_DIRS})
  if(NOT EZLIFT_OMPL_LIBRARY)
    message(FATAL_ERROR "libompl not found (install libompl-dev)")
  endif()
  add_library(ezlift_ompl UNKNOWN IMPORTED)
  set_target_properties(ezlift_ompl PROPERTIES
    IMPORTED_LOCATION "${EZLIFT_OMPL_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${OMPL_INCLUDE_DIRS}")
endif()
