cmake_minimum_required(VERSION 3.21)
project(resotherm VERSION 0.2.0 LANGUAGES CXX
  DESCRIPTION "Temperature compensation of vibratory gyroscopes without a temperature sensor")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(PROJECT_IS_TOP_LEVEL)
  set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  endif()
endif()

# Tests, benchmarks and the install rules default on only when resotherm is
# the top-level project (not when a parent project add_subdirectory()s it).
option(RESOTHERM_BUILD_TESTS "Build the test suite (needs GoogleTest)" ${PROJECT_IS_TOP_LEVEL})
option(RESOTHERM_BUILD_BENCH "Build the Google Benchmark programs" ${PROJECT_IS_TOP_LEVEL})
option(RESOTHERM_BUILD_APP "Build the resotherm command (needs CLI11 and fmt)" ON)
option(RESOTHERM_INSTALL "Generate the install rules and the CMake package" ${PROJECT_IS_TOP_LEVEL})
option(RESOTHERM_BUILD_PYTHON "Build the Python package (needs pybind11-dev, python3-dev; skipped if missing)"
  ${PROJECT_IS_TOP_LEVEL})

# Reference data (NIST StRD, Stable32 results) lives outside the repository:
# ../shared beside the checkout, or /work/shared on the project's machines.
set(_shared "${PROJECT_SOURCE_DIR}/../shared")
if(NOT EXISTS "${_shared}/data")
  set(_shared "/work/shared")
endif()
set(RESOTHERM_SHARED_DIR "${_shared}" CACHE PATH "Folder holding the shared reference data (data/, docs/)")

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
# Boost.Math (header-only): χ² quantiles for the confidence intervals (analysis).
find_package(Boost 1.74 REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
# GNU Nettle (nettle-dev): the SHA-256 of a calibration's input log. Not
# OpenSSL's libcrypto: its 21 000 relocations cost every command ~4 ms at
# start-up, Nettle's 700 a fraction of that.
pkg_check_modules(NETTLE REQUIRED IMPORTED_TARGET GLOBAL nettle)
# FFTW (libfftw3-dev): FFT lag products for `adev --taus all`.
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET GLOBAL fftw3)

set(RESOTHERM_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)

# resotherm/version.hpp, generated from the project version.
configure_file(cmake/version.hpp.in "${PROJECT_BINARY_DIR}/include/resotherm/version.hpp" @ONLY)

include(GNUInstallDirs)
set(RESOTHERM_MODULES "")

