// superdem-fidelity: the packings' speed/accuracy chart and the fidelity rule (issue 10) from a
// campaign whose shapes were run at several fidelities (campaigns/fidelity_packing.json).
#include <fmt/format.h>

#include "fidelity.hpp"
#include "figure_main.hpp"

int main(int argc, char** argv) {
  using namespace superdem::analysis;
  return figure_command(
      argc, argv, "fidelity", "Speed against accuracy: phi, z, face-face fraction and cost against clump fidelity", {},
      [](const std::string& program, const std::vector<std::string>& folders, const std::string& out, bool plot) {
        const CampaignResults results = read_campaign_results(folders);
        for (const SkippedCase& s : results.skipped)
          fmt::print("{}: skipped case {}: {}\n", program, s.id, s.reason);
        const ShearResults flows = read_shear_results(folders);
        const bool packings = write_fidelity(results, out, plot);
        const bool flow = write_flow_fidelity(flows, out, plot);
        if (!packings && !flow) {
          fmt::print(stderr,
                     "{}: no data: no shape of {} was packed at three or more fidelities, and no flow was run "
                     "at two fidelities or time steps\n",
                     program, joined(folders, " + "));
          return exit_no_data;
        }
        for (const FlowChoice& c : flow_fidelity_rule(reduce_flow_fidelity(flows)))
          fmt::print("{}: flow s = {}, mu = {}, v_upp = {}: over {}, reference {}: {}\n", program, format_number(c.s),
                     format_number(c.mu), format_number(c.v_upp), c.over, format_number(c.reference),
                     c.chosen > 0.0 ? fmt::format("{} is {:.3g}x cheaper and agrees", format_number(c.chosen), c.cost_ratio)
                                    : std::string("nothing cheaper agrees"));
        if (packings)
          for (const FidelityChoice& c : fidelity_rule(reduce_fidelity(results)))
          fmt::print("{}: s = {}: {} (reference {}, {} spheres){}\n", program, format_number(c.s),
                     c.chosen.empty() ? std::string("no cheaper rung agrees")
                                      : fmt::format("{} ({} spheres), {:.3g}x cheaper", c.chosen,
                                                    format_number(c.chosen_spheres), c.cost_ratio),
                     c.reference, format_number(c.reference_spheres),
                     c.usable ? "" : "; the reference has one seed, so no spread: run more seeds");
        fmt::print("{}: {} packing and {} flow cases of campaign {} -> {}/\n", program, results.packings.size(),
                   flows.cases.size(), results.name, out);
        return 0;
      });
}
