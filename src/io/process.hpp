#pragma once
/// Running another program by argument vector (never through a shell), in a given folder.
#include <string>
#include <vector>

namespace superdem {

/// Runs `args` (args[0] looked up on PATH) with `folder` as its working directory (the
/// caller's when empty) and waits for it. Returns its exit code; 126 when the folder cannot be
/// entered, 127 when the program cannot be started, 128 + signal when it was killed. A failed
/// fork is a superdem::Error.
int run_in_folder(const std::vector<std::string>& args, const std::string& folder);

}  // namespace superdem
