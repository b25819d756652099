# A parent project that add_subdirectory()s resotherm and links two of its
# modules: configures (resotherm's tests and install rules stay off), builds
# and runs the parent's program.
include(${CMAKE_CURRENT_LIST_DIR}/run_step.cmake)
file(REMOVE_RECURSE ${WORK_DIR})
run_step("configure parent" ${CMAKE_COMMAND} -S ${PARENT_DIR} -B ${WORK_DIR} -DCMAKE_BUILD_TYPE=Release
         -DRESOTHERM_SOURCE=${SOURCE_DIR})
if(EXISTS ${WORK_DIR}/resotherm/tests)
  message(FATAL_ERROR "resotherm's tests were configured inside a parent project")
endif()
run_step("build parent" ${CMAKE_COMMAND} --build ${WORK_DIR} --target parent_app -j 2)
run_step("run parent" ${WORK_DIR}/parent_app)
