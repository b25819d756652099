cmake_minimum_required(VERSION 3.20)
project(resotherm VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(RESOTHERM_BUILD_TESTS "Build the test suite" ON)
option(RESOTHERM_BUILD_BENCH "Build the Google Benchmark programs" ON)

# Reference data (NIST StRD, Stable32 results) lives outside the repository:
# ../shared beside the checkout, or /work/shared on the project's machines.
set(_shared "${CMAKE_SOURCE_DIR}/../shared")
if(NOT EXISTS "${_shared}/data")
  set(_shared "/work/shared")
endif()
set(RESOTHERM_SHARED_DIR "${_shared}" CACHE PATH "Folder holding the shared reference data (data/, docs/)")

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
# Boost.Math (header-only): χ² quantiles for the confidence intervals (analysis).
find_package(Boost 1.74 REQUIRED)

set(RESOTHERM_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)

# resotherm_module(<name> [DEPS ...]): a library per folder src/<name>/,
# public headers in include/resotherm/<name>/. Header-only modules become
# INTERFACE libraries.
function(resotherm_module name)
  cmake_parse_arguments(M "" "" "DEPS" ${ARGN})
  file(GLOB _src CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/src/${name}/*.cpp")
  if(_src)
    add_library(resotherm_${name} STATIC ${_src})
    target_include_directories(resotherm_${name} PUBLIC "${CMAKE_SOURCE_DIR}/include")
    target_compile_options(resotherm_${name} PRIVATE ${RESOTHERM_WARNINGS})
    target_link_libraries(resotherm_${name} PUBLIC ${M_DEPS})
  else()
    add_library(resotherm_${name} INTERFACE)
    target_include_directories(resotherm_${name} INTERFACE "${CMAKE_SOURCE_DIR}/include")
    target_link_libraries(resotherm_${name} INTERFACE ${M_DEPS})
  endif()
  add_library(resotherm::${name} ALIAS resotherm_${name})
endfunction()

# One-way dependencies (design §3): core <- fit <- calib <- app;
# io, analysis and sim sit beside them.
resotherm_module(core)
find_package(Threads REQUIRED)
resotherm_module(io DEPS resotherm::core nlohmann_json::nlohmann_json Threads::Threads)
resotherm_module(fit DEPS resotherm::core Eigen3::Eigen)
resotherm_module(calib DEPS resotherm::fit resotherm::core)
# FFTW (libfftw3-dev): FFT lag products for `adev --taus all`.
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
resotherm_module(analysis DEPS Eigen3::Eigen Boost::headers PkgConfig::FFTW3 Threads::Threads)
resotherm_module(sim DEPS resotherm::core)
# Figures (gnuplot) and the HTML report, from the results of the others.
resotherm_module(report DEPS resotherm::io resotherm::analysis)
# The model as firmware (C99, PX4/ArduPilot parameters); no JSON, no io.
# No contraction: the host twins of the exported C round like the C does.
resotherm_module(firmware DEPS fmt::fmt)
target_compile_options(resotherm_firmware PRIVATE -ffp-contract=off)

file(GLOB _app_src CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/apps/resotherm/*.cpp")
add_executable(resotherm ${_app_src})
target_compile_options(resotherm PRIVATE ${RESOTHERM_WARNINGS})
target_compile_definitions(resotherm PRIVATE RESOTHERM_VERSION="${PROJECT_VERSION}")
target_link_libraries(resotherm PRIVATE
  resotherm::core resotherm::io resotherm::fit resotherm::calib
  resotherm::analysis resotherm::sim resotherm::report resotherm::firmware CLI11::CLI11 fmt::fmt Threads::Threads)

if(RESOTHERM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(RESOTHERM_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()
