# The only place JSON meets engine types. Schemas are compiled in so the binary needs no files at run time.
mpseq_module(mpseq_api ${CMAKE_CURRENT_SOURCE_DIR})
mpseq_link(mpseq_api mpseq_engine nlohmann_json::nlohmann_json)
mpseq_include(mpseq_api ${VALIJSON_INCLUDE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/generated)
