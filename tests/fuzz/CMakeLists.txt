# libFuzzer targets of the three readers of untrusted text. Built only with
# MICROCOMP_FUZZ=ON (clang); run by run_sanitized.sh, or by hand:
#   build/sanitize/build/tests/fuzz/fuzz_device -max_total_time=600 CORPUS validation/devices
foreach(name units csv device)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE microcomp::pipeline_input)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  microcomp_set_warnings(fuzz_${name})
endforeach()
