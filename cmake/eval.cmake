# binofeat-eval (issue 4): the accuracy metrics and methods (library), the evaluation program and
# its test. docs/evaluation.md describes the protocol and the files.
# The metrics alone (binofeat-sim's --accuracy), then the methods, which use OpenCV's codecs and
# features2d: a program linking only the first loads neither.
add_library(binofeat_eval STATIC src/eval/eval.cpp)
target_link_libraries(binofeat_eval PUBLIC binofeat_io)
add_library(binofeat_eval_methods STATIC src/eval/eval_methods.cpp)
target_link_libraries(binofeat_eval_methods PUBLIC binofeat_eval ${OpenCV_LIBS})

add_executable(binofeat-eval tools/binofeat_eval.cpp tools/eval_run.cpp tools/eval_report.cpp)
target_link_libraries(binofeat-eval PRIVATE binofeat_eval_methods binofeat_cli)
target_compile_definitions(binofeat-eval PRIVATE BINOFEAT_DATA="${BINOFEAT_DATA}")
set_target_properties(binofeat-eval PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

binofeat_test(test_eval LIBS binofeat_eval_methods LABELS fast TIMEOUT 120)
add_dependencies(test_eval binofeat-eval)
