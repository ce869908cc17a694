include(GoogleTest)

# What every suite needs: GoogleTest, tests/ on the include path, the checkout and the binary.
add_library(mpseq_test_base INTERFACE)
target_link_libraries(mpseq_test_base INTERFACE GTest::gtest)
target_include_directories(mpseq_test_base INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(mpseq_test_base INTERFACE MPSEQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           MPSEQ_BINARY="${PROJECT_BINARY_DIR}/mpseq")

# Shared fixtures, one library per module they are written against (tests/support/<module>/), so a
# suite that uses them links no module above its own.
function(mpseq_test_support module)
  set(target mpseq_test_support_${module})
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/${module}/*.cpp)
  if(srcs)
    add_library(${target} STATIC ${srcs})
  else()
    add_library(${target} INTERFACE)
  endif()
  mpseq_link(${target} mpseq_test_base ${ARGN})
endfunction()

mpseq_test_support(grammar mpseq_grammar)
mpseq_test_support(primitives mpseq_primitives)
mpseq_test_support(evaluation mpseq_evaluation mpseq_test_support_grammar mpseq_test_support_primitives)
mpseq_test_support(api mpseq_api mpseq_test_support_evaluation)
mpseq_test_support(store)

# An engine suite links its module (which brings the modules it builds on) and engine fixtures only:
# tests of api/ live in tests/api. tests/layering.cmake holds the rule.
set(mpseq_engine_suites core grammar derivation primitives evaluation tasks induction)
mpseq_test_suite(core mpseq_core)
mpseq_test_suite(grammar mpseq_grammar)
mpseq_test_suite(derivation mpseq_derivation mpseq_test_support_grammar)
mpseq_test_suite(primitives mpseq_primitives mpseq_test_support_primitives)
mpseq_test_suite(evaluation mpseq_evaluation mpseq_test_support_evaluation)
mpseq_test_suite(tasks mpseq_tasks)
mpseq_test_suite(induction mpseq_induction mpseq_test_support_primitives)
mpseq_test_suite(api mpseq_api mpseq_test_support_api)
if(MPSEQ_BUILD_SERVER)
  mpseq_test_support(server mpseq_server)
  mpseq_test_suite(server mpseq_server mpseq_test_support_server)
  mpseq_test_suite(store mpseq_server mpseq_test_support_store mpseq_test_support_server)
  mpseq_test_suite(e2e mpseq_server mpseq_test_support_store)
  if(TARGET mpseq_e2e_tests)
    add_dependencies(mpseq_e2e_tests mpseq)
  endif()
endif()
add_subdirectory(browser)

include(layering.cmake)
mpseq_check_engine_suite_links(${mpseq_engine_suites})
add_custom_target(mpseq_test_layering ALL
                  COMMAND ${CMAKE_COMMAND} -DTESTS_DIR=${CMAKE_CURRENT_SOURCE_DIR}
                          "-DSUITES=${mpseq_engine_suites}" -P ${CMAKE_CURRENT_SOURCE_DIR}/layering.cmake
                  COMMENT "Checking that the engine suites include nothing of api/ or server/" VERBATIM)
foreach(suite IN LISTS mpseq_engine_suites)
  if(TARGET mpseq_${suite}_tests)
    add_dependencies(mpseq_${suite}_tests mpseq_test_layering)
  endif()
endforeach()

# CTest label `concurrency` (the TSan run of scripts/sanitize.sh: ctest -L concurrency): every test of
# the suites that run threads throughout (server, e2e), and any test elsewhere whose name says it
# exercises threads. gtest_discover_tests names tests only at test time, so the labels are set by a
# script ctest includes after the discovered tests (it reads each suite's <target>_TESTS list).
set(mpseq_concurrency_labels ${CMAKE_CURRENT_BINARY_DIR}/concurrency_labels.cmake)
file(WRITE ${mpseq_concurrency_labels} [=[
foreach(suite core grammar derivation primitives evaluation tasks induction api server store e2e)
  foreach(test IN LISTS mpseq_${suite}_tests_TESTS)
    if(suite STREQUAL "server" OR suite STREQUAL "e2e" OR test MATCHES "Thread|Concurren|Parallel|Race")
      set_tests_properties("${test}" PROPERTIES LABELS "${suite};concurrency")
    endif()
  endforeach()
endforeach()
]=])
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${mpseq_concurrency_labels})
