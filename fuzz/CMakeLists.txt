# libFuzzer targets, one per loader (configure with clang and -DSRW_FUZZ=ON;
# `make fuzz` does it in build-fuzz/). Every library is compiled with
# -fsanitize=fuzzer-no-link plus ASan and UBSan (top-level CMakeLists.txt);
# the targets link libFuzzer's main. Seed corpora: fuzz/seeds.sh.
set(SRW_FUZZ_TARGETS robot state target capture_target trajectory scenario gains tuning)
foreach(name ${SRW_FUZZ_TARGETS})
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_compile_definitions(fuzz_${name} PRIVATE SRW_DATA_DIR="${SRW_DATA_DIR}")
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${name} PRIVATE srw_core srw_collision srw_control srw_tuning srw_planning)
endforeach()
