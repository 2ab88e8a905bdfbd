#pragma once
/// The shared main() of the analysis binaries: `superdem-figN RESULTS... [-o DIR] [--no-plot]`.
/// RESULTS is a campaign's results folder (results/<campaign>, with campaign.json); several are
/// read as one campaign (results.hpp: read_campaign_results(folders)). Cases not
/// finished (or not packings) are skipped and listed. Exit codes: 0 written, 2 bad input or a
/// damaged result (one line naming the file), 3 internal error, 5 no finished case to draw.
#include <functional>
#include <string>
#include <vector>

#include "results.hpp"

namespace superdem::analysis {

/// Exit code when a campaign has no data for a figure (superdem figures reports it skipped).
inline constexpr int exit_no_data = 5;

using FigureWriter =
    std::function<void(const CampaignResults&, const std::string& folder, bool plot)>;

int figure_main(int argc, char** argv, const std::string& figure, const std::string& description,
                const FigureWriter& write, const std::function<void(void*)>& add_options = {});

/// What a figure does once its command line is read: draw from `results` into `out`.
using FigureBody = std::function<int(const std::string& program, const std::vector<std::string>& results,
                                     const std::string& out, bool plot)>;

/// The command of every figure binary: RESULTS, -o, --no-plot and `add_options`' own (it gets a
/// CLI::App*), parsed; then `body`, with a superdem::Error as one line and exit 2 and any other
/// exception as one line and exit 3. figure_main is this with the packing figures' body.
int figure_command(int argc, char** argv, const std::string& figure, const std::string& description,
                   const std::function<void(void*)>& add_options, const FigureBody& body);

}  // namespace superdem::analysis
