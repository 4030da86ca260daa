cmake_minimum_required(VERSION 3.25)
project(binofeat VERSION 0.1 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(BINOFEAT_NATIVE "Tune for the build machine's CPU (-march=native)" ON)
option(BINOFEAT_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(BINOFEAT_WERROR "Treat warnings as errors" OFF)
option(BINOFEAT_BENCH "Build the benchmarks" ON)
# Only the SystemC-free libraries and the libFuzzer targets, with ASan + UBSan (clang;
# scripts/fuzz.sh, docs/fuzzing.md).
option(BINOFEAT_FUZZ "Build the libFuzzer targets (tests/fuzz/) and nothing else; needs clang++" OFF)

add_compile_options(-Wall -Wextra)
# Floating point as written: no fused multiply-add contraction, so that every build (native,
# generic, sanitized) computes the generated scene and the float datapath bit for bit alike.
add_compile_options(-ffp-contract=off)
if(BINOFEAT_WERROR)
  add_compile_options(-Werror)
endif()
if(BINOFEAT_NATIVE AND NOT BINOFEAT_SANITIZE AND NOT BINOFEAT_FUZZ)
  add_compile_options(-march=native)
endif()
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  add_compile_options(-O3)
endif()
if(BINOFEAT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(BINOFEAT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "BINOFEAT_FUZZ needs clang++ (CXX=clang++), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(SYSTEMC REQUIRED IMPORTED_TARGET systemc)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d features2d videoio)
find_package(GTest REQUIRED)
find_package(Threads REQUIRED)
find_package(JPEG REQUIRED)
find_package(PNG REQUIRED)
find_package(TBB REQUIRED)

# src/ holds four layers, each including only those listed before it (tests/check_layers.cmake):
# algorithm/ (the hardware's algorithm: plain C++, no SystemC, no OpenCV), scene/ (the
# synthetic-scene generator), io/ (parameters, image and video sources, calibration, result files,
# the reference chain) and eval/ (accuracy evaluation, cmake/eval.cmake).
add_library(binofeat_core STATIC
  src/algorithm/brief.cpp src/algorithm/kernels.cpp src/algorithm/extractor.cpp
  src/algorithm/match.cpp src/algorithm/rectify.cpp)
target_include_directories(binofeat_core PUBLIC src)
# Highway (header-only here: static dispatch to the target the build compiles for).
pkg_check_modules(HWY REQUIRED IMPORTED_TARGET libhwy)
target_link_libraries(binofeat_core PRIVATE PkgConfig::HWY)
target_compile_definitions(binofeat_core PRIVATE HWY_COMPILE_ONLY_STATIC=1)

# Described parameters (--set, config files) and the algorithm's own: no OpenCV.
add_library(binofeat_params STATIC src/io/params.cpp src/io/algo_params.cpp src/io/files.cpp)
target_link_libraries(binofeat_params PUBLIC binofeat_core)

add_library(binofeat_scene STATIC
  src/scene/scene.cpp src/scene/layout.cpp src/scene/texture.cpp src/scene/render.cpp
  src/scene/ground_truth.cpp)
target_link_libraries(binofeat_scene PUBLIC binofeat_core opencv_core opencv_imgproc
                      PRIVATE JPEG::JPEG TBB::tbb)
target_include_directories(binofeat_scene PUBLIC ${OpenCV_INCLUDE_DIRS})

# Files, calibration, generated scenes and the reference chain (OpenCV for I/O only).
add_library(binofeat_io STATIC
  src/io/io.cpp src/io/image_io.cpp src/io/media.cpp src/io/reference.cpp src/io/calibration.cpp
  src/io/file_storage.cpp src/io/frame_source.cpp src/io/frame_work.cpp src/io/results.cpp)
# OpenCV's image decoders and video reader, loaded when first needed (src/io/media.hpp), beside
# the programs.
add_library(binofeat_media MODULE src/io/media_plugin.cpp)
target_include_directories(binofeat_media PRIVATE src ${OpenCV_INCLUDE_DIRS})
target_link_libraries(binofeat_media PRIVATE opencv_core opencv_imgproc opencv_imgcodecs
                      opencv_videoio)
set_target_properties(binofeat_media PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}
                      PREFIX "lib" CXX_VISIBILITY_PRESET hidden)
add_dependencies(binofeat_io binofeat_media)
# libjpeg and libpng directly too: image_io.cpp checks JPEG and PNG streams strictly.
target_link_libraries(binofeat_io PUBLIC binofeat_params binofeat_scene opencv_core opencv_imgproc
                      opencv_calib3d PRIVATE JPEG::JPEG PNG::PNG TBB::tbb ${CMAKE_DL_LIBS})
target_include_directories(binofeat_io PUBLIC ${OpenCV_INCLUDE_DIRS})

# The blocks' configurations (models/<block>/<block>_config.cpp, the SoC's in sc_main/) and the
# hardware models without SystemC: the DDR3 device timing and the FPGA resource model.
set(BINOFEAT_BLOCKS arm camera capture ddr dma ethernet feature_extractor frame_buffers
    match_executor rectifier tx_fifo)
set(BINOFEAT_BLOCK_CONFIGS)
foreach(block ${BINOFEAT_BLOCKS} multi_buffer)
  foreach(part config resources figures)
    if(EXISTS ${CMAKE_SOURCE_DIR}/models/${block}/${block}_${part}.cpp)
      list(APPEND BINOFEAT_BLOCK_CONFIGS models/${block}/${block}_${part}.cpp)
    endif()
  endforeach()
endforeach()
add_library(binofeat_hw STATIC ${BINOFEAT_BLOCK_CONFIGS} models/ddr/ddr3_device.cpp
            models/common/resources.cpp models/common/figures.cpp sc_main/soc_config.cpp
            sc_main/soc_figures.cpp sc_main/soc_resources.cpp sc_main/synthesized.cpp
            models/match_executor/match_executor_verilated_list.cpp
            models/feature_extractor/feature_extractor_verilated_list.cpp)
target_include_directories(binofeat_hw PUBLIC models sc_main src)
# The verilated match executors of the co-simulation (cmake/rtl.cmake): the list of their
# parameters, which the configuration is checked against (empty without Verilator).
include(cmake/rtl_models.cmake)
# Yosys's figures (synth/*.json, scripts/synth.sh) embedded for stats.json (sc_main/synthesized.*).
file(GLOB BINOFEAT_SYNTH_FILES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/synth/*.json)
set(synth_text "// Generated by CMakeLists.txt from synth/*.json.\n#pragma once\n#include <string_view>\n#include <utility>\n#include <vector>\nnamespace binofeat::model {\ninline const std::vector<std::pair<std::string_view, std::string_view>> kSynthesizedBlocks = {\n")
foreach(synth_file ${BINOFEAT_SYNTH_FILES})
  get_filename_component(synth_block ${synth_file} NAME_WE)
  file(READ ${synth_file} synth_json)
  string(APPEND synth_text "    {\"${synth_block}\", R\"json(${synth_json})json\"},\n")
endforeach()
string(APPEND synth_text "};\n}  // namespace binofeat::model\n")
file(CONFIGURE OUTPUT ${CMAKE_BINARY_DIR}/generated/rtl/synthesized_blocks.hpp
     CONTENT "${synth_text}" @ONLY)
target_include_directories(binofeat_hw PUBLIC ${CMAKE_BINARY_DIR}/generated/rtl)
target_link_libraries(binofeat_hw PUBLIC binofeat_params)

# The fuzz targets: libFuzzer programs with BINOFEAT_FUZZ (which builds nothing else), their seed
# corpora and regressions replayed as tests otherwise.
include(cmake/fuzz.cmake)
if(BINOFEAT_FUZZ)
  return()
endif()

add_library(binofeat_cli STATIC tools/cli.cpp tools/baseline.cpp tools/stop_signals.cpp)
target_link_libraries(binofeat_cli PUBLIC binofeat_params Threads::Threads)
target_include_directories(binofeat_cli PUBLIC tools)

add_executable(binofeat-ref tools/binofeat_ref.cpp)
target_link_libraries(binofeat-ref PRIVATE binofeat_io binofeat_cli)
set_target_properties(binofeat-ref PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

add_executable(binofeat-compare tools/binofeat_compare.cpp)
target_link_libraries(binofeat-compare PRIVATE binofeat_cli)
set_target_properties(binofeat-compare PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

add_executable(binofeat-explore tools/binofeat_explore.cpp tools/explore_run.cpp tools/explore_results.cpp)
target_link_libraries(binofeat-explore PRIVATE binofeat_cli Threads::Threads)
target_compile_definitions(binofeat-explore PRIVATE BINOFEAT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
set_target_properties(binofeat-explore PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

add_executable(calibrate-stereo tools/calibrate_stereo.cpp)
target_link_libraries(calibrate-stereo PRIVATE binofeat_io ${OpenCV_LIBS})

enable_testing()
include(GoogleTest)
set(BINOFEAT_DATA /usr/share/doc/opencv-doc/examples/data)
# One executable per test file, so each runs in a fresh process (and a fresh SystemC kernel):
# tests/${name}.cpp, or SOURCE (a path from the source folder). A SOURCE under tests/models/ is
# left out of the block tests' SystemC programs below (BINOFEAT_PLAIN_TESTS).
function(binofeat_test name)
  cmake_parse_arguments(T "" "TIMEOUT;SOURCE" "LIBS;LABELS" ${ARGN})
  if(T_SOURCE)
    set_property(GLOBAL APPEND PROPERTY BINOFEAT_PLAIN_TESTS ${CMAKE_SOURCE_DIR}/${T_SOURCE})
  else()
    set(T_SOURCE tests/${name}.cpp)
  endif()
  add_executable(${name} ${T_SOURCE})
  target_link_libraries(${name} PRIVATE ${T_LIBS} ${OpenCV_LIBS} GTest::gtest_main Threads::Threads)
  target_include_directories(${name} PRIVATE tests)
  target_compile_definitions(${name} PRIVATE BINOFEAT_DATA="${BINOFEAT_DATA}"
                             BINOFEAT_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                             BINOFEAT_BINARY_DIR="${CMAKE_BINARY_DIR}")
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES TIMEOUT ${T_TIMEOUT} LABELS "${T_LABELS}")
endfunction()

add_test(NAME check_layers COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR}/src -P
         ${CMAKE_SOURCE_DIR}/tests/check_layers.cmake)
set_tests_properties(check_layers PROPERTIES LABELS fast)
# The rules of the house: a folder, a README and tests per block, no block reading another's
# configuration, no function over 150 lines in models/ and sc_main/ (docs/architecture.md).
add_test(NAME check_house COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/check_house.py
         ${CMAKE_SOURCE_DIR})
set_tests_properties(check_house PROPERTIES LABELS fast)
binofeat_test(test_algorithm LIBS binofeat_io LABELS fast TIMEOUT 600)
binofeat_test(test_rectify LIBS binofeat_io LABELS fast)
binofeat_test(test_scene LIBS binofeat_io LABELS fast)
binofeat_test(test_ref_tool LIBS binofeat_io LABELS fast)
binofeat_test(test_frame_source LIBS binofeat_io LABELS fast)
binofeat_test(test_frame_work LIBS binofeat_io LABELS fast)
binofeat_test(test_image_io LIBS binofeat_io PNG::PNG LABELS fast)
binofeat_test(test_results LIBS binofeat_io LABELS fast)

if(BINOFEAT_BENCH)
  find_package(benchmark REQUIRED)
  add_executable(bench_algorithm bench/bench_algorithm.cpp)
  target_link_libraries(bench_algorithm PRIVATE binofeat_io ${OpenCV_LIBS} benchmark::benchmark)
  target_compile_definitions(bench_algorithm PRIVATE BINOFEAT_DATA="${BINOFEAT_DATA}")
endif()

# The DDR3 device's built-in part: the ZC706's timing file, compiled in so the simulator runs
# from anywhere.
set(BINOFEAT_DDR3_DEFAULT ${CMAKE_SOURCE_DIR}/configs/ddr3/zc706_ddr3_1066_x32.cfg)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${BINOFEAT_DDR3_DEFAULT})
file(READ ${BINOFEAT_DDR3_DEFAULT} BINOFEAT_DDR3_TEXT)
file(WRITE ${CMAKE_BINARY_DIR}/generated/ddr3_default.hpp.tmp
  "// Generated from configs/ddr3/zc706_ddr3_1066_x32.cfg by CMake.\n#pragma once\n"
  "inline constexpr const char* kDefaultDdr3Timing = R\"cfg(${BINOFEAT_DDR3_TEXT})cfg\";\n")
configure_file(${CMAKE_BINARY_DIR}/generated/ddr3_default.hpp.tmp
  ${CMAKE_BINARY_DIR}/generated/ddr3_default.hpp COPYONLY)
binofeat_test(test_ddr3_device SOURCE tests/models/ddr/test_ddr3_device.cpp LIBS binofeat_hw
              LABELS fast)
binofeat_test(test_resources LIBS binofeat_hw LABELS fast)

# The SoC model: one SystemC module per block (models/), the top level (sc_main/).
add_library(binofeat_models STATIC
  models/common/tracer.cpp models/common/stats.cpp models/common/performance.cpp
  models/common/registers.cpp models/ddr/ddr.cpp models/ddr/ideal_ddr.cpp
  models/ddr/ddr3_memory.cpp models/frame_buffers/frame_buffers.cpp models/camera/camera.cpp
  models/capture/capture.cpp models/rectifier/rectifier_base.cpp models/rectifier/rectifier.cpp
  models/rectifier/rectifier_cycle.cpp models/multi_buffer/multi_buffer.cpp
  models/feature_extractor/feature_extractor.cpp
  models/feature_extractor/feature_extractor_cycle.cpp
  models/feature_extractor/feature_extractor_factory.cpp models/match_executor/match_executor.cpp
  models/match_executor/match_executor_cycle.cpp models/match_executor/match_executor_factory.cpp
  models/match_executor/match_executor_rtl.cpp models/common/cosim.cpp
  models/feature_extractor/feature_extractor_rtl.cpp
  models/tx_fifo/tx_fifo.cpp models/dma/dma.cpp models/arm/arm.cpp models/ethernet/ethernet.cpp
  sc_main/soc.cpp)
target_include_directories(binofeat_models PUBLIC models sc_main)
target_include_directories(binofeat_models PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(binofeat_models PUBLIC binofeat_io binofeat_hw PkgConfig::SYSTEMC)
# sc_spawn (the DDR's arbitration round spawns its method; the replay its workers).
target_compile_definitions(binofeat_models PUBLIC SC_INCLUDE_DYNAMIC_PROCESSES)

# Block-level TLM checks: a SystemC program of its own (sc_main runs the GoogleTest cases).
add_executable(test_tlm tests/test_tlm.cpp)
target_link_libraries(test_tlm PRIVATE binofeat_models GTest::gtest Threads::Threads)
add_test(NAME test_tlm COMMAND test_tlm)
set_tests_properties(test_tlm PROPERTIES TIMEOUT 120 LABELS fast)

# Each block's own tests (tests/models/<block>/test_*.cpp): a small test bench of stub masters
# and slaves on the block's sockets, exact times against hand-computed cycle counts. One
# SystemC program per file (its sc_main runs the GoogleTest cases).
# A plain GoogleTest program among them (no SystemC: the DDR3 device's) is declared with
# binofeat_test(... SOURCE ...) instead.
file(GLOB BINOFEAT_BLOCK_TESTS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/models/*/test_*.cpp)
get_property(BINOFEAT_PLAIN_TESTS GLOBAL PROPERTY BINOFEAT_PLAIN_TESTS)
if(BINOFEAT_PLAIN_TESTS)
  list(REMOVE_ITEM BINOFEAT_BLOCK_TESTS ${BINOFEAT_PLAIN_TESTS})
endif()
foreach(test_source ${BINOFEAT_BLOCK_TESTS})
  get_filename_component(test_name ${test_source} NAME_WE)
  add_executable(${test_name} ${test_source})
  target_link_libraries(${test_name} PRIVATE binofeat_models GTest::gtest Threads::Threads)
  target_include_directories(${test_name} PRIVATE tests)
  target_compile_definitions(${test_name} PRIVATE BINOFEAT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_test(NAME ${test_name} COMMAND ${test_name})
  set_tests_properties(${test_name} PROPERTIES TIMEOUT 120 LABELS fast)
endforeach()

add_executable(binofeat-sim sc_main/binofeat_sim.cpp sc_main/options.cpp sc_main/run.cpp
  sc_main/reports.cpp sc_main/accuracy.cpp sc_main/result_files.cpp sc_main/output_set.cpp)
target_link_libraries(binofeat-sim PRIVATE binofeat_models binofeat_cli binofeat_eval TBB::tbb)
set_target_properties(binofeat-sim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
# The system tests run the SoC many times; under ASan + UBSan (an unoptimised build, two tests
# at a time on two cores) test_soc took up to 770 s.
binofeat_test(test_soc LIBS binofeat_io LABELS system TIMEOUT 1500)
binofeat_test(test_check_mode LIBS binofeat_io LABELS system TIMEOUT 1500)
add_dependencies(test_check_mode binofeat-sim)
binofeat_test(test_robustness LIBS binofeat_io LABELS system TIMEOUT 1500)
add_dependencies(test_robustness binofeat-sim)
add_dependencies(test_soc binofeat-sim binofeat-ref)
binofeat_test(test_status LIBS binofeat_hw binofeat_io LABELS system TIMEOUT 900)
add_dependencies(test_status binofeat-sim binofeat-ref)
binofeat_test(test_figures LIBS binofeat_hw LABELS system TIMEOUT 600)
add_dependencies(test_figures binofeat-sim)
add_dependencies(test_ref_tool binofeat-ref)

# The DDR trace (binofeat-sim --ddr-trace, sc_main/ddr_trace.*) and its replay into the model's
# own DDR (binofeat-ddr-replay, sc_main/ddr_replay.cpp), with its system test (docs/formats.md,
# docs/ddr.md).
target_sources(binofeat-sim PRIVATE sc_main/ddr_trace.cpp)
add_executable(binofeat-ddr-replay sc_main/ddr_replay.cpp sc_main/options.cpp)
target_link_libraries(binofeat-ddr-replay PRIVATE binofeat_models binofeat_cli)
set_target_properties(binofeat-ddr-replay PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
add_test(NAME test_ddr_trace COMMAND bash ${CMAKE_SOURCE_DIR}/tests/test_ddr_trace.sh
  $<TARGET_FILE:binofeat-sim> $<TARGET_FILE:binofeat-ddr-replay> ${CMAKE_SOURCE_DIR})
set_tests_properties(test_ddr_trace PROPERTIES TIMEOUT 600 LABELS system)
include(cmake/eval.cmake)
include(cmake/rtl.cmake)
if(BINOFEAT_BENCH)
  # bench/speed.py's baseline for binofeat-ref: the same job with OpenCV ORB (docs/benchmarks.md).
  add_executable(orb_pipeline bench/orb_pipeline.cpp)
  target_link_libraries(orb_pipeline PRIVATE ${OpenCV_LIBS})
endif()

# Regression baselines: every preset's figures against tests/baselines/ (docs/baselines.md).
foreach(preset paper paper_mono dvp60 small)
  add_test(NAME baseline_${preset} COMMAND binofeat-sim --quiet
    --config ${CMAKE_SOURCE_DIR}/configs/${preset}.cfg
    --baseline ${CMAKE_SOURCE_DIR}/tests/baselines/${preset}.json --out baseline_${preset})
  set_tests_properties(baseline_${preset} PROPERTIES LABELS system TIMEOUT 600)
endforeach()
add_dependencies(test_soc binofeat-compare)
# CI's AddressSanitizer + UBSan build runs the fast tests and these SoC runs (label sanitized):
# every preset, the figures in nine regimes, the check mode and the DDR trace (.ci/run).
set_property(TEST baseline_paper baseline_paper_mono baseline_dvp60 baseline_small test_figures
             test_check_mode test_ddr_trace APPEND PROPERTY LABELS sanitized)

# Sweeps through the local engine, GNU parallel on an ssh login to this machine and a single-node
# Slurm (services started and stopped by the script; skipped only where they cannot start).
add_test(NAME test_explore COMMAND bash ${CMAKE_SOURCE_DIR}/tests/test_explore.sh ${CMAKE_BINARY_DIR})
set_tests_properties(test_explore PROPERTIES TIMEOUT 900 LABELS system RUN_SERIAL TRUE)
# binofeat-compare's exit codes and refusals (docs/baselines.md).
add_test(NAME test_compare COMMAND bash ${CMAKE_SOURCE_DIR}/tests/test_compare.sh ${CMAKE_BINARY_DIR})
set_tests_properties(test_compare PROPERTIES TIMEOUT 300 LABELS system)
add_dependencies(test_soc binofeat-explore)

# The Wireshark dissector (tools/wireshark/binofeat.lua) on a simulator run; skipped without a
# tshark that has Lua.
add_test(NAME test_wireshark COMMAND bash ${CMAKE_SOURCE_DIR}/tests/test_wireshark.sh
  $<TARGET_FILE:binofeat-sim> ${CMAKE_SOURCE_DIR})
set_tests_properties(test_wireshark PROPERTIES TIMEOUT 120 LABELS system
  SKIP_REGULAR_EXPRESSION "SKIPPED:")

# The pictures and HTML pages (tools/report.py) on a real simulator run and a fake evaluation.
add_test(NAME test_report COMMAND bash -c
  "$<TARGET_FILE:binofeat-sim> --quiet --frames 4 --vcd --out report_run >/dev/null 2>&1 && bash ${CMAKE_SOURCE_DIR}/tests/test_report.sh report_run")
set_tests_properties(test_report PROPERTIES TIMEOUT 300 LABELS system)
add_test(NAME test_sweep_page COMMAND bash ${CMAKE_SOURCE_DIR}/tests/test_sweep_page.sh ${CMAKE_BINARY_DIR})
set_tests_properties(test_sweep_page PROPERTIES TIMEOUT 300 LABELS system SKIP_REGULAR_EXPRESSION "SKIPPED:")

# The GTKWave views (traces/soc*.gtkw, traces/filters/) in GTKWave under Xvfb on real runs: the
# opening window, the state names, a screenshot; skipped when Xvfb cannot start.
add_test(NAME test_gtkwave COMMAND bash ${CMAKE_SOURCE_DIR}/tests/test_gtkwave.sh
  $<TARGET_FILE:binofeat-sim> ${CMAKE_SOURCE_DIR})
set_tests_properties(test_gtkwave PROPERTIES TIMEOUT 120 LABELS system
  SKIP_REGULAR_EXPRESSION "SKIPPED:")
