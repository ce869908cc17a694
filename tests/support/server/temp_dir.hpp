#pragma once
// A fresh directory under the system's temporary directory, removed with everything in it (and
// made writable again first) when the test ends.
#include <filesystem>
#include <string>

namespace mpseq::testing {

class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::string str() const { return path_.string(); }
  // Writes `text` to path()/relative, creating the directories on the way; the file's path.
  std::filesystem::path write(const std::string& relative, const std::string& text) const;

 private:
  std::filesystem::path path_;
};

}  // namespace mpseq::testing
