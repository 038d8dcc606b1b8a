# The benchmark program behind tests/bench/run (not a test: it reports, it does not judge).
# bare_ode.cpp is the protocol on ODE alone (the reference row of the speed target), so the
# bench links ODE itself.
pkg_check_modules(BENCH_ODE REQUIRED IMPORTED_TARGET ode)
add_executable(fingerforge-bench bench_main.cpp bare_ode.cpp)
target_link_libraries(fingerforge-bench PRIVATE fingerforge PkgConfig::BENCH_ODE)
target_compile_definitions(fingerforge-bench PRIVATE FF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
