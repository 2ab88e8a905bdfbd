#pragma once
/// The `superdem-render` command line (CLI11), with an optional JSON scene file whose keys are
/// the long option names. Guarantees: exit code 0 on success; 2 for a usage error or a missing
/// or damaged input (one line on stderr naming the file and line, or the option or JSON key);
/// 3 if OpenGL fails. The output PNG appears complete or not at all.
namespace superdem::render {

int run_render_command(int argc, const char* const* argv);

}  // namespace superdem::render
