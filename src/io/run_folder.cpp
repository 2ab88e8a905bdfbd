#include "io/run_folder.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "io/error.hpp"

namespace superdem {

std::vector<std::string> RunFolder::checkpoints() const {
  std::vector<std::pair<std::int64_t, std::string>> found;
  if (!std::filesystem::exists(checkpoint_folder())) return {};
  static const std::regex name(R"(checkpoint_(\d+)\.h5)");
  for (const auto& entry : std::filesystem::directory_iterator(checkpoint_folder())) {
    std::smatch m;
    const std::string file = entry.path().filename().string();
    if (std::regex_match(file, m, name)) found.push_back({std::stoll(m[1]), entry.path().string()});
  }
  std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<std::string> out;
  for (const auto& f : found) out.push_back(f.second);
  return out;
}

std::optional<Checkpoint> RunFolder::newest_good_checkpoint(const std::string& case_digest,
                                                            std::vector<std::string>& refusals) const {
  for (const std::string& file : checkpoints()) {
    try {
      return read_checkpoint(file, case_digest);
    } catch (const Error& e) {
      refusals.push_back(e.what());
    }
  }
  return std::nullopt;
}

std::string RunFolder::write_checkpoint_verified(const SystemState& state, const CheckpointInfo& info, int keep) const {
  std::filesystem::create_directories(checkpoint_folder());
  const std::string path = fmt::format("{}/checkpoint_{:012d}.h5", checkpoint_folder(), state.step);
  write_checkpoint(path, state, info);
  read_checkpoint(path, info.case_digest);  // throws if what landed on disk is not what we wrote
  const std::vector<std::string> all = checkpoints();
  for (std::size_t k = static_cast<std::size_t>(keep); k < all.size(); ++k) std::filesystem::remove(all[k]);
  return path;
}

void RunFolder::truncate_log_after(std::int64_t step) const {
  const std::string log = file("log.txt");
  std::ifstream in(log);
  if (!in) return;
  std::string kept, line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    if (line[0] == '#') {
      kept += line + "\n";
      continue;
    }
    std::istringstream f(line);
    std::int64_t s;
    if (f >> s && s <= step) kept += line + "\n";
  }
  in.close();
  const std::string partial = log + ".partial";
  {
    std::ofstream out(partial);
    out << kept;
  }
  std::filesystem::rename(partial, log);
}

}  // namespace superdem
