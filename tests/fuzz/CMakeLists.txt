# libFuzzer targets (configure with -DFF_FUZZ=ON and clang; tests/fuzz/run does it all).
foreach(target mesh scenario urdf)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE fingerforge)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
