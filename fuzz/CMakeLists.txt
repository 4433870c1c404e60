# libFuzzer targets (clang; configure with -DHFDIB_BUILD_FUZZERS=ON, scripts/fuzz.sh). The whole
# build is instrumented for coverage and AddressSanitizer + UndefinedBehaviorSanitizer.
foreach(target case ct mesh vdb checkpoint)
  add_executable(fuzz_${target} fuzz_${target}.cc)
  target_link_libraries(fuzz_${target} PRIVATE hfdib_run hfdib_geometry)
  target_include_directories(fuzz_${target} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
