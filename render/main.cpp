// superdem-render: see cli.hpp.
#include "cli.hpp"

int main(int argc, char** argv) {
  return superdem::render::run_render_command(argc, argv);
}
