# libfingerforge (shared) and the fingerforge program.
add_library(fingerforge SHARED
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
  src/batch_runner.cpp
  src/record_io.cpp
  src/grasp_sets.cpp
  src/printability.cpp
  src/finger_design.cpp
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
target_include_directories(fingerforge PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(fingerforge
  PUBLIC Eigen3::Eigen
  PRIVATE yaml-cpp urdfdom::urdfdom_model TBB::tbb qhull_r nlohmann_json::nlohmann_json OpenVDB::openvdb fcl CGAL::CGAL ${CMAKE_DL_LIBS})
target_compile_definitions(fingerforge PRIVATE
  FF_PLUGIN_BUILD_DIR="${FF_PLUGIN_BUILD_DIR}" FF_PLUGIN_INSTALL_DIR="${FF_PLUGIN_INSTALL_DIR}"
  FF_GRIPPERS_SOURCE_DIR="${FF_GRIPPERS_SOURCE_DIR}" FF_GRIPPERS_INSTALL_DIR="${FF_GRIPPERS_INSTALL_DIR}")
set_target_properties(fingerforge PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION 0)
install(TARGETS fingerforge LIBRARY DESTINATION lib)
install(DIRECTORY include/fingerforge DESTINATION include)
install(DIRECTORY ${FF_GRIPPERS_SOURCE_DIR}/ DESTINATION share/fingerforge/grippers FILES_MATCHING PATTERN "*.yaml")

add_executable(fingerforge-cli cli/main.cpp cli/common.cpp cli/cmd_plugins.cpp cli/cmd_mesh.cpp cli/cmd_validate.cpp cli/cmd_simulate.cpp cli/cmd_fingers.cpp cli/cmd_scene.cpp cli/cmd_evaluate.cpp cli/cmd_align.cpp cli/alignment_readings.cpp cli/cmd_design.cpp cli/cmd_compare.cpp cli/svg_plot.cpp cli/progress.cpp cli/report_json.cpp cli/session.cpp cli/mpi_run.cpp cli/shard.cpp cli/replays.cpp cli/html_report.cpp cli/cmd_init.cpp)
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
