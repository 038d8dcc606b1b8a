# plugins: finger generators and optimizers, one folder each
ff_add_plugin(ff-fingers-pfo-openscad fingers/pfo-openscad/pfo_openscad.cpp)
ff_add_plugin(ff-fingers-ifm-imprint fingers/ifm-imprint/ifm_imprint.cpp fingers/ifm-imprint/imprint.cpp fingers/ifm-imprint/height_field_solid.cpp)
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt)
ff_add_plugin(ff-optimizer-nlopt optimizers/nlopt/nlopt_optimizer.cpp)
target_link_libraries(ff-optimizer-nlopt PRIVATE PkgConfig::NLOPT)
