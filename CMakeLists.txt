# fingerforge: designs parallel-jaw gripper fingers in simulation.
# Layout: core/ (library + CLI), engines/ (physics plugins), plugins/ (fingers, optimizers),
# scenarios/, tests/, docs/.
cmake_minimum_required(VERSION 3.25)
project(fingerforge VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(FF_WERROR "Treat warnings as errors (.ci/run turns it on: FF_WERROR=ON bash setup.sh test)" OFF)
option(FF_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FF_FUZZ "Build the libFuzzer targets of tests/fuzz (needs clang; implies the sanitizers)" OFF)

add_compile_options(-Wall -Wextra -Wpedantic)
if(FF_WERROR)
  add_compile_options(-Werror)
endif()
if(FF_SANITIZE OR FF_FUZZ)
  # UBSan reports are errors, not warnings: a test run under the sanitizers fails on the first.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(FF_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# Every plugin (engines, finger generators, optimizers) lands in one folder of the build tree;
# the registry searches it first (see core/src/registry.cpp).
set(FF_PLUGIN_BUILD_DIR ${CMAKE_BINARY_DIR}/plugins)
set(FF_PLUGIN_INSTALL_DIR ${CMAKE_INSTALL_PREFIX}/lib/fingerforge/plugins)
file(MAKE_DIRECTORY ${FF_PLUGIN_BUILD_DIR})

# The HTML report's viewer (three.js + uPlot, bundled into one script by esbuild from the npm
# packages that setup.sh installs into core/report/web/node_modules: docs/report.md).
set(FF_REPORT_BUILD_DIR ${CMAKE_BINARY_DIR}/report-assets)
set(FF_REPORT_INSTALL_DIR ${CMAKE_INSTALL_PREFIX}/share/fingerforge/report)
# Gripper presets (scenarios/grippers): read in place from a build tree, installed beside the report.
set(FF_GRIPPERS_SOURCE_DIR ${CMAKE_SOURCE_DIR}/scenarios/grippers)
set(FF_GRIPPERS_INSTALL_DIR ${CMAKE_INSTALL_PREFIX}/share/fingerforge/grippers)

find_package(Eigen3 3.4 REQUIRED CONFIG)
find_package(yaml-cpp REQUIRED CONFIG)
find_package(nlohmann_json 3 REQUIRED CONFIG)
find_package(CLI11 REQUIRED CONFIG)
find_package(urdfdom REQUIRED CONFIG)
find_package(TBB REQUIRED CONFIG)
find_package(PkgConfig REQUIRED)
# OpenVDB 10 (libopenvdb-dev) ships its FindOpenVDB.cmake in a folder of its own; it also wants
# libboost-iostreams-dev. The distance fields of the contact geometry (core/src/solid_field.cpp).
list(APPEND CMAKE_MODULE_PATH /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/OpenVDB)
find_package(OpenVDB REQUIRED)
# FCL: exact mesh distances, the independent reference the tests hold the distance fields
# against (its fcl.pc forces C++11: the CMake config instead).
find_package(fcl CONFIG REQUIRED)
# CGAL (header-only, Debian libcgal-dev 5.5) for the exact booleans of finger mounts. Its config
# declares option(BUILD_TESTING OFF) (CGAL_add_test.cmake): CTest's option comes first so that a
# fresh build tree still has its tests.
include(CTest)
find_package(CGAL CONFIG REQUIRED)
find_program(OPENSCAD_EXECUTABLE openscad)
# Open MPI (libopenmpi-dev, openmpi-bin): grasp batches shared out over ranks under mpirun
# (core/cli/mpi_run.cpp). Optional: without it the program runs on threads only.
option(FF_WITH_MPI "Build MPI support into the fingerforge program when MPI is found" ON)
if(FF_WITH_MPI)
  enable_language(C)  # FindMPI probes through the C wrapper compiler
  find_package(MPI COMPONENTS C)
endif()
# What built this program, written into shard files (merge refuses shards of another build).
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
  OUTPUT_VARIABLE FF_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE _ff_git)
if(NOT _ff_git EQUAL 0)
  set(FF_GIT_COMMIT "nogit")
endif()
set(FF_BUILD_ID "${PROJECT_VERSION}-${FF_GIT_COMMIT}-${CMAKE_CXX_COMPILER_ID}${CMAKE_CXX_COMPILER_VERSION}-${CMAKE_BUILD_TYPE}")

# A plugin is a MODULE library placed in the plugin folder. It is built against the SDK alone
# (core/include/fingerforge/sdk, header-only: target fingerforge-sdk) and links nothing of
# core; --no-undefined turns a call into core's internals into a link error here rather than a
# refusal at load time. (Not under the sanitizers: their runtime resolves in the program.)
function(ff_add_plugin target)
  add_library(${target} MODULE ${ARGN})
  target_link_libraries(${target} PRIVATE fingerforge-sdk)
  set_target_properties(${target} PROPERTIES PREFIX "" OUTPUT_NAME ${target}
    LIBRARY_OUTPUT_DIRECTORY ${FF_PLUGIN_BUILD_DIR}
    CXX_VISIBILITY_PRESET hidden)
  if(NOT FF_SANITIZE AND NOT FF_FUZZ)
    target_link_options(${target} PRIVATE LINKER:--no-undefined)
  endif()
  install(TARGETS ${target} LIBRARY DESTINATION lib/fingerforge/plugins)
  # the engines built, by registry name: the physics tests check that each one loaded
  if(target MATCHES "^ff-engine-(.+)$")
    set_property(GLOBAL APPEND PROPERTY FF_ENGINES_BUILT ${CMAKE_MATCH_1})
  endif()
endfunction()

add_subdirectory(core)
add_subdirectory(engines)
add_subdirectory(plugins)

if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
if(FF_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
