#pragma once
// Test files. A test writes into a folder of its process's own under the system's temporary folder, so
// that two test runs on one machine at once (two ctest runs, a test run beside a sweep) never share one.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace testing_support {

/// <tmp>/solo12-tests-<pid>/<name> (not created).
inline std::string scratchPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("solo12-tests-" + std::to_string(::getpid())) / name).string();
}

/// The whole text of a file ("" when it cannot be read).
inline std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace testing_support
