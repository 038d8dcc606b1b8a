pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
ff_add_plugin(ff-engine-bullet bullet_engine.cpp)
target_link_libraries(ff-engine-bullet PRIVATE PkgConfig::BULLET)
