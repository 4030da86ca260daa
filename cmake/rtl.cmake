# The RTL (rtl/, docs/rtl.md): each block's Verilator unit test against the golden C++
# (tests/rtl/<block>/), and the Yosys synthesis check (scripts/synth.sh). Both tools are optional
# at build time only if missing; scripts/setup.sh installs them.
set(BINOFEAT_RTL_MATCH_SOURCES
  ${CMAKE_SOURCE_DIR}/rtl/multi_buffer/multi_buffer_section.sv
  ${CMAKE_SOURCE_DIR}/rtl/multi_buffer/multi_buffer.sv
  ${CMAKE_SOURCE_DIR}/rtl/match_executor/match_core.sv
  ${CMAKE_SOURCE_DIR}/rtl/match_executor/match_result_check.sv
  ${CMAKE_SOURCE_DIR}/rtl/match_executor/match_executor.sv
  ${CMAKE_SOURCE_DIR}/tests/rtl/match_executor/match_test_top.sv)
set(BINOFEAT_RTL_FEATURE_EXTRACTOR_SOURCES
  ${CMAKE_SOURCE_DIR}/rtl/feature_extractor/feature_extractor_line_buffer.sv
  ${CMAKE_SOURCE_DIR}/rtl/feature_extractor/feature_extractor_integrator.sv
  ${CMAKE_SOURCE_DIR}/rtl/feature_extractor/feature_extractor_hessian_core.sv
  ${CMAKE_SOURCE_DIR}/rtl/feature_extractor/feature_extractor_nms.sv
  ${CMAKE_SOURCE_DIR}/rtl/feature_extractor/feature_extractor_averaging_filter.sv
  ${CMAKE_SOURCE_DIR}/rtl/feature_extractor/feature_extractor_brief.sv
  ${CMAKE_SOURCE_DIR}/rtl/feature_extractor/feature_extractor.sv)

find_package(verilator HINTS /usr/share/verilator $ENV{VERILATOR_ROOT} QUIET)
if(NOT verilator_FOUND)
  target_sources(binofeat_models PRIVATE models/match_executor/match_executor_verilated_none.cpp
                 models/feature_extractor/feature_extractor_verilated_none.cpp)
  message(STATUS "Verilator not found: the RTL unit tests (tests/rtl/) are not built; "
                 "bash scripts/setup.sh installs it")
  foreach(name test_rtl_match_executor test_rtl_match_executor_injected test_cosim
          test_rtl_feature_extractor test_rtl_feature_extractor_injected)
    add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} -E echo "SKIPPED: Verilator not installed")
    set_tests_properties(${name} PROPERTIES LABELS fast SKIP_REGULAR_EXPRESSION "SKIPPED:")
  endforeach()
