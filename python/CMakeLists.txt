# The Python package `ezlift` (docs/python.md): the pybind11 module ezlift._ezlift plus the pure
# Python files of python/ezlift, assembled in ${PROJECT_BINARY_DIR}/python/ezlift so that
# `PYTHONPATH=build/python python3 -c "import ezlift"` works, and installed under the prefix
# where that interpreter looks (EZLIFT_PYTHON_INSTALL_DIR).
#
# The interpreter is EZLIFT_TEST_PYTHON (the top level's choice: Debian's /usr/bin/python3, where
# python3-numpy, python3-matplotlib and python3-pytest install), so the module, the tests and the
# figure tools all use one Python.
set(Python3_EXECUTABLE ${EZLIFT_TEST_PYTHON})
find_package(Python3 COMPONENTS Interpreter Development.Module)
if(Python3_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  if(NOT Python3_FOUND)
    set(_why "Python 3 headers for ${EZLIFT_TEST_PYTHON} not found (Debian: python3-dev)")
  else()
    set(_why "pybind11 not found (Debian: pybind11-dev)")
  endif()
  message(WARNING "EZLIFT_PYTHON: the Python bindings are NOT built: ${_why}. "
                  "Run tools/setup.sh, or configure with -DEZLIFT_PYTHON=OFF to silence this.")
  set(EZLIFT_PYTHON_BUILT OFF PARENT_SCOPE)
  return()
endif()
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import numpy"
                RESULT_VARIABLE _numpy_rc OUTPUT_QUIET ERROR_QUIET)
if(NOT _numpy_rc EQUAL 0)
  message(WARNING "EZLIFT_PYTHON: numpy is missing for ${Python3_EXECUTABLE} (Debian: python3-numpy); "
                  "the module builds but `import ezlift` will fail until it is installed (tools/setup.sh).")
endif()
message(STATUS "EZLIFT_PYTHON: building the ezlift Python package for ${Python3_EXECUTABLE} "
               "(Python ${Python3_VERSION}, pybind11 ${pybind11_VERSION})")

set(EZLIFT_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/ezlift)
pybind11_add_module(ezlift_python MODULE NO_EXTRAS
  src/module.cpp src/arguments.cpp src/bind_scenario.cpp src/bind_dubins.cpp src/bind_checkers.cpp
  src/bind_plan.cpp src/bind_meshes.cpp src/bind_montecarlo.cpp src/bind_risk_sweep.cpp)
target_link_libraries(ezlift_python PRIVATE ezlift::study ezlift::planner ezlift::meshes ezlift::geometry nlohmann_json::nlohmann_json)
target_compile_options(ezlift_python PRIVATE ${EZLIFT_WARNINGS})
ezlift_unity_build(ezlift_python 3)
set_target_properties(ezlift_python PROPERTIES OUTPUT_NAME _ezlift
                      LIBRARY_OUTPUT_DIRECTORY ${EZLIFT_PYTHON_PACKAGE_DIR})

# The pure Python part, copied (and the version filled in) at configure time.
configure_file(ezlift/__init__.py ${EZLIFT_PYTHON_PACKAGE_DIR}/__init__.py @ONLY)
foreach(f montecarlo.py risk.py __init__.pyi montecarlo.pyi risk.pyi _ezlift.pyi py.typed)
  configure_file(ezlift/${f} ${EZLIFT_PYTHON_PACKAGE_DIR}/${f} COPYONLY)
endforeach()

# Where `cmake --install` puts the package: the interpreter's platlib relative to its data
# prefix (Debian: lib/python3.11/dist-packages, found by /usr/bin/python3 for the prefixes /usr
# and /usr/local).
execute_process(
  COMMAND ${Python3_EXECUTABLE} -c
          "import os, sysconfig; p = sysconfig.get_paths(); print(os.path.relpath(p['platlib'], p['data']))"
  OUTPUT_VARIABLE _platlib OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _platlib_rc)
if(NOT _platlib_rc EQUAL 0 OR _platlib STREQUAL "" OR _platlib MATCHES "^\\.\\.")
  set(_platlib lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages)
endif()
set(EZLIFT_PYTHON_INSTALL_DIR ${_platlib} CACHE STRING
    "Install directory of the ezlift Python package, relative to CMAKE_INSTALL_PREFIX")
install(TARGETS ezlift_python LIBRARY DESTINATION ${EZLIFT_PYTHON_INSTALL_DIR}/ezlift)
install(FILES ${EZLIFT_PYTHON_PACKAGE_DIR}/__init__.py ezlift/montecarlo.py ezlift/risk.py ezlift/__init__.pyi
              ezlift/montecarlo.pyi ezlift/risk.pyi ezlift/_ezlift.pyi ezlift/py.typed
        DESTINATION ${EZLIFT_PYTHON_INSTALL_DIR}/ezlift)
set(EZLIFT_PYTHON_BUILT ON PARENT_SCOPE)
set(EZLIFT_PYTHON_INSTALL_DIR ${EZLIFT_PYTHON_INSTALL_DIR} PARENT_SCOPE)
