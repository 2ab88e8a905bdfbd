// The code version names the tree that was built, not the one that was configured: results and
// checkpoints carry it.
#include <gtest/gtest.h>

#include <cstdio>
#include <regex>
#include <string>

#include "version/version.hpp"

TEST(Version, IsTheProjectVersionPlusGitDescribeOfTheBuiltTree) {
  // A fixed command (no user input); the tree's state now, which a build from it must match.
  FILE* pipe = popen("git -C '" SUPERDEM_SOURCE_DIR "' describe --always --dirty --tags 2>/dev/null", "r");
  ASSERT_NE(pipe, nullptr);
  std::string describe;
  char buffer[256];
  while (std::fgets(buffer, sizeof buffer, pipe)) describe += buffer;
  pclose(pipe);
  while (!describe.empty() && (describe.back() == '\n' || describe.back() == '\r')) describe.pop_back();
  if (describe.empty()) GTEST_SKIP() << "not a git checkout: the version is <project>+unknown";
  const std::string version = superdem::code_version();
  EXPECT_TRUE(std::regex_match(version, std::regex(R"(\d+\.\d+\.\d+\+.+)"))) << version;
  EXPECT_EQ(version.substr(version.find('+') + 1), describe)
      << "the binary was built from another tree than the checkout's: rebuild";
}
