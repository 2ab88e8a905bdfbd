#pragma once
/// Fig. 3 of the study (PHYSICS.md §7.3), the structure of the packings:
///  (a) g(r) of the most cube-like shape (largest s) at the smallest and the largest mu of the
///      campaign (the study: s = 6, mu = 0 and 1); inset, the fraction of bodies with at least
///      one face-face contact against mu, for every non-spherical shape (the study: s = 6);
///  (b), (c) P(f) of the normal body-body forces f/<f> for the most and least spherical shapes
///      (the study: s = 2 and 6) at the smallest (b) and the largest (c) mu;
/// and, not in the study, the distribution of the number of sphere contacts per touching body
/// pair (fig3_sphere_contacts.png): how often the clump model makes one body contact from
/// several sphere contacts (the study names it as a cause of its low z).
/// The local-structure images of the study's Fig. 3a are the renderer's (figures/fig3/README.md).
///
/// Reduction rules (written here because they are choices):
///  - g(r): each packing's g (result.json `radial_distribution`) is interpolated linearly onto
///    the bin centres of the first case of its group, up to the smallest r_max of the group
///    (seeds of one case have slightly different boxes, hence bins); mean and standard error
///    over the seeds at each r.
///  - face-face fraction: `contact_topology.face_face_body_fraction` (20 degree face cone),
///    mean and standard error over seeds, as in Fig. 2.
///  - P(f): the normalised forces `force_distribution.f` of all seeds of a group are pooled
///    (each is already f/<f> of its own packing) and counted in bins of `pf_bin_width` from 0
///    (bins below 0 when a tensile force, left by the damping, occurs), value in [lo, hi),
///    the last bin closed; P = count / (M width) with M all pooled contacts, so P integrates to 1.
///  - sphere contacts per pair: `body_contacts.sphere_contacts_per_pair_histogram` summed over
///    the seeds, as a fraction of all pooled body pairs.
#include <string>
#include <vector>

#include "results.hpp"
#include "stats.hpp"

namespace superdem::analysis {

struct Fig3Options {
  double pf_bin_width = 0.2;  ///< in units of <f>
};

/// One physical case: (s, fidelity, mu), with the ids of its seeds.
struct Fig3Group {
  double s = 2.0;
  std::string fidelity;
  double mu = 0.0;
  std::vector<const PackingCase*> cases;
};

struct RadialCurve {
  std::vector<double> r;
  std::vector<SeedMean> g;
};

struct ForceHistogramPooled {
  std::vector<double> lo, hi;
  std::vector<long> counts;
  std::vector<double> density;
  long contacts = 0;  ///< M, all pooled contacts
};

/// The groups in order of s, fidelity (star last), mu.
std::vector<Fig3Group> fig3_groups(const CampaignResults& results);

RadialCurve mean_radial_distribution(const Fig3Group& group);
SeedMean face_face_fraction(const Fig3Group& group);
ForceHistogramPooled pooled_force_histogram(const Fig3Group& group, double bin_width);
/// [k] = pooled number of body pairs with k sphere contacts ([0] = 0).
std::vector<long> pooled_sphere_contacts(const Fig3Group& group);

/// Writes fig3_gr.csv, fig3_face_face.csv, fig3_pf.csv, fig3_sphere_contacts.csv, fig3.gp and
/// fig3_sphere_contacts.gp into `folder`; runs gnuplot when `plot`.
void write_fig3(const CampaignResults& results, const std::string& folder, bool plot,
                const Fig3Options& options = {});

}  // namespace superdem::analysis
