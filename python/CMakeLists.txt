# The Python package `resotherm` (pybind11 + numpy): the compiled module
# _resotherm and the pure-Python files, assembled in ${PROJECT_BINARY_DIR}/python/resotherm
# (importable with PYTHONPATH=build/python). Target: resotherm_python (`make python`).
#
# The interpreter: Python3_EXECUTABLE if given, else Debian's /usr/bin/python3
# (pybind11-dev, python3-numpy and python3-pytest are built for it; a pyenv
# python3 first on PATH has neither).
if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter the bindings are built for")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
if(Python3_FOUND)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "resotherm: Python bindings skipped (need python3-dev and pybind11-dev; make test installs them)")
  return()
endif()
message(STATUS "resotherm: Python bindings for ${Python3_EXECUTABLE} (${Python3_VERSION}), pybind11 ${pybind11_VERSION}")

# The static module libraries go into a shared object.
set_target_properties(${RESOTHERM_MODULES} PROPERTIES POSITION_INDEPENDENT_CODE ON)

set(_pkg "${PROJECT_BINARY_DIR}/python/resotherm")
pybind11_add_module(_resotherm MODULE
  src/module.cpp src/analysis_bindings.cpp src/model_bindings.cpp src/column_data.cpp src/python_words.cpp
  src/workflow_bindings.cpp)
target_link_libraries(_resotherm PRIVATE resotherm::resotherm fmt::fmt)
target_compile_options(_resotherm PRIVATE -Wall -Wextra)
set_target_properties(_resotherm PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${_pkg}")

file(GLOB _py CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/resotherm/*.py" "${CMAKE_CURRENT_SOURCE_DIR}/resotherm/*.pyi"
  "${CMAKE_CURRENT_SOURCE_DIR}/resotherm/py.typed")
set(_copied "")
foreach(_f ${_py})
  get_filename_component(_name ${_f} NAME)
  add_custom_command(OUTPUT "${_pkg}/${_name}"
    COMMAND ${CMAKE_COMMAND} -E copy_if_different "${_f}" "${_pkg}/${_name}"
    DEPENDS "${_f}" VERBATIM)
  list(APPEND _copied "${_pkg}/${_name}")
endforeach()
add_custom_target(resotherm_python ALL DEPENDS _resotherm ${_copied})

# pytest from ctest: one test per file in tests/python/, with the package,
# the command and the shared data found through the environment. Without
# numpy or pytest one test says so and is reported as skipped.
if(RESOTHERM_BUILD_TESTS)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import numpy, pytest"
    RESULT_VARIABLE _py_test_deps OUTPUT_QUIET ERROR_QUIET)
  set(_env "PYTHONPATH=${PROJECT_BINARY_DIR}/python"
           "RESOTHERM_EXE=$<TARGET_FILE:resotherm>"
           "RESOTHERM_SHARED_DIR=${RESOTHERM_SHARED_DIR}"
           "RESOTHERM_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  if(NOT _py_test_deps EQUAL 0)
    message(STATUS "resotherm: Python tests skipped (need python3-numpy and python3-pytest)")
    add_test(NAME python.skipped COMMAND ${CMAKE_COMMAND} -E echo
      "Python tests skipped: ${Python3_EXECUTABLE} lacks numpy or pytest (apt-get install python3-numpy python3-pytest)")
    set_tests_properties(python.skipped PROPERTIES SKIP_REGULAR_EXPRESSION "skipped")
  else()
    file(GLOB _py_tests CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/tests/python/test_*.py")
    foreach(_t ${_py_tests})
      get_filename_component(_name ${_t} NAME_WE)
      add_test(NAME python.${_name}
        COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider -rs "${_t}"
        WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}/tests/python")
      set_tests_properties(python.${_name} PROPERTIES ENVIRONMENT "${_env}")
    endforeach()
  endif()
endif()
