# Tests: GoogleTest under CTest, labelled unit / physics / integration / slow.
find_package(GTest REQUIRED CONFIG)
include(GoogleTest)

set(FF_TEST_PLUGIN_DIR ${CMAKE_BINARY_DIR}/test-plugins)
file(MAKE_DIRECTORY ${FF_TEST_PLUGIN_DIR})

# Deliberately broken plugins for the registry's refusal tests; kept out of the plugin folder.
function(ff_test_plugin name)
  add_library(${name} MODULE ${ARGN})
  target_link_libraries(${name} PRIVATE fingerforge-sdk)
  set_target_properties(${name} PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${FF_TEST_PLUGIN_DIR})
endfunction()
ff_test_plugin(test-plugin-good plugins/good.cpp)
ff_test_plugin(test-plugin-bad-version plugins/bad_version.cpp)
ff_test_plugin(test-plugin-bad-size plugins/bad_size.cpp)
ff_test_plugin(test-plugin-bad-interface plugins/bad_interface.cpp)
ff_test_plugin(test-plugin-no-entry plugins/no_entry.cpp)
ff_test_plugin(test-plugin-duplicate plugins/good.cpp)
# Engines that fail on purpose (fault injection), in their own folder: only the tests load them.
set(FF_FAULT_PLUGIN_DIR ${CMAKE_BINARY_DIR}/fault-plugins)
foreach(fault nan throw restless featureless)
  add_library(fault-engine-${fault} MODULE plugins/fault_engine.cpp)
  target_link_libraries(fault-engine-${fault} PRIVATE fingerforge-sdk)
  target_compile_definitions(fault-engine-${fault} PRIVATE FF_FAULT="${fault}")
  if(fault STREQUAL "featureless")
    target_compile_definitions(fault-engine-${fault} PRIVATE FF_FAULT_FEATURELESS)
  endif()
  set_target_properties(fault-engine-${fault} PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${FF_FAULT_PLUGIN_DIR}
    CXX_VISIBILITY_PRESET hidden)
endforeach()

set(FF_TEST_DEFS
  FF_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FF_BINARY_DIR="${CMAKE_BINARY_DIR}" FF_TEST_PLUGIN_DIR="${FF_TEST_PLUGIN_DIR}"
  FF_FAULT_PLUGIN_DIR="${FF_FAULT_PLUGIN_DIR}")

