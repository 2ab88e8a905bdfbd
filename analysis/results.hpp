#pragma once
/// Reading a campaign's results for the analysis binaries.
///
/// Guarantees: `read_campaign_results(folder)` reads `folder/campaign.json` (the runner's index,
/// campaigns/README.md "Results") and, for every case it lists, `folder/<id>/result.json`.
/// A case without `result.json` has not finished: it is skipped and listed, never an error.
/// Anything damaged (an unreadable or malformed index or result, a key missing or of the wrong
/// type, a case id that could name a file outside the folder, an index parameter that disagrees
/// with the case the result was made from) is a superdem::Error naming the file and the JSON
/// path, so that a figure is never made from half-read data.
///
/// The physics of a case is taken from its result (the resolved case in `result.json/case`:
/// `contact/mu`, `seed`, the one shape's `s`, 2 for a sphere), not from the index: the index
/// only names the cases and their fidelity (the one parameter the case does not record).
#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

#include "output.hpp"

namespace superdem::analysis {

/// One finished case with a packing result.
struct PackingCase {
  std::string id;
  std::string result_file;  ///< the result.json it was read from
  double s = 2.0;           ///< the superball exponent of the case's one shape
  std::string fidelity;     ///< the campaign's `fidelity` parameter; empty when not a parameter
  double mu = 0.0;          ///< sphere friction coefficient, /case/contact/mu
  long seed = 1;            ///< /case/seed
  nlohmann::json packing;   ///< result.json's `packing` object (src/protocols/driver.cpp)
  long bodies = 0;          ///< result.json's `bodies`; 0 when the result does not say
  long spheres = 0;         ///< result.json's `spheres` (all bodies'); 0 when the result does not say
  nlohmann::json performance;  ///< result.json's `performance` (run_command.cpp); null when absent
};

/// A case that is listed in the index but cannot be used, and why.
struct SkippedCase {
  std::string id;
  std::string reason;  ///< "not finished (no result.json)", "not a packing run"
};

struct CampaignResults {
  std::string folder;                ///< results/<campaign>
  std::string name;                  ///< the campaign's name (index key `campaign`)
  std::vector<PackingCase> packings;  ///< in the index's order
  std::vector<SkippedCase> skipped;
};

/// Reads the index and every finished case (see the guarantees above).
CampaignResults read_campaign_results(const std::string& folder);

/// Several campaigns' results read as one (a figure drawn from several campaigns, e.g. one
/// flow campaign per shape): the cases in the order of `folders`; with two or more folders each
/// id is prefixed with its campaign's name and a slash ("reduced_shear_s6/mu0_v_upp1_seed1"),
/// `folder` and `name` are the folders' and names joined by " + ". One folder reads as the
/// overload above. No folder, or the same campaign twice, is a superdem::Error.
CampaignResults read_campaign_results(const std::vector<std::string>& folders);

/// Throws a superdem::Error when `folders` is empty or names one campaign twice; `names` are
/// the campaign names read from the folders, in the same order.
void check_distinct_campaigns(const std::vector<std::string>& folders, const std::vector<std::string>& names);

/// The merge behind the several-folder readers (read_campaign_results above,
/// read_shear_results): `read(folder)` each folder, check that they are distinct campaigns,
/// and join their `folder` and `name` by " + "; `append(out, part, prefix)` moves a part's
/// cases into `out`, prefixing their ids with `prefix` (the campaign's name and a slash when
/// there are two or more folders, else empty). One folder is `read` alone.
template <class Results, class Read, class Append>
Results read_merged(const std::vector<std::string>& folders, Read read, Append append) {
  if (folders.size() == 1) return read(folders.front());
  std::vector<Results> parts;
  std::vector<std::string> names, paths;
  for (const std::string& f : folders) {
    parts.push_back(read(f));
    names.push_back(parts.back().name);
    paths.push_back(parts.back().folder);
  }
  check_distinct_campaigns(folders, names);
  Results out;
  out.folder = joined(paths, " + ");
  out.name = joined(names, " + ");
  for (Results& part : parts) append(out, part, part.name + "/");
  return out;
}

/// One case as the campaign index lists it, whatever its protocol (for the flow figures, whose
/// cases read_campaign_results skips): the id and parameters, checked as read_campaign_results
/// checks them (a valid id, parameters an object), and where its result is.
struct IndexedCase {
  std::string id;
  nlohmann::json parameters;  ///< an object (empty when the index gives none)
  std::string result_file;    ///< folder/<id>/result.json
  bool finished = false;      ///< result_file exists
};

struct CampaignIndex {
  std::string folder;
  std::string name;
  std::vector<IndexedCase> cases;  ///< in the index's order
};

/// Reads and checks `folder/campaign.json` alone (the same errors as read_campaign_results).
CampaignIndex read_campaign_index(const std::string& folder);

/// A JSON file, parsed; an Error naming the file when it cannot be read or is not JSON.
nlohmann::json read_json_file(const std::string& file);

/// The value at `pointer` (e.g. "/packing_fraction/phi") of `j`, which must be a number.
/// Throws superdem::Error("<file>: <prefix><pointer>", ...) when it is missing or not a number.
double number_at(const nlohmann::json& j, const std::string& pointer, const std::string& file,
                 const std::string& prefix = "/packing");

/// The same for an array of numbers.
std::vector<double> numbers_at(const nlohmann::json& j, const std::string& pointer,
                               const std::string& file, const std::string& prefix = "/packing");

/// A series label for a shape: "s = 3", "s = 3*" for the `star` fidelity (the study's 2* and
/// 3*), "s = 3 (paper)" for any other fidelity when `show_fidelity` (the campaign has more than
/// one non-star fidelity of that s).
std::string shape_label(double s, const std::string& fidelity, bool show_fidelity);

/// Numbers in CSV and labels: the shortest form that reads back exactly ("0.1", "1e-05", "3").
std::string format_number(double x);

}  // namespace superdem::analysis
