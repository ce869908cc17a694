# libFuzzer targets (issue 7). Built only with -DMPSEQ_BUILD_FUZZ=ON and clang++ (the `fuzz` preset):
# the top-level CMakeLists.txt then compiles every library with -fsanitize=fuzzer-no-link,address,
# undefined so that coverage guides the fuzzer through the engine and the api decoders.
# tests/fuzz/run.sh builds and runs them; the normal g++ build never sees this folder.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "MPSEQ_BUILD_FUZZ needs clang++ (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
endif()

add_library(mpseq_fuzz_support STATIC fuzz_support.cpp)
target_link_libraries(mpseq_fuzz_support PUBLIC mpseq_api)
target_include_directories(mpseq_fuzz_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

set(MPSEQ_FUZZ_TARGETS fuzz_grammar_notation fuzz_nltk_import fuzz_grammar_json fuzz_library_json
                       fuzz_demonstrations_json fuzz_evaluation fuzz_induction)
# Targets whose code under test has not landed yet are skipped, so the build never breaks on them.
if(EXISTS ${PROJECT_SOURCE_DIR}/api/sequence_handler.hpp)
  list(APPEND MPSEQ_FUZZ_TARGETS fuzz_sequence_request)
endif()
foreach(target IN LISTS MPSEQ_FUZZ_TARGETS)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE mpseq_fuzz_support)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
endforeach()
add_custom_target(mpseq_fuzz DEPENDS ${MPSEQ_FUZZ_TARGETS})