else()
  message(STATUS "Verilator ${verilator_VERSION}: the RTL unit tests are built")
  # The verilated models of the unit test (match_test_top.sv: multi buffer + match executor), one
  # per set of synthesis parameters, and the injected fault (one more distance register) used only
  # by the second test program. Verilator's generated C++ is not ours: its warnings are off.
  add_library(binofeat_rtl_match STATIC)
  # name; CORES; CORE_LATENCY; CLEAR_CYCLES; SECTION_RECORDS; RATIO_TEST and LEFT_RIGHT_CHECK
  # ("paper" is what scripts/synth.sh synthesizes for configs/paper.cfg).
  foreach(model "one;1;2;1;256;1'b1" "three;3;2;1;256;1'b1" "four;4;3;0;64;1'b1"
          "paper;8;2;1;1024;1'b0")
    list(GET model 0 name)
    list(GET model 1 cores)
    list(GET model 2 latency)
    list(GET model 3 clear)
    list(GET model 4 records)
    list(GET model 5 variants)
    verilate(binofeat_rtl_match PREFIX Vmatch_${name} TOP_MODULE match_test_top
             SOURCES ${BINOFEAT_RTL_MATCH_SOURCES}
             VERILATOR_ARGS -Wall -GCORES=${cores} -GCORE_LATENCY=${latency} -GCLEAR_CYCLES=${clear}
                            -GSECTION_RECORDS=${records} -GRATIO_TEST=${variants}
                            -GLEFT_RIGHT_CHECK=${variants})
  endforeach()
  verilate(binofeat_rtl_match PREFIX Vmatch_three_injected TOP_MODULE match_test_top
           SOURCES ${BINOFEAT_RTL_MATCH_SOURCES}
           VERILATOR_ARGS -Wall -GCORES=3 -GCORE_LATENCY=2 -GCLEAR_CYCLES=1
                          -DBINOFEAT_INJECT_EXTRA_STAGE)
  # -O1: the generated models are large and the tests run them for about a second; -O3 (the
  # Release default, which comes first on the command line) would only lengthen the build.
  target_compile_options(binofeat_rtl_match PRIVATE -w -O1)

  # The sanitized build (CI) has no co-simulation models: test_cosim is a system test, run in the
  # release build; its RTL unit tests run, on verilated code built without instrumentation (it is
  # Verilator's, and instrumenting it only lengthened the build).
  if(BINOFEAT_SANITIZE)
    target_compile_options(binofeat_rtl_match PRIVATE -fno-sanitize=all)
    target_sources(binofeat_models PRIVATE models/match_executor/match_executor_verilated_none.cpp
                   models/feature_extractor/feature_extractor_verilated_none.cpp)
    add_test(NAME test_cosim COMMAND ${CMAKE_COMMAND} -E echo
             "SKIPPED: no co-simulation models in the sanitized build")
    set_tests_properties(test_cosim PROPERTIES LABELS system SKIP_REGULAR_EXPRESSION "SKIPPED:")
  else()
    # The co-simulation's models (cmake/rtl_models.cmake lists them): match_executor.sv alone, with
    # --trace for the RTL's own VCD, behind VerilatedMatchExecutor.
    add_library(binofeat_rtl_cosim STATIC models/match_executor/match_executor_verilated.cpp
                models/feature_extractor/feature_extractor_verilated.cpp)
    foreach(entry ${BINOFEAT_COSIM_FEATURE_MODELS})
      string(REPLACE ":" ";" model "${entry}")
      list(GET model 0 name)
      list(GET model 1 width)
      list(GET model 2 height)
      list(GET model 3 integral)
      list(GET model 4 injected)
      set(defines)
      if(injected)
        set(defines -DBINOFEAT_INJECT_EXTRA_STAGE)
      endif()
      verilate(binofeat_rtl_cosim PREFIX Vfeature_extractor_cosim_${name} TOP_MODULE feature_extractor
               TRACE SOURCES ${BINOFEAT_RTL_FEATURE_EXTRACTOR_SOURCES}
               INCLUDE_DIRS ${CMAKE_SOURCE_DIR}/rtl/feature_extractor
               VERILATOR_ARGS -Wall -GWIDTH=${width} -GHEIGHT=${height} -GINTEGRAL_BITS=${integral}
                              -GOBSERVE=1'b1 ${defines})
    endforeach()
    foreach(entry ${BINOFEAT_COSIM_MODELS})
      string(REPLACE ":" ";" model "${entry}")
      list(GET model 0 name)
      list(GET model 1 cores)
      list(GET model 2 latency)
      list(GET model 3 clear)
      list(GET model 4 records)
      list(GET model 5 injected)
      set(defines)
      if(injected)
        set(defines -DBINOFEAT_INJECT_EXTRA_STAGE)
      endif()
      verilate(binofeat_rtl_cosim PREFIX Vmatch_executor_${name} TOP_MODULE match_executor TRACE
               SOURCES ${CMAKE_SOURCE_DIR}/rtl/match_executor/match_core.sv
                       ${CMAKE_SOURCE_DIR}/rtl/match_executor/match_result_check.sv
                       ${CMAKE_SOURCE_DIR}/rtl/match_executor/match_executor.sv
               VERILATOR_ARGS -Wall -GCORES=${cores} -GCORE_LATENCY=${latency}
                              -GCLEAR_CYCLES=${clear} -GSECTION_RECORDS=${records} ${defines})
    endforeach()
    target_include_directories(binofeat_rtl_cosim PRIVATE ${CMAKE_SOURCE_DIR}/models
                               ${CMAKE_SOURCE_DIR}/src ${CMAKE_BINARY_DIR}/generated/rtl)
    set_source_files_properties(models/match_executor/match_executor_verilated.cpp PROPERTIES
                                COMPILE_OPTIONS "-Wall;-Wextra")
    target_compile_options(binofeat_rtl_cosim PRIVATE -w -O1)
    target_link_libraries(binofeat_models PUBLIC binofeat_rtl_cosim)
    # The co-simulation in the SoC against the TLM model (tests/test_cosim.cpp).
    binofeat_test(test_cosim LIBS binofeat_io LABELS system TIMEOUT 900)
    add_dependencies(test_cosim binofeat-sim)
  endif()

  foreach(variant "" _injected)
    set(name test_rtl_match_executor${variant})
    add_executable(${name} tests/rtl/match_executor/test_rtl_match_executor.cpp)
    target_link_libraries(${name} PRIVATE binofeat_rtl_match binofeat_io GTest::gtest_main
                          Threads::Threads)
    target_compile_definitions(${name} PRIVATE BINOFEAT_DATA="${BINOFEAT_DATA}")
    # Verilator's own headers as system headers: their warnings are not ours.
    target_include_directories(${name} SYSTEM PRIVATE ${VERILATOR_ROOT}/include
                               ${VERILATOR_ROOT}/include/vltstd)
    target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/models)
    if(variant)
      target_compile_definitions(${name} PRIVATE BINOFEAT_INJECT_EXTRA_STAGE)
    endif()
  endforeach()
  add_test(NAME test_rtl_match_executor COMMAND test_rtl_match_executor)
  set_tests_properties(test_rtl_match_executor PROPERTIES TIMEOUT 300 LABELS fast)
  # The injected stage: the values agree and the cycle check reports one cycle per iteration ...
  add_test(NAME test_rtl_match_executor_injected COMMAND test_rtl_match_executor_injected
           --gtest_filter=-*ContractCheck)
  set_tests_properties(test_rtl_match_executor_injected PROPERTIES TIMEOUT 300 LABELS fast)
  # ... and the regular contract check fails on it.
  add_test(NAME test_rtl_match_executor_injected_fails COMMAND test_rtl_match_executor_injected
           --gtest_filter=*ContractCheck)
  set_tests_properties(test_rtl_match_executor_injected_fails PROPERTIES TIMEOUT 300 LABELS fast
                       WILL_FAIL TRUE)
