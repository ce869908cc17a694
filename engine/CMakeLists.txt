# The engine is pure: Eigen and the standard library only. One static library per concept folder.
mpseq_module(mpseq_core core)
mpseq_include(mpseq_core ${PROJECT_SOURCE_DIR})
mpseq_link(mpseq_core Eigen3::Eigen)

mpseq_module(mpseq_grammar grammar)
mpseq_link(mpseq_grammar mpseq_core)

mpseq_module(mpseq_primitives primitives)
mpseq_link(mpseq_primitives mpseq_core)

# The search over derivations, for the PCFG sampler and the sequence evaluation alike.
mpseq_module(mpseq_derivation derivation)
mpseq_link(mpseq_derivation mpseq_grammar)

mpseq_module(mpseq_evaluation evaluation)
mpseq_link(mpseq_evaluation mpseq_derivation mpseq_primitives)

mpseq_module(mpseq_induction induction)
mpseq_link(mpseq_induction mpseq_evaluation)

mpseq_module(mpseq_tasks tasks)
mpseq_link(mpseq_tasks mpseq_evaluation)

add_library(mpseq_engine INTERFACE)
target_link_libraries(mpseq_engine INTERFACE mpseq_core mpseq_grammar mpseq_derivation mpseq_primitives mpseq_evaluation mpseq_induction mpseq_tasks)
