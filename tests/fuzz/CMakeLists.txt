# The committed fuzz corpora (tests/fuzz/corpus/TARGET, grown by scripts/fuzz.sh) replayed through
# the fuzz targets with a plain main (ReplayMain.cc), so every build and CI run them.
foreach(target case ct mesh vdb checkpoint)
  add_executable(replay_${target} ${PROJECT_SOURCE_DIR}/fuzz/fuzz_${target}.cc ReplayMain.cc)
  target_link_libraries(replay_${target} PRIVATE hfdib_run hfdib_geometry)
  target_include_directories(replay_${target} PRIVATE ${PROJECT_SOURCE_DIR})
  add_test(NAME fuzz_replay_${target}
    COMMAND replay_${target} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
  set_tests_properties(fuzz_replay_${target} PROPERTIES LABELS unit TIMEOUT 300)
endforeach()