# resotherm_module(<name> [DEPS ...]): a library per folder src/<name>/,
# public headers in include/resotherm/<name>/, exported as resotherm::<name>.
# Header-only modules become INTERFACE libraries.
function(resotherm_module name)
  cmake_parse_arguments(M "" "" "DEPS" ${ARGN})
  file(GLOB _src CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/src/${name}/*.cpp")
  set(_includes "$<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>"
                "$<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>"
                "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
  if(_src)
    add_library(resotherm_${name} STATIC ${_src})
    target_include_directories(resotherm_${name} PUBLIC ${_includes})
    target_compile_options(resotherm_${name} PRIVATE ${RESOTHERM_WARNINGS})
    target_link_libraries(resotherm_${name} PUBLIC ${M_DEPS})
  else()
    add_library(resotherm_${name} INTERFACE)
    target_include_directories(resotherm_${name} INTERFACE ${_includes})
    target_link_libraries(resotherm_${name} INTERFACE ${M_DEPS})
  endif()
  set_target_properties(resotherm_${name} PROPERTIES EXPORT_NAME ${name})
  add_library(resotherm::${name} ALIAS resotherm_${name})
  set(RESOTHERM_MODULES ${RESOTHERM_MODULES} resotherm_${name} PARENT_SCOPE)
endfunction()

# One-way dependencies (docs/architecture.md): core <- fit <- calib <- workflow <- app;
# model, io, analysis, sim and report sit beside them.
resotherm_module(core)
# Escaping of outside text for HTML, URLs, C source, terminals and shells (no dependencies).
resotherm_module(text)
# The calibrated model as plain values (header-only; MODEL.json is its serialisation).
resotherm_module(model DEPS resotherm::core)
resotherm_module(io DEPS resotherm::core resotherm::model resotherm::text nlohmann_json::nlohmann_json fmt::fmt Threads::Threads
  PkgConfig::NETTLE)
resotherm_module(fit DEPS resotherm::core Eigen3::Eigen fmt::fmt)
resotherm_module(calib DEPS resotherm::fit resotherm::core fmt::fmt)
resotherm_module(analysis DEPS resotherm::core Eigen3::Eigen Boost::headers PkgConfig::FFTW3 Threads::Threads fmt::fmt)
# No contraction: the AVX-512F clones of the deviations' loops (lane_sum.hpp)
# would otherwise fuse into FMA and round unlike the AVX2 and baseline ones.
target_compile_options(resotherm_analysis PRIVATE -ffp-contract=off)
resotherm_module(sim DEPS resotherm::core)
# Figures (gnuplot) and the HTML report, from the results of the others.
resotherm_module(report DEPS resotherm::io resotherm::analysis)
# The model as firmware (C99, PX4/ArduPilot parameters); no JSON, no io.
# No contraction: the host twins of the exported C round like the C does.
resotherm_module(firmware DEPS resotherm::core resotherm::model resotherm::text fmt::fmt)
target_compile_options(resotherm_firmware PRIVATE -ffp-contract=off)
# The calibration database and the lot's statistics: SOCI
# (libsoci-dev) with its sqlite3 backend linked privately (no public header
# includes SOCI) and its postgresql backend loaded by SOCI when a
# postgresql:// database is opened (found here so that it is known to be
# there).
find_path(RESOTHERM_SOCI_INCLUDE_DIR soci/soci.h)
find_library(RESOTHERM_SOCI_CORE soci_core)
find_library(RESOTHERM_SOCI_SQLITE3 soci_sqlite3)
find_library(RESOTHERM_SOCI_POSTGRESQL NAMES libsoci_postgresql.so.4.0)  # the file SOCI 4.0 opens
foreach(_v RESOTHERM_SOCI_INCLUDE_DIR RESOTHERM_SOCI_CORE RESOTHERM_SOCI_SQLITE3 RESOTHERM_SOCI_POSTGRESQL)
  if(NOT ${_v})
    message(FATAL_ERROR "resotherm: ${_v} not found (make deps installs libsoci-dev and libsqlite3-dev)")
  endif()
endforeach()
resotherm_module(db DEPS resotherm::io resotherm::model fmt::fmt nlohmann_json::nlohmann_json)
target_include_directories(resotherm_db PRIVATE ${RESOTHERM_SOCI_INCLUDE_DIR})
target_link_libraries(resotherm_db PRIVATE ${RESOTHERM_SOCI_SQLITE3} ${RESOTHERM_SOCI_CORE})
# SOCI's shared libraries do not export the typeinfo of their internal
# classes, which UBSan's vptr check refers to (make sanitize; the fuzz build
# does the same in the Makefile).
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=[^ ]*undefined")
  set_source_files_properties(src/db/soci_store.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=vptr)
endif()
# The pipelines a user runs (calibrate, compensate, Allan analysis, report,
# demo), each one call; the command-line app is argument parsing around them.
resotherm_module(workflow DEPS resotherm::io resotherm::calib resotherm::analysis resotherm::sim resotherm::report
  resotherm::firmware resotherm::db fmt::fmt Threads::Threads)

# resotherm::resotherm: every module, for users who want the whole library.
add_library(resotherm_all INTERFACE)
target_link_libraries(resotherm_all INTERFACE ${RESOTHERM_MODULES})
set_target_properties(resotherm_all PROPERTIES EXPORT_NAME resotherm)
add_library(resotherm::resotherm ALIAS resotherm_all)

if(RESOTHERM_BUILD_APP)
  find_package(CLI11 REQUIRED)
  file(GLOB _app_src CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/apps/resotherm/*.cpp")
  add_executable(resotherm ${_app_src})
  target_compile_options(resotherm PRIVATE ${RESOTHERM_WARNINGS})
  target_link_libraries(resotherm PRIVATE resotherm::resotherm CLI11::CLI11 fmt::fmt Threads::Threads)
endif()

if(RESOTHERM_INSTALL)
  include(CMakePackageConfigHelpers)
  install(TARGETS ${RESOTHERM_MODULES} resotherm_all EXPORT resothermTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  if(RESOTHERM_BUILD_APP)
    install(TARGETS resotherm RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
  install(DIRECTORY include/resotherm "${PROJECT_BINARY_DIR}/include/resotherm"
    DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  set(_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/resotherm)
  install(EXPORT resothermTargets NAMESPACE resotherm:: DESTINATION ${_cmake_dir})
  configure_package_config_file(cmake/resothermConfig.cmake.in
    "${PROJECT_BINARY_DIR}/resothermConfig.cmake" INSTALL_DESTINATION ${_cmake_dir})
  write_basic_package_version_file("${PROJECT_BINARY_DIR}/resothermConfigVersion.cmake"
    COMPATIBILITY SameMinorVersion)
  install(FILES "${PROJECT_BINARY_DIR}/resothermConfig.cmake" "${PROJECT_BINARY_DIR}/resothermConfigVersion.cmake"
    DESTINATION ${_cmake_dir})
  install(FILES LICENSE README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
endif()

if(RESOTHERM_BUILD_TESTS)
  # GoogleTest comes with `make test` (not `make demo`): without it the
  # library and the command still build.
  find_package(GTest QUIET)
  if(GTest_FOUND)
    enable_testing()
    add_subdirectory(tests)
  else()
    message(STATUS "resotherm: GoogleTest not found, tests not built (make test installs it)")
  endif()
endif()
if(RESOTHERM_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()
# The Python package (python/CMakeLists.txt; skipped with a message without
# pybind11 or python3-dev). Its pytest suite runs from ctest.
if(RESOTHERM_BUILD_PYTHON)
  if(RESOTHERM_BUILD_TESTS)
    enable_testing()
  endif()
  add_subdirectory(python)
endif()
