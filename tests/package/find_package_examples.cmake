# cmake --install into a fresh prefix, then examples/ configured with
# find_package(resotherm) against it, built, and run (its own ctest).
include(${CMAKE_CURRENT_LIST_DIR}/run_step.cmake)
file(REMOVE_RECURSE ${WORK_DIR})
run_step("install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/prefix)
if(NOT EXISTS ${WORK_DIR}/prefix/lib/cmake/resotherm/resothermConfig.cmake)
  message(FATAL_ERROR "no resothermConfig.cmake under the prefix")
endif()
run_step("configure examples" ${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples -B ${WORK_DIR}/examples
         -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix)
run_step("build examples" ${CMAKE_COMMAND} --build ${WORK_DIR}/examples -j 2)
run_step("run examples" ${CMAKE_CTEST_COMMAND} --test-dir ${WORK_DIR}/examples --output-on-failure)
