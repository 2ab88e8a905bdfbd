#pragma once
/// The code version, "<project version>+<git describe --always --dirty --tags>" of the tree
/// that was built. It is written at every build (cmake/version.cmake), not at configure time,
/// so results and checkpoints name the commit that computed them; only version.cpp recompiles
/// when it changes.
namespace superdem {

const char* code_version();

}  // namespace superdem
