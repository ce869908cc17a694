file(GLOB_RECURSE server_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER server_srcs EXCLUDE REGEX ".*/main\\.cpp$")
add_library(mpseq_server STATIC ${server_srcs})
target_link_libraries(mpseq_server PUBLIC mpseq_api CLI11::CLI11 spdlog::spdlog prometheus-cpp::core
                      SQLite::SQLite3 PkgConfig::LIBPQ OpenSSL::Crypto PkgConfig::HTTPLIB)
target_compile_definitions(mpseq_server PUBLIC MPSEQ_WEB_DIR="${CMAKE_CURRENT_SOURCE_DIR}/web"
                           MPSEQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(mpseq main.cpp)
target_link_libraries(mpseq PRIVATE mpseq_server)
set_target_properties(mpseq PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
