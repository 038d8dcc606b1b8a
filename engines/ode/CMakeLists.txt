pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
ff_add_plugin(ff-engine-ode ode_engine.cpp)
target_link_libraries(ff-engine-ode PRIVATE PkgConfig::ODE)
