# libFuzzer targets (clang only): built with -DINSWB_FUZZ=ON, replayed on their seed corpora by
# ctest (fuzz.replay.*), run for longer by scripts/fuzz.sh.
set(INSWB_FUZZ_TARGETS csv columns kfgins psins bin reference profile scenario plan calibration noise session unit_history novatel rosbag site mcap cdr)
set(index 1)
foreach(name IN LISTS INSWB_FUZZ_TARGETS)
  add_executable(fuzz_${name} fuzz_target.cpp)
  target_compile_definitions(fuzz_${name} PRIVATE INSWB_FUZZ_TARGET=${index})
  target_include_directories(fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR}/app/src ${PROJECT_SOURCE_DIR}/devices/src)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${name} PRIVATE inswb::app inswb::devices inswb_warnings)
  # Every seed (and every crash the fuzzer found, kept as a regression input) runs once.
  add_test(NAME fuzz.replay.${name}
           COMMAND fuzz_${name} -runs=0 ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  math(EXPR index "${index} + 1")
endforeach()
