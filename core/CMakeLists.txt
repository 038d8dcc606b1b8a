# The plugin SDK: header-only (include/fingerforge/sdk), the one thing plugins build against.
# Installed with its CMake package (find_package(fingerforge) → fingerforge::sdk and
# fingerforge_add_plugin; cmake/fingerforgeConfig.cmake.in).
add_library(fingerforge-sdk INTERFACE)
target_include_directories(fingerforge-sdk INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(fingerforge-sdk INTERFACE Eigen3::Eigen)
target_compile_features(fingerforge-sdk INTERFACE cxx_std_17)
set_target_properties(fingerforge-sdk PROPERTIES EXPORT_NAME sdk)
add_library(fingerforge::sdk ALIAS fingerforge-sdk)
# Every SDK header compiles on its own as C++17 (what docs/plugins.md promises plugin authors).
file(GLOB ff_sdk_headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/include/fingerforge/sdk/*.hpp)
set(ff_sdk_header_checks)
foreach(h ${ff_sdk_headers})
  get_filename_component(n ${h} NAME_WE)
  file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/sdk-header-check/${n}.cpp CONTENT "#include \"fingerforge/sdk/${n}.hpp\"\n")
  list(APPEND ff_sdk_header_checks ${CMAKE_CURRENT_BINARY_DIR}/sdk-header-check/${n}.cpp)
endforeach()
add_library(ff-sdk-headers-cxx17 OBJECT ${ff_sdk_header_checks})
target_link_libraries(ff-sdk-headers-cxx17 PRIVATE fingerforge-sdk)
set_target_properties(ff-sdk-headers-cxx17 PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
install(TARGETS fingerforge-sdk EXPORT fingerforgeTargets)
install(DIRECTORY include/fingerforge/sdk DESTINATION include/fingerforge)
install(EXPORT fingerforgeTargets NAMESPACE fingerforge:: DESTINATION lib/cmake/fingerforge)
include(CMakePackageConfigHelpers)
set(FF_PLUGIN_INSTALL_RELDIR lib/fingerforge/plugins)
configure_package_config_file(cmake/fingerforgeConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/fingerforgeConfig.cmake
  INSTALL_DESTINATION lib/cmake/fingerforge PATH_VARS FF_PLUGIN_INSTALL_RELDIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/fingerforgeConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/fingerforgeConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/fingerforgeConfigVersion.cmake
  DESTINATION lib/cmake/fingerforge)

# libfingerforge: core, a static library of the fingerforge program and the tests. Nothing of
# it is exported to plugins (they link none of it: see ff_add_plugin), so its internals can
# change without touching any plugin; what plugins see is the SDK above.
add_library(fingerforge STATIC
  src/pose.cpp
  src/mesh.cpp
  src/mesh_io.cpp
  src/meshes.cpp
  src/process.cpp
  src/scad.cpp
  src/registry.cpp
  src/engine_features.cpp
  src/yaml_fields.cpp
  src/alignment_criterion.cpp
  src/alignment_readings.cpp
  src/engine_comparison.cpp
  src/scenario.cpp
  src/depth_image.cpp
  src/solid_field.cpp
  src/field_contacts.cpp
  src/fingers.cpp
  src/clearance.cpp
  src/finger_mount.cpp
  src/solid_boolean.cpp
  src/gripper_preset.cpp
  src/part_setup.cpp
  src/grasp.cpp
  src/capture.cpp
  src/world_pool.cpp
  src/batch_runner.cpp
  src/record_io.cpp
  src/grasp_sets.cpp
  src/printability.cpp
  src/finger_design.cpp
  src/finger_host.cpp
  src/evaluation.cpp
  src/design.cpp
  src/physics_checks.cpp
  src/quality/outcomes.cpp
  src/quality/coverage.cpp
  src/quality/alignment.cpp
  src/quality/wrench.cpp
  src/quality/stress.cpp
  src/quality/evaluate.cpp
)
# GCC 12 with the sanitizers (-O2 -fsanitize=address,undefined) reports -Wmaybe-uninitialized inside
# CGAL's Epic_converter (it returns a default-constructed Triangle_3 paired with `false`, never read
# then): a false positive in a system header's instantiation, off for the two CGAL files only.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")  # clang (the fuzz build) has no such warning
  set_source_files_properties(src/finger_mount.cpp src/solid_boolean.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
endif()
target_link_libraries(fingerforge
  PUBLIC fingerforge-sdk
  PRIVATE yaml-cpp urdfdom::urdfdom_model TBB::tbb qhull_r nlohmann_json::nlohmann_json OpenVDB::openvdb fcl CGAL::CGAL ${CMAKE_DL_LIBS})
target_compile_definitions(fingerforge PRIVATE
  FF_PLUGIN_BUILD_DIR="${FF_PLUGIN_BUILD_DIR}" FF_PLUGIN_INSTALL_DIR="${FF_PLUGIN_INSTALL_DIR}"
  FF_GRIPPERS_SOURCE_DIR="${FF_GRIPPERS_SOURCE_DIR}" FF_GRIPPERS_INSTALL_DIR="${FF_GRIPPERS_INSTALL_DIR}")
install(DIRECTORY ${FF_GRIPPERS_SOURCE_DIR}/ DESTINATION share/fingerforge/grippers FILES_MATCHING PATTERN "*.yaml")

add_executable(fingerforge-cli cli/main.cpp cli/common.cpp cli/cmd_plugins.cpp cli/cmd_mesh.cpp cli/cmd_validate.cpp cli/cmd_simulate.cpp cli/cmd_fingers.cpp cli/cmd_scene.cpp cli/cmd_evaluate.cpp cli/cmd_align.cpp cli/cmd_design.cpp cli/cmd_compare.cpp cli/svg_plot.cpp cli/progress.cpp cli/report_json.cpp cli/session.cpp cli/mpi_run.cpp cli/shard.cpp cli/replays.cpp cli/html_report.cpp cli/cmd_init.cpp)
set_target_properties(fingerforge-cli PROPERTIES OUTPUT_NAME fingerforge RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_link_libraries(fingerforge-cli PRIVATE fingerforge CLI11::CLI11 nlohmann_json::nlohmann_json TBB::tbb)
target_compile_definitions(fingerforge-cli PRIVATE FF_BUILD_ID="${FF_BUILD_ID}"
  FF_REPORT_BUILD_DIR="${FF_REPORT_BUILD_DIR}" FF_REPORT_INSTALL_DIR="${FF_REPORT_INSTALL_DIR}")
if(MPI_C_FOUND)
  target_link_libraries(fingerforge-cli PRIVATE MPI::MPI_C)
  target_compile_definitions(fingerforge-cli PRIVATE FF_WITH_MPI=1)
endif()
install(TARGETS fingerforge-cli RUNTIME DESTINATION bin)

# The report's bundled viewer: node + esbuild over core/report/web (its npm packages are
# installed by setup.sh). Without them the program builds and runs, and says, when a command
# would write a report, what to install.
set(FF_REPORT_WEB ${CMAKE_CURRENT_SOURCE_DIR}/report/web)
find_program(FF_NODE node)
if(FF_NODE AND EXISTS ${FF_REPORT_WEB}/node_modules/esbuild AND EXISTS ${FF_REPORT_WEB}/node_modules/three)
  file(GLOB FF_REPORT_SOURCES ${FF_REPORT_WEB}/src/*)
  add_custom_command(
    OUTPUT ${FF_REPORT_BUILD_DIR}/fingerforge-report.js ${FF_REPORT_BUILD_DIR}/fingerforge-report.css
    COMMAND ${FF_NODE} ${FF_REPORT_WEB}/build.mjs ${FF_REPORT_BUILD_DIR}
    DEPENDS ${FF_REPORT_SOURCES} ${FF_REPORT_WEB}/build.mjs ${FF_REPORT_WEB}/package-lock.json
    COMMENT "Bundling the report viewer (three.js, uPlot) with esbuild")
  add_custom_target(report-assets ALL DEPENDS ${FF_REPORT_BUILD_DIR}/fingerforge-report.js)
  install(FILES ${FF_REPORT_BUILD_DIR}/fingerforge-report.js ${FF_REPORT_BUILD_DIR}/fingerforge-report.css
          DESTINATION share/fingerforge/report)
  set(FF_REPORT_ASSETS ON PARENT_SCOPE)
else()
  message(WARNING "The HTML report's viewer is not built: node or the npm packages of core/report/web are missing "
                  "(bash setup.sh installs them: npm ci in core/report/web). Commands will write no report.")
  set(FF_REPORT_ASSETS OFF PARENT_SCOPE)
endif()
