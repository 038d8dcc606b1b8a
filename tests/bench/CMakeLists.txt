# The benchmark program behind tests/bench/run (not a test: it reports, it does not judge).
add_executable(fingerforge-bench bench_main.cpp)
target_link_libraries(fingerforge-bench PRIVATE fingerforge)
target_compile_definitions(fingerforge-bench PRIVATE FF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
