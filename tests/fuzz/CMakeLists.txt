# libFuzzer targets (clang only): cmake -DNK_FUZZ=ON with CXX=clang++; scripts/fuzz.sh does it all.
foreach(target nk_text refractiveindex_yaml scene_json)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE nkrender_core)
  target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
