#pragma once
/// A campaign (`superdem campaign run|status FILE`): a JSON file naming a base case, defaults,
/// a shape table and sweeps (cartesian products over named parameters) or explicit cases, that
/// expands into cases with stable, readable ids (`s3_mu0.1_seed2`).
///
/// Guarantees of read_campaign():
///  - every key of the campaign file is checked (unknown key, wrong type, value out of range,
///    empty sweep); an error names the campaign file and the JSON path (`/sweep/mu/3`), the value
///    and what was expected;
///  - every expanded case is checked by the case reader (`read_case`) before anything runs; its
///    error path is mapped back to the place in the campaign (or base case) file that set the
///    value (`/defaults/contact/kn`, `/sweep/mu/1`, `/shapes/3/high`);
///  - case ids are unique and made only of letters, digits and `. _ + -` (no `/`, no `..`, no
///    leading `.` or `-`), so `results/<campaign>/<id>/` can never leave the campaign's folder;
///  - nothing is written.
/// The format is documented in campaigns/README.md and campaigns/schema.json.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace superdem {

enum class CampaignTier { demo, reduced, paper };

/// Where a value came from: a file and a JSON path in it.
struct CampaignOrigin {
  std::string file;
  std::string pointer;  ///< "" is the whole document
};

/// One parameter of one case: a named parameter (`s`, `fidelity`, `mu`, `seed`) or a JSON
/// pointer into the case (`/protocol/target_pressure`).
struct CaseParameter {
  std::string name;
  nlohmann::json value;
  std::string origin;  ///< JSON path in the campaign file (`/sweep/mu/3`, `/cases/2/mu`)
};

/// Which part of the campaign set a part of the case: `case_pointer` and everything below it
/// came from `origin` (below it too, unless `exact`: a shape-table entry given as a file name).
struct CaseProvenance {
  std::string case_pointer;
  CampaignOrigin origin;
  bool exact = false;
};

struct CampaignCase {
  std::string id;
  std::string origin;                     ///< `/sweep`, `/sweep/1` or `/cases/4`
  std::vector<CaseParameter> parameters;  ///< in the canonical order (s, fidelity, mu, pointers, seed)
  nlohmann::json case_json;               ///< the case given to `superdem run` (absolute file names)
  std::vector<CaseProvenance> provenance;  ///< in the order written; later entries win
};

struct Campaign {
  std::string file;         ///< the campaign file, as given
  std::string name;
  std::string description;
  CampaignTier tier = CampaignTier::demo;
  std::vector<CampaignCase> cases;  ///< sweeps first (in file order), then explicit cases
};

/// Reads, validates, expands and checks a campaign file (see the guarantees above).
Campaign read_campaign(const std::string& file);

/// The same from parsed JSON; relative file names are taken from `base_dir`, errors name `file`.
Campaign parse_campaign(const nlohmann::json& json, const std::string& file, const std::string& base_dir);

/// Where in the campaign a case's JSON path came from (for error messages).
CampaignOrigin origin_of(const CampaignCase& c, const std::string& case_pointer);

/// Throws superdem::Error(where, ...) unless `id` is a safe folder name (see above).
void check_case_id(const std::string& id, const std::string& where);

/// The label of one parameter value in a case id: `0.1`, `1e-05`, `3`, `high`.
std::string value_label(const nlohmann::json& value);

std::string tier_name(CampaignTier tier);

/// The campaign's index written into its results folder (`campaign.json`): name, tier, file,
/// and every case's id and parameters, for the analysis binaries.
nlohmann::json campaign_index(const Campaign& campaign);

}  // namespace superdem
