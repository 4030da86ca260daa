# libFuzzer targets (tests/fuzz/, docs/fuzzing.md): one program per decoder of outside input.
# With BINOFEAT_FUZZ (clang) they are libFuzzer programs under ASan + UBSan (scripts/fuzz.sh runs
# them); in every other build the same code replays the seed corpus and the regressions found so
# far as ordinary tests (fuzz_replay_<target>), sanitized in the CI's ASan build.
set(BINOFEAT_FUZZ_TARGETS config calibration image pcap)
set(BINOFEAT_FUZZ_LIBS_config binofeat_hw)
set(BINOFEAT_FUZZ_LIBS_calibration binofeat_io)
set(BINOFEAT_FUZZ_LIBS_image binofeat_io)
set(BINOFEAT_FUZZ_LIBS_pcap binofeat_io)
set(BINOFEAT_FUZZ_DIR ${CMAKE_SOURCE_DIR}/tests/fuzz)

foreach(t ${BINOFEAT_FUZZ_TARGETS})
  if(BINOFEAT_FUZZ)
    add_executable(fuzz_${t} tests/fuzz/fuzz_${t}.cpp)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    set(exe fuzz_${t})
  else()
    add_executable(fuzz_replay_${t} tests/fuzz/fuzz_${t}.cpp tests/fuzz/replay.cpp)
    set(exe fuzz_replay_${t})
    add_test(NAME fuzz_replay_${t} COMMAND fuzz_replay_${t} ${BINOFEAT_FUZZ_DIR}/corpus/${t}
             ${BINOFEAT_FUZZ_DIR}/regressions/${t})
    set_tests_properties(fuzz_replay_${t} PROPERTIES TIMEOUT 120 LABELS fast)
  endif()
  target_link_libraries(${exe} PRIVATE ${BINOFEAT_FUZZ_LIBS_${t}})
  target_include_directories(${exe} PRIVATE tests/fuzz)
  set_target_properties(${exe} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
endforeach()

# Remakes the seed corpora (see tests/fuzz/make_corpus.cpp); not built by default.
if(NOT BINOFEAT_FUZZ)
  add_executable(make_fuzz_corpus EXCLUDE_FROM_ALL tests/fuzz/make_corpus.cpp)
  target_link_libraries(make_fuzz_corpus PRIVATE binofeat_io ${OpenCV_LIBS} PNG::PNG)
  target_compile_definitions(make_fuzz_corpus PRIVATE BINOFEAT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()
