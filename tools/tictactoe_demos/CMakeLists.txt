# Rebuilds examples/tictactoe/library.json from seeded demonstrations (README.md beside this file).
add_executable(tictactoe_demos main.cpp)
target_link_libraries(tictactoe_demos PRIVATE mpseq_api)

if(MPSEQ_BUILD_TESTS)
  # Rebuilding the library from the generator must give the committed one.
  add_test(NAME tictactoe_library_rebuild
           COMMAND tictactoe_demos --check ${PROJECT_SOURCE_DIR}/examples/tictactoe/library.json)
  set_tests_properties(tictactoe_library_rebuild PROPERTIES LABELS tasks)
endif()
