#pragma once
/// The `superdem` subcommands. Each takes the arguments after its own name (argv[0] is the
/// subcommand's name) and returns the process exit code; a superdem::Error escaping one is
/// printed as one line by main().
namespace superdem {

int run_command(int argc, char** argv);    ///< superdem run case.json
int clump_command(int argc, char** argv);  ///< superdem clump --s S ...
int bench_command(int argc, char** argv);  ///< superdem bench
int campaign_command(int argc, char** argv);  ///< superdem campaign run|status FILE
int figures_command(int argc, char** argv);  ///< superdem figures RESULTS_OR_CAMPAIGN

}  // namespace superdem
