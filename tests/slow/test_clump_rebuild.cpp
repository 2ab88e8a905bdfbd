// Rebuilds every committed clump (clumps/*.txt) from the command in its header and demands the
// same bytes: the builder is deterministic and the committed files are what it makes.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "geometry/clump_io.hpp"
#include "io/shape_file.hpp"

namespace superdem {
namespace {

std::string slurp(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(ClumpRebuild, EveryCommittedClumpIsReproducedBitForBit) {
  const std::filesystem::path dir = std::filesystem::path(SUPERDEM_SOURCE_DIR) / "clumps";
  int rebuilt = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".txt") continue;
    const ClumpFile committed = read_clump_file(entry.path().string());
    std::istringstream command(committed.metadata.at("command"));
    std::vector<std::string> args;
    for (std::string word; command >> word;) args.push_back(word);
    ASSERT_GE(args.size(), 2u);
    args.erase(args.begin());  // "superdem"; args[0] is now "clump"
    const auto stem = std::filesystem::temp_directory_path() /
                      ("superdem_rebuild_" + entry.path().stem().string());
    args.insert(args.end(), {"-o", stem.string(), "--format", "all"});
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    ASSERT_EQ(clump_command(int(argv.size()), argv.data()), 0) << entry.path();
    for (const char* ext : {".txt", ".json", ".mol"}) {
      auto committed_file = entry.path();
      committed_file.replace_extension(ext);
      EXPECT_EQ(slurp(stem.string() + ext), slurp(committed_file)) << committed_file;
      std::filesystem::remove(stem.string() + ext);
    }
    ++rebuilt;
  }
  EXPECT_GE(rebuilt, 11);
}

}  // namespace
}  // namespace superdem
