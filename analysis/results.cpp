#include "results.hpp"

#include <fmt/format.h>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>

#include "io/error.hpp"

namespace superdem::analysis {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

json read_json(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw Error(file, "cannot be read");
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    throw Error(file, std::string("is not valid JSON (") + e.what() + ")");
  }
}

/// The runner's own rule for ids (campaigns/README.md): letters, digits and `. _ + -`, not
/// starting with `.` or `-`, no `..`; checked again here because the id becomes a path.
bool safe_id(const std::string& id) {
  if (id.empty() || id.size() > 120 || id[0] == '.' || id[0] == '-') return false;
  if (id.find("..") != std::string::npos) return false;
  for (char c : id)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '+' ||
          c == '-'))
      return false;
  return true;
}

const json* at(const json& j, const std::string& pointer) {
  try {
    const json::json_pointer p(pointer);
    return j.contains(p) ? &j.at(p) : nullptr;
  } catch (const json::exception&) {
    return nullptr;
  }
}

/// The case's one shape exponent: `s` of the resolved shape, 2 for a sphere, else the index's.
double case_s(const json& result, const json& parameters, const std::string& file) {
  const json* shapes = at(result, "/case/shapes");
  if (!shapes || !shapes->is_array() || shapes->empty())
    throw Error(file + ": /case/shapes", "missing or empty (the resolved case must be there)");
  const json& shape = (*shapes)[0];
  std::optional<double> s;
  if (shape.contains("sphere")) s = 2.0;
  if (shape.contains("s")) s = number_at(shape, "/s", file, "/case/shapes/0");
  if (parameters.contains("s")) {
    if (!parameters["s"].is_number()) throw Error(file, "the index's parameter s is not a number");
    const double p = parameters["s"].get<double>();
    if (s && std::abs(*s - p) > 1e-12)
      throw Error(file + ": /case/shapes/0/s",
                  fmt::format("s = {} differs from the campaign index's s = {}", *s, p));
    s = p;
  }
  if (!s) throw Error(file + ": /case/shapes/0/s", "the shape states no s and the index gives none");
  return *s;
}

}  // namespace

double number_at(const json& j, const std::string& pointer, const std::string& file,
                 const std::string& prefix) {
  const json* v = at(j, pointer);
  if (!v) throw Error(file + ": " + prefix + pointer, "missing");
  if (!v->is_number()) throw Error(file + ": " + prefix + pointer, "is not a number");
  const double x = v->get<double>();
  if (!std::isfinite(x)) throw Error(file + ": " + prefix + pointer, "is not finite");
  return x;
}

std::vector<double> numbers_at(const json& j, const std::string& pointer, const std::string& file,
                               const std::string& prefix) {
  const json* v = at(j, pointer);
  if (!v) throw Error(file + ": " + prefix + pointer, "missing");
  if (!v->is_array()) throw Error(file + ": " + prefix + pointer, "is not an array");
  std::vector<double> out;
  out.reserve(v->size());
  for (std::size_t k = 0; k < v->size(); ++k) {
    if (!(*v)[k].is_number())
      throw Error(file + ": " + prefix + pointer + "/" + std::to_string(k), "is not a number");
    out.push_back((*v)[k].get<double>());
  }
  return out;
}

