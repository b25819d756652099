find_package(GTest REQUIRED)
include(GoogleTest)

# One test program per module: tests/<module>/*_test.cpp -> test_<module>.
# Tests find the binary, the shared reference data and a scratch folder
# through these definitions.
foreach(module core io fit calib analysis sim report firmware app)
  file(GLOB _tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${module}/*_test.cpp")
  if(NOT _tests)
    continue()
  endif()
  add_executable(test_${module} ${_tests})
  target_compile_options(test_${module} PRIVATE -Wall -Wextra)
  target_include_directories(test_${module} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  target_compile_definitions(test_${module} PRIVATE
    RESOTHERM_EXE="$<TARGET_FILE:resotherm>"
    RESOTHERM_SHARED_DIR="${RESOTHERM_SHARED_DIR}"
    RESOTHERM_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    RESOTHERM_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")
  target_link_libraries(test_${module} PRIVATE
    resotherm::core resotherm::io resotherm::fit resotherm::calib
    resotherm::analysis resotherm::sim resotherm::report resotherm::firmware GTest::gtest GTest::gtest_main
    nlohmann_json::nlohmann_json fmt::fmt)
  add_dependencies(test_${module} resotherm)
  gtest_discover_tests(test_${module} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "RESOTHERM_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}/tmp")
endforeach()

# The embeddable core must compile without exceptions or RTTI (design §3).
add_executable(test_core_no_exceptions core/no_exceptions_check.cpp)
target_link_libraries(test_core_no_exceptions PRIVATE resotherm::core)
target_compile_options(test_core_no_exceptions PRIVATE -fno-exceptions -fno-rtti ${RESOTHERM_WARNINGS} -Werror)
add_test(NAME core.compiles_without_exceptions COMMAND test_core_no_exceptions)

# The exported C is compiled and run by the firmware tests: the host C
# compiler, and the Cortex-M4F toolchain and QEMU when present (tests that
# need them skip, saying so, when they are not).
if(TARGET test_firmware)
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
