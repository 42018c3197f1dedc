# libFuzzer targets; configure with the `fuzz` preset (clang) and run `make fuzz`.
add_executable(ltl_parse_fuzzer ltl_parse_fuzzer.cc)
target_link_libraries(ltl_parse_fuzzer PRIVATE rtlplan::logic)
target_link_options(ltl_parse_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
