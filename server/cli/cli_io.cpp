#include "server/cli/cli_io.hpp"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

namespace mpseq::cli {

Expected<std::string> read_input_file(const std::string& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) return Error::at(path, "no such file");
  if (std::filesystem::is_directory(status)) return Error::at(path, "is a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error::at(path, "cannot be read");
  std::string data;
  char buffer[1 << 16];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
    data.append(buffer, static_cast<std::size_t>(in.gcount()));
    if (data.size() > kMaxFileBytes)
      return Error{ErrorCode::limit_exceeded, path + ": larger than the limit of " + std::to_string(kMaxFileBytes) + " bytes",
                   {Problem{path, "file too large"}}};
  }
  return data;
}

Error in_file(const std::string& path, Error error) {
  for (auto& p : error.problems)
    p.where = path + (p.where.empty() ? "" : (p.where[0] == '/' ? "#" : ":") + p.where);
  error.message = path + ": " + error.message;
  return error;
}

int emit(const api::Response& response) {
  if (response.status >= 200 && response.status < 300) {
    std::cout << response.body << '\n';
    return 0;
  }
  // One write for all the lines: std::cerr is unbuffered, every << is a write of its own, and a
  // grammar can have 65 000 problems.
  std::string text;
  try {
    const auto problem = nlohmann::json::parse(response.body);
    text = "error: " + problem.value("detail", problem.value("title", std::string("failed"))) + '\n';
    if (problem.contains("errors"))
      for (const auto& e : problem["errors"]) {
        const std::string where = e.value("pointer", std::string());
        text += "  " + (where.empty() ? "" : where + ": ") + e.value("message", std::string()) + '\n';
      }
  } catch (const std::exception&) {
    text = "error: " + response.body + '\n';
  }
  std::cerr << text;
  std::cout << response.body << '\n';
  return 1;
}

int emit_error(const Error& error) {
  std::cerr << "error: " << error.message << '\n';
  for (const auto& p : error.problems)
    if (p.message != error.message) std::cerr << "  " << (p.where.empty() ? "" : p.where + ": ") << p.message << '\n';
  return 1;
}

}  // namespace mpseq::cli
