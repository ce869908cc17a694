# The only place JSON meets engine types. Schemas are compiled in so the binary needs no files at run time.
mpseq_module(mpseq_api ${CMAKE_CURRENT_SOURCE_DIR})
mpseq_link(mpseq_api mpseq_engine nlohmann_json::nlohmann_json)
mpseq_include(mpseq_api ${VALIJSON_INCLUDE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/generated)
# fmt's dragonbox writes the digits of JSON numbers (api/json_writer.cpp).
target_link_libraries(mpseq_api PRIVATE fmt::fmt)

# schemas/*.json compiled into the binary (api/schema_registry.hpp) by schemas/embed.cmake.
file(GLOB mpseq_schema_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/schemas/*.json)
set(mpseq_schema_cpp ${CMAKE_CURRENT_BINARY_DIR}/generated/schema_data.cpp)
add_custom_command(OUTPUT ${mpseq_schema_cpp}
                   COMMAND ${CMAKE_COMMAND} -DSCHEMA_DIR=${PROJECT_SOURCE_DIR}/schemas -DOUT=${mpseq_schema_cpp}
                           -P ${PROJECT_SOURCE_DIR}/schemas/embed.cmake
                   DEPENDS ${mpseq_schema_files} ${PROJECT_SOURCE_DIR}/schemas/embed.cmake
                   COMMENT "Embedding JSON schemas")
target_sources(mpseq_api PRIVATE ${mpseq_schema_cpp})

# Content ids are SHA-256 (api/resource_handlers.cpp).
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
target_link_libraries(mpseq_api PUBLIC OpenSSL::Crypto)

# The tic-tac-toe example compiled in (examples/tictactoe/embed.cmake): what /v1/tictactoe/move
# falls back to when the store does not hold the grammar and library named "tictactoe".
set(mpseq_tictactoe_dir ${PROJECT_SOURCE_DIR}/examples/tictactoe)
set(mpseq_tictactoe_cpp ${CMAKE_CURRENT_BINARY_DIR}/generated/tictactoe_example_data.cpp)
add_custom_command(OUTPUT ${mpseq_tictactoe_cpp}
                   COMMAND ${CMAKE_COMMAND} -DEXAMPLE_DIR=${mpseq_tictactoe_dir} -DOUT=${mpseq_tictactoe_cpp}
                           -P ${mpseq_tictactoe_dir}/embed.cmake
                   DEPENDS ${mpseq_tictactoe_dir}/grammar.txt ${mpseq_tictactoe_dir}/library.json
                           ${mpseq_tictactoe_dir}/embed.cmake
                   COMMENT "Embedding the tic-tac-toe example")
target_sources(mpseq_api PRIVATE ${mpseq_tictactoe_cpp})
