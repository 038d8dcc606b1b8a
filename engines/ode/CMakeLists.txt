pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
# One concept per file: world.hpp lists the parts.
ff_add_plugin(ff-engine-ode ode_engine.cpp settings.cpp binding.cpp world.cpp coulomb.cpp friction_guess.cpp
              friction_patches.cpp sleep.cpp)
target_link_libraries(ff-engine-ode PRIVATE PkgConfig::ODE)