CampaignResults read_campaign_results(const std::string& folder) {
  CampaignResults out;
  out.folder = folder;
  const CampaignIndex index = read_campaign_index(folder);
  out.name = index.name;
  for (std::size_t k = 0; k < index.cases.size(); ++k) {
    const std::string where = (fs::path(folder) / "campaign.json").string() + ": /cases/" + std::to_string(k);
    const std::string& id = index.cases[k].id;
    const json& parameters = index.cases[k].parameters;
    const std::string& file = index.cases[k].result_file;
    if (!index.cases[k].finished) {
      out.skipped.push_back({id, "not finished (no result.json)"});
      continue;
    }
    const json result = read_json(file);
    if (!result.is_object()) throw Error(file, "is not a JSON object");
    if (!result.contains("packing")) {
      out.skipped.push_back({id, "not a packing run (no /packing in result.json)"});
      continue;
    }
    PackingCase p;
    p.id = id;
    p.result_file = file;
    p.packing = result["packing"];
    if (!p.packing.is_object()) throw Error(file + ": /packing", "is not an object");
    p.mu = number_at(result, "/case/contact/mu", file, "");
    p.seed = static_cast<long>(number_at(result, "/case/seed", file, ""));
    p.s = case_s(result, parameters, file);
    if (result.contains("bodies")) p.bodies = static_cast<long>(number_at(result, "/bodies", file, ""));
    if (result.contains("spheres")) p.spheres = static_cast<long>(number_at(result, "/spheres", file, ""));
    if (result.contains("performance")) {
      p.performance = result["performance"];
      if (!p.performance.is_object()) throw Error(file + ": /performance", "is not an object");
    }
    if (parameters.contains("mu") &&
        !(parameters["mu"].is_number() && std::abs(parameters["mu"].get<double>() - p.mu) < 1e-15))
      throw Error(file + ": /case/contact/mu",
                  fmt::format("mu = {} differs from the campaign index's {}", p.mu,
                              parameters["mu"].dump()));
    if (parameters.contains("fidelity")) {
      if (!parameters["fidelity"].is_string())
        throw Error(where + "/parameters/fidelity", "is not a string");
      p.fidelity = parameters["fidelity"].get<std::string>();
    }
    out.packings.push_back(std::move(p));
  }
  return out;
}

void check_distinct_campaigns(const std::vector<std::string>& folders, const std::vector<std::string>& names) {
  if (folders.empty()) throw Error("RESULTS", "no results folder given");
  for (std::size_t a = 0; a < names.size(); ++a)
    for (std::size_t b = 0; b < a; ++b)
      if (names[a] == names[b])
        throw Error(folders[a], fmt::format("holds campaign {}, as {} does: a campaign can be read only once",
                                            names[a], folders[b]));
}

CampaignResults read_campaign_results(const std::vector<std::string>& folders) {
  return read_merged<CampaignResults>(
      folders, [](const std::string& f) { return read_campaign_results(f); },
      [](CampaignResults& out, CampaignResults& part, const std::string& prefix) {
        for (PackingCase& c : part.packings) {
          c.id = prefix + c.id;
          out.packings.push_back(std::move(c));
        }
        for (SkippedCase& c : part.skipped) out.skipped.push_back({prefix + c.id, c.reason});
      });
}

CampaignIndex read_campaign_index(const std::string& folder) {
  CampaignIndex out;
  out.folder = folder;
  const std::string index_file = (fs::path(folder) / "campaign.json").string();
  if (!fs::exists(index_file))
    throw Error(index_file, "not found: not a campaign's results folder (superdem campaign run writes it)");
  const json index = read_json(index_file);
  if (!index.is_object() || index.value("format", "") != "superdem-campaign-index")
    throw Error(index_file + ": /format", "is not \"superdem-campaign-index\"");
  if (!index.contains("campaign") || !index["campaign"].is_string())
    throw Error(index_file + ": /campaign", "missing or not a string");
  out.name = index["campaign"].get<std::string>();
  if (!index.contains("cases") || !index["cases"].is_array())
    throw Error(index_file + ": /cases", "missing or not an array");
  const json& cases = index["cases"];
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const std::string where = index_file + ": /cases/" + std::to_string(k);
    const json& c = cases[k];
    if (!c.is_object() || !c.contains("id") || !c["id"].is_string())
      throw Error(where + "/id", "missing or not a string");
    IndexedCase entry;
    entry.id = c["id"].get<std::string>();
    if (!safe_id(entry.id)) throw Error(where + "/id", "\"" + entry.id + "\" is not a valid case id");
    entry.parameters = c.value("parameters", json::object());
    if (!entry.parameters.is_object()) throw Error(where + "/parameters", "is not an object");
    entry.result_file = (fs::path(folder) / entry.id / "result.json").string();
    entry.finished = fs::exists(entry.result_file);
    out.cases.push_back(std::move(entry));
  }
  return out;
}

json read_json_file(const std::string& file) { return read_json(file); }

std::string shape_label(double s, const std::string& fidelity, bool show_fidelity) {
  std::string label = "s = " + format_number(s);
  if (fidelity == "star") return label + "*";
  if (show_fidelity && !fidelity.empty()) label += " (" + fidelity + ")";
  return label;
}

std::string format_number(double x) { return fmt::format("{}", x); }

}  // namespace superdem::analysis
