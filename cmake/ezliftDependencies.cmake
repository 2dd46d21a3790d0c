# Finds ezlift's dependencies. Used both by the build and by the installed package config, so a
# consumer of find_package(ezlift) gets the same imported targets. In the installed package
# every dependency goes through find_dependency: a missing one makes find_package(ezlift) report
# "not found" with the name of the missing package instead of failing hard.
#
# What needs what (the libraries are static, so private link dependencies are needed by the
# consumer's link too):
#   ezlift::geometry  Eigen3, nlohmann_json (public headers: ezlift/io/strict_json.h)
#   ezlift::meshes    fcl (with its own ccd and octomap), assimp, Threads (link only)
#   ezlift::planner   OMPL (public headers: the OMPL pieces derive from OMPL classes), through
#                     the imported target ezlift_ompl below; nlohmann_json, Threads (link only)
#   ezlift::compare   ezlift::meshes, ezlift::planner; nlohmann_json (link only)
#   ezlift::study     ezlift::compare, ezlift::planner, ezlift::meshes; nlohmann_json, Threads
#                     (link only)
# Boost: OMPL's headers include Boost headers (libboost-dev, pulled in by libompl-dev) and
# libompl.so carries its own Boost runtime dependencies, so no Boost library is linked here.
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
ezlift_find(ccd)
ezlift_find(fcl)
ezlift_find(assimp)
ezlift_find(nlohmann_json 3)
ezlift_find(ompl)
ezlift_find(Threads)

# OMPL 1.5.2 exports no target and its OMPL_LIBRARIES names Boost libraries by absolute path.
# Wrap libompl alone in an imported target with a path found on *this* machine (at the
# consumer's configure time when used from the installed package, so no path of the machine that
# built ezlift is recorded anywhere).
if(NOT TARGET ezlift_ompl)
  find_library(EZLIFT_OMPL_LIBRARY NAMES ompl HINTS ${OMPL_LIBRARY_DIRS})
  if(NOT EZLIFT_OMPL_LIBRARY)
    if(EZLIFT_FINDING_AS_DEPENDENCY)
      set(${CMAKE_FIND_PACKAGE_NAME}_NOT_FOUND_MESSAGE "libompl not found (install libompl-dev)")
      set(${CMAKE_FIND_PACKAGE_NAME}_FOUND FALSE)
      return()
    endif()
    message(FATAL_ERROR "libompl not found (install libompl-dev)")
  endif()
  add_library(ezlift_ompl UNKNOWN IMPORTED)
  set_target_properties(ezlift_ompl PROPERTIES
    IMPORTED_LOCATION "${EZLIFT_OMPL_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${OMPL_INCLUDE_DIRS}")
endif()
