include(GoogleTest)

# One test program per module: tests/<module>/*_test.cpp -> test_<module>,
# linked to that module only. tests/app/ holds the command-line tests, which
# run the built `resotherm` (linked to io only, for its number formatting). Tests find the binary, the shared reference data
# and a scratch folder through these definitions.
# Options for the test programs only, after the build type's (make sanitize
# gives -O0: the tests' own code compiles in half the time, the library under
# test keeps -O1).
set(RESOTHERM_TEST_CXX_FLAGS "" CACHE STRING "Extra compile options of the test programs")
separate_arguments(RESOTHERM_TEST_CXX_FLAGS)
set(_module_libs
  core     resotherm::core
  model    resotherm::model
  text     resotherm::text
  io       resotherm::io
  fit      resotherm::fit
  calib    resotherm::calib
  analysis resotherm::analysis
  sim      resotherm::sim
  report   resotherm::report
  firmware resotherm::firmware
  workflow resotherm::workflow
  db       resotherm::db
  app      resotherm::io)
list(LENGTH _module_libs _n)
math(EXPR _last "${_n} - 1")
foreach(_i RANGE 0 ${_last} 2)
  list(GET _module_libs ${_i} module)
  math(EXPR _j "${_i} + 1")
  list(GET _module_libs ${_j} lib)
  file(GLOB _tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${module}/*_test.cpp")
  if(NOT _tests)
    continue()
  endif()
  add_executable(test_${module} ${_tests})
  target_compile_options(test_${module} PRIVATE -Wall -Wextra ${RESOTHERM_TEST_CXX_FLAGS})
  target_include_directories(test_${module} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  target_compile_definitions(test_${module} PRIVATE
    RESOTHERM_EXE="$<TARGET_FILE:resotherm>"
    RESOTHERM_SHARED_DIR="${RESOTHERM_SHARED_DIR}"
    RESOTHERM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    RESOTHERM_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")
  target_link_libraries(test_${module} PRIVATE ${lib} GTest::gtest GTest::gtest_main
    nlohmann_json::nlohmann_json fmt::fmt)
  # Only the command-line tests (and the StrdCommand tests of fit) run the binary.
  add_dependencies(test_${module} resotherm)
  gtest_discover_tests(test_${module} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "RESOTHERM_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}/tmp")
endforeach()

# The total-family tests read the gzipped Stable32 inputs (Cs 5071A, GPS) with zlib.
if(TARGET test_analysis)
  find_package(ZLIB REQUIRED)
  target_link_libraries(test_analysis PRIVATE ZLIB::ZLIB)
endif()

# The embeddable core must compile without exceptions or RTTI (docs/architecture.md).
add_executable(test_core_no_exceptions core/no_exceptions_check.cpp)
target_link_libraries(test_core_no_exceptions PRIVATE resotherm::core)
target_compile_options(test_core_no_exceptions PRIVATE -fno-exceptions -fno-rtti ${RESOTHERM_WARNINGS} -Werror)
add_test(NAME core.compiles_without_exceptions COMMAND test_core_no_exceptions)

# The exported C is compiled and run by the firmware tests: the host C
# compiler, and the Cortex-M4F toolchain and QEMU when present (tests that
# need them skip, saying so, when they are not).
if(TARGET test_firmware)
  # They also write models (io) and compare with the core compensator.
  target_link_libraries(test_firmware PRIVATE resotherm::io resotherm::core)
  find_program(RESOTHERM_HOST_CC NAMES gcc cc)
  find_program(RESOTHERM_ARM_CC arm-none-eabi-gcc)
  find_program(RESOTHERM_ARM_OBJDUMP arm-none-eabi-objdump)
  find_program(RESOTHERM_ARM_SIZE arm-none-eabi-size)
  find_program(RESOTHERM_QEMU_ARM qemu-system-arm)
  foreach(tool RESOTHERM_HOST_CC RESOTHERM_ARM_CC RESOTHERM_ARM_OBJDUMP RESOTHERM_ARM_SIZE RESOTHERM_QEMU_ARM)
    if(NOT ${tool})
      set(${tool} "")
    endif()
  endforeach()
  target_compile_definitions(test_firmware PRIVATE
    RESOTHERM_HOST_CC="${RESOTHERM_HOST_CC}"
    RESOTHERM_ARM_CC="${RESOTHERM_ARM_CC}"
    RESOTHERM_ARM_OBJDUMP="${RESOTHERM_ARM_OBJDUMP}"
    RESOTHERM_ARM_SIZE="${RESOTHERM_ARM_SIZE}"
    RESOTHERM_QEMU_ARM="${RESOTHERM_QEMU_ARM}"
    RESOTHERM_FIRMWARE_TARGET_DIR="${CMAKE_CURRENT_SOURCE_DIR}/firmware/target")
  target_compile_options(test_firmware PRIVATE -ffp-contract=off)
endif()

add_subdirectory(package)