endif()

if(verilator_FOUND)
  # The feature extractor's unit test (tests/rtl/feature_extractor/): the RTL verilated at 160x120
  # with the C++ defaults of the fixed-point format, against binofeat::extract().
  # Four models: the C++ defaults at 160x120; a 21-bit integral word (it wraps at 160x120);
  # another size (200x90, neither a power of two); the injected fault (one more output register),
  # used only by the second test program.
  add_library(binofeat_rtl_feature_extractor STATIC)
  foreach(model "160x120:-GWIDTH=160 -GHEIGHT=120"
          "160x120_integral21:-GWIDTH=160 -GHEIGHT=120 -GINTEGRAL_BITS=21"
          "200x90:-GWIDTH=200 -GHEIGHT=90"
          "160x120_injected:-GWIDTH=160 -GHEIGHT=120 -DBINOFEAT_INJECT_EXTRA_STAGE")
    string(REPLACE ":" ";" model "${model}")
    list(GET model 0 name)
    list(GET model 1 arguments)
    separate_arguments(arguments)
    verilate(binofeat_rtl_feature_extractor PREFIX Vfeature_extractor_${name}
             TOP_MODULE feature_extractor SOURCES ${BINOFEAT_RTL_FEATURE_EXTRACTOR_SOURCES}
             INCLUDE_DIRS ${CMAKE_SOURCE_DIR}/rtl/feature_extractor
             VERILATOR_ARGS -Wall ${arguments})
  endforeach()
  # -O1 as the match executor's models.
  target_compile_options(binofeat_rtl_feature_extractor PRIVATE -w -O1)
  if(BINOFEAT_SANITIZE)
    target_compile_options(binofeat_rtl_feature_extractor PRIVATE -fno-sanitize=all)
  endif()
  foreach(variant "" _injected)
    set(name test_rtl_feature_extractor${variant})
    add_executable(${name} tests/rtl/feature_extractor/test_rtl_feature_extractor.cpp)
    target_link_libraries(${name} PRIVATE binofeat_rtl_feature_extractor binofeat_io
                          GTest::gtest_main Threads::Threads)
    target_compile_definitions(${name} PRIVATE BINOFEAT_DATA="${BINOFEAT_DATA}")
    target_include_directories(${name} SYSTEM PRIVATE ${VERILATOR_ROOT}/include
                               ${VERILATOR_ROOT}/include/vltstd)
    if(variant)
      target_compile_definitions(${name} PRIVATE BINOFEAT_INJECT_EXTRA_STAGE)
    endif()
  endforeach()
  add_test(NAME test_rtl_feature_extractor COMMAND test_rtl_feature_extractor)
  set_tests_properties(test_rtl_feature_extractor PROPERTIES TIMEOUT 300 LABELS fast)
  # The injected stage: the values agree and every key point is one cycle late ...
  add_test(NAME test_rtl_feature_extractor_injected COMMAND test_rtl_feature_extractor_injected
           --gtest_filter=-*ContractCheck)
  set_tests_properties(test_rtl_feature_extractor_injected PROPERTIES TIMEOUT 300 LABELS fast)
  # ... and the regular contract check fails on it.
  add_test(NAME test_rtl_feature_extractor_injected_fails
           COMMAND test_rtl_feature_extractor_injected --gtest_filter=*ContractCheck)
  set_tests_properties(test_rtl_feature_extractor_injected_fails PROPERTIES TIMEOUT 300
                       LABELS fast WILL_FAIL TRUE)
endif()

# Yosys synth_xilinx on every RTL block into a temporary folder: the JSON figures are well-formed
# and non-zero (skipped without yosys).
add_test(NAME test_rtl_synth COMMAND bash ${CMAKE_SOURCE_DIR}/tests/rtl/test_synth.sh
         ${CMAKE_SOURCE_DIR})
set_tests_properties(test_rtl_synth PROPERTIES TIMEOUT 1200 LABELS system
                     SKIP_REGULAR_EXPRESSION "SKIPPED:")
