#pragma once
// Where a test writes its files: a folder of this process's own under the system's temporary folder, so
// that two test runs on one machine at once (two ctest runs, a test run beside a sweep) never share one.
#include <unistd.h>

#include <filesystem>
#include <string>

namespace testing_support {

/// <tmp>/solo12-tests-<pid>/<name> (not created).
inline std::string scratchPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("solo12-tests-" + std::to_string(::getpid())) / name).string();
}

}  // namespace testing_support