# Test suites whose name ends in "Slow" get the label `slow` instead (the README's test
# command skips them; run them with ctest -L slow).
function(ff_test name label)
  add_executable(${name} ${ARGN} support/test_support.cpp)
  target_link_libraries(${name} PRIVATE fingerforge GTest::gtest_main TBB::tbb nlohmann_json::nlohmann_json)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_compile_definitions(${name} PRIVATE ${FF_TEST_DEFS})
  # Slow: the CliSlow suites (the paper's full sweeps), and the grasp-protocol cases on
  # Simbody, whose compliant contact costs 20–200 s per case (its analytic and contact-physics
  # cases stay in the physics label: 3–90 s each).
  set(slow_tests "*Slow.*:*EngineGrasp.*/simbody")
  # a GTEST_SKIP shows as "Skipped" in ctest's summary, not as a pass
  set(skipped SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
  gtest_discover_tests(${name} TEST_FILTER "-${slow_tests}" PROPERTIES LABELS ${label} ${skipped} DISCOVERY_TIMEOUT 60)
  gtest_discover_tests(${name} TEST_FILTER "${slow_tests}" TEST_SUFFIX " (slow)" PROPERTIES LABELS slow TIMEOUT 3600 ${skipped}
                       DISCOVERY_TIMEOUT 60)
endfunction()

ff_test(unit_tests unit
  unit/mesh_io_test.cpp unit/mesh_test.cpp unit/scenario_test.cpp unit/registry_test.cpp unit/depth_image_test.cpp unit/contact_geometry_test.cpp unit/quality_test.cpp
  unit/sdk_digest_test.cpp unit/number_text_test.cpp unit/contact_reduction_test.cpp unit/friction_anchors_test.cpp unit/record_io_test.cpp unit/grasp_protocol_test.cpp unit/alignment_criterion_test.cpp
  unit/engine_comparison_test.cpp unit/documented_defaults_test.cpp)
target_link_libraries(unit_tests PRIVATE fcl)  # FCL: the exact reference of the contact-geometry tests
target_link_libraries(unit_tests PRIVATE qhull_r)  # Qhull's whole hull: the reference of W's nearest-facet search
ff_test(physics_tests physics physics/physics_test.cpp physics/grasp_test.cpp physics/contact_physics_test.cpp physics/capture_test.cpp
  physics/capture_physics_test.cpp)
add_dependencies(unit_tests test-plugin-good test-plugin-bad-version test-plugin-bad-size test-plugin-bad-interface test-plugin-no-entry test-plugin-duplicate ff-engine-ode ff-fingers-ifm-imprint ff-fingers-pfo-openscad)
# every engine plugin, built before the tests are listed: the physics tests run once per engine
# found, and EngineCoverage checks that "found" is every engine this build made
get_property(ff_engines_built GLOBAL PROPERTY FF_ENGINES_BUILT)
list(TRANSFORM ff_engines_built PREPEND ff-engine- OUTPUT_VARIABLE ff_engine_targets)
string(JOIN "," ff_engines_built_csv ${ff_engines_built})
target_compile_definitions(physics_tests PRIVATE FF_ENGINES_BUILT="${ff_engines_built_csv}")
add_dependencies(physics_tests ${ff_engine_targets} ff-fingers-ifm-imprint)
ff_test(fingers_tests unit unit/fingers_test.cpp unit/clearance_test.cpp unit/finger_mount_test.cpp unit/part_setup_test.cpp)
ff_test(design_tests unit unit/design_test.cpp)
add_dependencies(design_tests ff-optimizer-nlopt)
add_dependencies(fingers_tests ff-fingers-pfo-openscad ff-fingers-ifm-imprint ff-fingers-pfo-ifm)
ff_test(fault_tests integration integration/fault_test.cpp)
add_dependencies(fault_tests fingerforge-cli fault-engine-nan fault-engine-throw fault-engine-restless fault-engine-featureless ff-fingers-ifm-imprint)
ff_test(integration_tests integration integration/cli_test.cpp)
add_dependencies(integration_tests fingerforge-cli ff-engine-ode ff-engine-bullet ff-engine-simbody ff-fingers-pfo-openscad ff-fingers-ifm-imprint ff-fingers-pfo-ifm ff-optimizer-nlopt)
# MPI and job arrays: mpirun on loopback against the threaded run (needs the program's MPI build)
ff_test(distributed_tests integration integration/distributed_test.cpp)
add_dependencies(distributed_tests fingerforge-cli ff-engine-ode ff-fingers-pfo-openscad ff-optimizer-nlopt)
if(MPI_C_FOUND)
  target_compile_definitions(distributed_tests PRIVATE FF_TEST_MPI=1)
endif()
# The report's data through the program (its page is tested in a browser below)
ff_test(report_tests integration integration/report_test.cpp)
add_dependencies(report_tests fingerforge-cli ff-engine-ode ff-fingers-ifm-imprint)
# `fingerforge init`: proposals simulated, scenarios validated, mounted fingers, bad input
ff_test(init_tests integration integration/init_test.cpp)
add_dependencies(init_tests fingerforge-cli ff-engine-ode ff-fingers-ifm-imprint)
add_subdirectory(bench)

# The HTML report in a real browser (tests/report): two runs write report folders (fixtures),
# then node's test runner drives Debian's chromium through playwright-core over both; the
# screenshots land in report-artifacts/ of the build tree (CI keeps them).
if(FF_REPORT_ASSETS)
  set(ff_report_runs ${CMAKE_BINARY_DIR}/report-test)
  set(ff_cli $<TARGET_FILE:fingerforge-cli>)
  add_test(NAME report_run_design COMMAND sh -c
    "rm -rf '${ff_report_runs}/design' && '${ff_cli}' design '${PROJECT_SOURCE_DIR}/scenarios/cube/scenario.yaml' --method ifm --budget 3 --grasps 6 --align-every 1 --threads 2 -o '${ff_report_runs}/design'")
  add_test(NAME report_run_compare COMMAND sh -c
    "rm -rf '${ff_report_runs}/compare' && '${ff_cli}' compare '${PROJECT_SOURCE_DIR}/scenarios/cube/scenario.yaml' --engines ode,bullet --every 2 --threads 2 -o '${ff_report_runs}/compare'")
  set_tests_properties(report_run_design report_run_compare PROPERTIES FIXTURES_SETUP report_runs LABELS integration TIMEOUT 600)
  add_test(NAME report_browser COMMAND node --test ${CMAKE_CURRENT_SOURCE_DIR}/report/report_browser_test.mjs)
  set_tests_properties(report_browser PROPERTIES FIXTURES_REQUIRED report_runs LABELS integration TIMEOUT 300
    ENVIRONMENT "FF_REPORT_DIRS=${ff_report_runs}/design:${ff_report_runs}/compare;FF_REPORT_ARTIFACTS=${CMAKE_BINARY_DIR}/report-artifacts;FF_REPORT_WEB=${PROJECT_SOURCE_DIR}/core/report/web")
elseif(DEFINED ENV{CI})
  message(FATAL_ERROR "CI: the report's viewer is not built, so its browser test would not run (bash setup.sh installs its npm packages)")
endif()

# The plugin SDK from outside: the example plugin (tests/sdk/example-plugin) built against a
# `cmake --install`ed fingerforge, loaded and run by the program.
add_test(NAME Sdk.OutOfTreePluginBuildsAgainstTheInstalledSdkAndRuns
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sdk/out_of_tree.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(Sdk.OutOfTreePluginBuildsAgainstTheInstalledSdkAndRuns PROPERTIES LABELS integration TIMEOUT 600)

# No dangling reference: every docs/<name>.md named in the sources and docs exists, and every
# relative Markdown link resolves (tests/docs/check_links.sh).
add_test(NAME docs_links COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_links.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(docs_links PROPERTIES LABELS unit)
