include(GoogleTest)

# Shared fixtures for every suite.
file(GLOB support_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
if(support_srcs)
  add_library(mpseq_test_support STATIC ${support_srcs})
  target_link_libraries(mpseq_test_support PUBLIC mpseq_engine GTest::gtest)
else()
  add_library(mpseq_test_support INTERFACE)
  target_link_libraries(mpseq_test_support INTERFACE mpseq_engine GTest::gtest)
endif()
target_include_directories(mpseq_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(mpseq_test_support INTERFACE MPSEQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           MPSEQ_BINARY="${PROJECT_BINARY_DIR}/mpseq")

mpseq_test_suite(core mpseq_core)
mpseq_test_suite(grammar mpseq_grammar mpseq_api)
mpseq_test_suite(derivation mpseq_derivation mpseq_api)
mpseq_test_suite(primitives mpseq_primitives mpseq_api)
mpseq_test_suite(evaluation mpseq_evaluation mpseq_api)
mpseq_test_suite(tasks mpseq_tasks mpseq_api)
mpseq_test_suite(induction mpseq_induction mpseq_api)
if(MPSEQ_BUILD_SERVER)
  mpseq_test_suite(api mpseq_api)
  mpseq_test_suite(server mpseq_server)
  mpseq_test_suite(store mpseq_server)
  mpseq_test_suite(e2e mpseq_server)
  if(TARGET mpseq_e2e_tests)
    add_dependencies(mpseq_e2e_tests mpseq)
  endif()
endif()
add_subdirectory(browser)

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
