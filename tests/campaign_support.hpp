#pragma once
// Helpers of the campaign tests: fixture paths, the superdem command, waiting for files.
#include <chrono>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "support.hpp"

namespace superdem::campaign_tests {

/// A committed campaign fixture (campaigns/tests/<name>).
inline std::string fixture(const std::string& name) {
  return std::string(SUPERDEM_SOURCE_DIR) + "/campaigns/tests/" + name;
}

/// Runs `superdem campaign ARGS...` to completion; its stdout and stderr go to `log`.
inline int campaign(const std::vector<std::string>& args, const std::string& log) {
  std::vector<std::string> argv = {SUPERDEM_BINARY, "campaign"};
  argv.insert(argv.end(), args.begin(), args.end());
  return scenes::run_program(argv, log);
}

inline pid_t spawn_campaign(const std::vector<std::string>& args, const std::string& log) {
  std::vector<std::string> argv = {SUPERDEM_BINARY, "campaign"};
  argv.insert(argv.end(), args.begin(), args.end());
  return scenes::spawn(argv, log);
}

/// Polls `done` every 10 ms for at most `seconds`; true if it became true.
inline bool wait_until(const std::function<bool()>& done, double seconds = 120.0) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return done();
}

inline nlohmann::json read_json(const std::string& file) { return nlohmann::json::parse(scenes::slurp(file)); }

/// A file's modification time and bytes, to show it was not rewritten.
struct FileMark {
  std::filesystem::file_time_type mtime;
  std::string bytes;
  bool operator==(const FileMark&) const = default;
};
inline FileMark mark(const std::string& file) { return {std::filesystem::last_write_time(file), scenes::slurp(file)}; }

}  // namespace superdem::campaign_tests
