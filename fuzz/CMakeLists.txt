# libFuzzer targets; configure with the `fuzz` preset (clang) and run `make fuzz`.
foreach(target ltl_parse_fuzzer hoa_read_fuzzer)
  add_executable(${target} ${target}.cc)
  target_link_libraries(${target} PRIVATE rtlplan::automata rtlplan::logic)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
