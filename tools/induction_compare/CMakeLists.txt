# Grammar induction against its baselines on the recovery cases (bench/RESULTS.md, issue 17).
add_executable(induction_compare main.cpp)
target_link_libraries(induction_compare PRIVATE mpseq_induction)
