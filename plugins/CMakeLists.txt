# plugins: finger generators and optimizers, one folder each. Code two generators share is
# compiled once, as object libraries (position independent, hidden like the plugins).
function(ff_plugin_objects target)
  add_library(${target} OBJECT ${ARGN})
  target_link_libraries(${target} PRIVATE fingerforge-sdk)
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden)
endfunction()
ff_plugin_objects(ff-pfo-render fingers/pfo-openscad/pfo_render.cpp)
ff_plugin_objects(ff-imprint fingers/ifm-imprint/imprint.cpp fingers/ifm-imprint/height_field_solid.cpp)

ff_add_plugin(ff-fingers-pfo-openscad fingers/pfo-openscad/pfo_openscad.cpp $<TARGET_OBJECTS:ff-pfo-render>)
ff_add_plugin(ff-fingers-ifm-imprint fingers/ifm-imprint/ifm_imprint.cpp fingers/ifm-imprint/base_size.cpp $<TARGET_OBJECTS:ff-imprint>)
ff_add_plugin(ff-fingers-pfo-ifm fingers/pfo-ifm/pfo_ifm.cpp $<TARGET_OBJECTS:ff-pfo-render> $<TARGET_OBJECTS:ff-imprint>)
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt)
ff_add_plugin(ff-optimizer-nlopt optimizers/nlopt/nlopt_optimizer.cpp)
target_link_libraries(ff-optimizer-nlopt PRIVATE PkgConfig::NLOPT)
