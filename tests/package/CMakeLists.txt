# resotherm as other projects consume it: the installed package
# (find_package, with examples/ built and run against it) and
# add_subdirectory from a parent project.
add_test(NAME package.find_package_examples
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBUILD_DIR=${PROJECT_BINARY_DIR}
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/find_package -P ${CMAKE_CURRENT_SOURCE_DIR}/find_package_examples.cmake)
add_test(NAME package.add_subdirectory
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/add_subdirectory
          -DPARENT_DIR=${CMAKE_CURRENT_SOURCE_DIR}/parent -P ${CMAKE_CURRENT_SOURCE_DIR}/add_subdirectory.cmake)
set_tests_properties(package.find_package_examples package.add_subdirectory PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)
