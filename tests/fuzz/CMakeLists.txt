# libFuzzer targets (clang, -DMDPO_FUZZ=ON; scripts/fuzz builds and runs them): the tensor archive
# loader, the config JSON reader and the flag parser, each with a seed corpus in corpus/<name>.
foreach(target archive config flags)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE mdpo::rl)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
