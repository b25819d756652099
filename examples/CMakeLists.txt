# resotherm's examples: a standalone project built against an installed
# resotherm (find_package), each program one thing a user does first.
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=<prefix>
#   cmake --build build-examples && ctest --test-dir build-examples
cmake_minimum_required(VERSION 3.21)
project(resotherm_examples LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(resotherm 0.2 REQUIRED)

foreach(example calibrate_log compensate_file allan_analysis write_report)
  add_executable(${example} ${example}.cpp)
  target_link_libraries(${example} PRIVATE resotherm::workflow)
endforeach()

# Run in order, in one folder: each uses what the one before wrote.
enable_testing()
set(_dir ${CMAKE_CURRENT_BINARY_DIR}/example-run)
file(MAKE_DIRECTORY ${_dir})
add_test(NAME calibrate_log COMMAND calibrate_log WORKING_DIRECTORY ${_dir})
add_test(NAME compensate_file COMMAND compensate_file WORKING_DIRECTORY ${_dir})
add_test(NAME allan_analysis COMMAND allan_analysis WORKING_DIRECTORY ${_dir})
add_test(NAME write_report COMMAND write_report WORKING_DIRECTORY ${_dir})
set_tests_properties(compensate_file PROPERTIES DEPENDS calibrate_log)
set_tests_properties(allan_analysis PROPERTIES DEPENDS compensate_file)
set_tests_properties(write_report PROPERTIES DEPENDS allan_analysis)
