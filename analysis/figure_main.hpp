#pragma once
/// The shared main() of the analysis binaries: `superdem-figN RESULTS [-o DIR] [--no-plot]`.
/// RESULTS is a campaign's results folder (results/<campaign>, with campaign.json). Cases not
/// finished (or not packings) are skipped and listed. Exit codes: 0 written, 2 bad input or a
/// damaged result (one line naming the file), 3 internal error, 5 no finished case to draw.
#include <functional>
#include <string>

#include "results.hpp"

namespace superdem::analysis {

/// Exit code when a campaign has no data for a figure (superdem figures reports it skipped).
inline constexpr int exit_no_data = 5;

using FigureWriter =
    std::function<void(const CampaignResults&, const std::string& folder, bool plot)>;

int figure_main(int argc, char** argv, const std::string& figure, const std::string& description,
                const FigureWriter& write, const std::function<void(void*)>& add_options = {});

}  // namespace superdem::analysis
