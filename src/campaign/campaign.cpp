#include "campaign/campaign.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>

#include "io/case_config.hpp"
#include "io/error.hpp"
#include "io/json_reader.hpp"
#include "io/shape_file.hpp"
#include "version/version.hpp"

namespace superdem {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string shown(const json& value) {
  std::string text = value.dump();
  if (text.size() > 40) text = text.substr(0, 37) + "...";
  return text;
}

std::string absolute_file(const std::string& base_dir, const std::string& file) {
  fs::path p(file);
  if (p.is_relative()) p = fs::path(base_dir) / p;
  return fs::absolute(p).lexically_normal().string();
}

/// Makes the file names of a case absolute. The case keys that name files are `shapes[].file`
/// and `start.file` (README "Case files"); a case given to `superdem run` from the results
/// folder must not depend on where the campaign or base file lies.
void resolve_case_files(json& c, const std::string& base_dir) {
  if (!c.is_object()) return;
  if (auto it = c.find("shapes"); it != c.end() && it->is_array())
    for (json& s : *it)
      if (s.is_object() && s.contains("file") && s["file"].is_string())
        s["file"] = absolute_file(base_dir, s["file"].get<std::string>());
  if (auto it = c.find("start"); it != c.end() && it->is_object() && it->contains("file") && (*it)["file"].is_string())
    (*it)["file"] = absolute_file(base_dir, (*it)["file"].get<std::string>());
}

bool is_prefix(const std::string& prefix, const std::string& pointer) {
  return prefix.empty() || pointer == prefix ||
         (pointer.size() > prefix.size() && pointer.compare(0, prefix.size(), prefix) == 0 && pointer[prefix.size()] == '/');
}

// ---- parameters --------------------------------------------------------------------------

/// The canonical order of parameters, in the expansion (first = slowest) and in case ids:
/// shape first (s, then its fidelity), then friction, then any JSON pointer, the seed last, so
/// that the seeds of one physical point are neighbours in every listing.
int parameter_rank(const std::string& name) {
  if (name == "s") return 0;
  if (name == "fidelity") return 1;
  if (name == "mu") return 2;
  if (name == "seed") return 4;
  return 3;
}

bool parameter_less(const std::string& a, const std::string& b) {
  const int ra = parameter_rank(a), rb = parameter_rank(b);
  return ra != rb ? ra < rb : a < b;
}

/// The part of the case a parameter sets (for overlap checks).
std::string parameter_target(const std::string& name) {
  if (name == "s" || name == "fidelity") return "/shapes";
  if (name == "mu") return "/contact/mu";
  if (name == "seed") return "/seed";
  return name;
}

std::string last_token(const std::string& pointer) { return pointer.substr(pointer.rfind('/') + 1); }

/// The prefix of a parameter's value in a case id: `s3`, `mu0.1`, `seed2`, `high`,
/// `target_pressure1e-05`.
std::string id_prefix(const std::string& name) {
  if (name == "fidelity") return "";
  if (name.starts_with("/")) return last_token(name);
  return name;
}

void check_parameter_name(const std::string& name, const std::string& where) {
  if (name == "s" || name == "fidelity" || name == "mu" || name == "seed") return;
  if (!name.starts_with("/"))
    throw Error(where, "unknown parameter; the named ones are s, fidelity, mu and seed, any other is a JSON pointer "
                       "into the case (\"/protocol/target_pressure\")");
  try {
    (void)json::json_pointer(name);
  } catch (const json::exception&) {
    throw Error(where, "not a valid JSON pointer");
  }
  if (name == "/name") throw Error(where, "the case name is the case id, set by the campaign");
  if (last_token(name).empty()) throw Error(where, "a JSON pointer must name a key");
}

/// Checks one value of a named parameter (ranges of PHYSICS.md: superballs from the sphere s = 2
/// to near-cubes, s <= 10 as the case reader's clump files allow in practice; Coulomb friction
/// mu >= 0, at most the case reader's 10; seeds positive integers).
void check_parameter_value(const std::string& name, const json& v, const std::string& where, bool swept) {
  if (name == "s") {
    if (!v.is_number()) throw Error(where, "s: expected a number, got " + shown(v));
    const double s = v.get<double>();
    if (!std::isfinite(s) || s < 2.0 || s > 10.0)
      throw Error(where, fmt::format("s = {} is out of range: the superball exponent must be in [2, 10]", shown(v)));
  } else if (name == "mu") {
    if (!v.is_number()) throw Error(where, "mu: expected a number, got " + shown(v));
    const double mu = v.get<double>();
    if (!std::isfinite(mu) || mu < 0.0 || mu > 10.0)
      throw Error(where, fmt::format("mu = {} is out of range: the friction coefficient must be in [0, 10]", shown(v)));
  } else if (name == "seed") {
    if (!v.is_number_integer() || (v.is_number_unsigned() ? v.get<std::uint64_t>() < 1 : v.get<std::int64_t>() < 1) ||
        (v.is_number_unsigned() && v.get<std::uint64_t>() > static_cast<std::uint64_t>(INT64_MAX)))
      throw Error(where, "seed: expected a positive integer, got " + shown(v));
  } else if (name == "fidelity") {
    if (!v.is_string()) throw Error(where, "fidelity: expected a string (a key of the shape table), got " + shown(v));
    check_case_id(v.get<std::string>(), where);
  } else if (swept && !(v.is_number() || v.is_string() || v.is_boolean())) {
    throw Error(where, "a swept value must be a number, a string or a boolean (it labels case ids), got " + shown(v));
  }
}

void check_no_overlap(const std::vector<std::string>& names, const std::string& where) {
  for (std::size_t a = 0; a < names.size(); ++a)
    for (std::size_t b = 0; b < names.size(); ++b) {
      if (a == b) continue;
      // s and fidelity choose the whole shape first; pointers are applied after it, so
      // `/shapes/0/size` refines the chosen shape rather than fighting it.
      if (names[a] == "s" || names[a] == "fidelity" || names[b] == "s" || names[b] == "fidelity") continue;
      if (is_prefix(parameter_target(names[a]), parameter_target(names[b])))
        throw Error(where, fmt::format("the parameters \"{}\" and \"{}\" set the same part of the case ({})", names[a],
                                       names[b], parameter_target(names[a])));
    }
}

// ---- the shape table ---------------------------------------------------------------------

struct ShapeEntry {
  json shape;  ///< case keys of one shape, without its name
  CampaignOrigin origin;
  bool exact = false;  ///< the entry was a bare file name
};

struct ShapeRow {
  double s = 0.0;
  std::string key;
  std::map<std::string, ShapeEntry> fidelities;
};

std::vector<ShapeRow> read_shape_table(const JsonReader& campaign, const std::string& file,
                                       const std::string& base_dir) {
  std::vector<ShapeRow> table;
  const json& raw = campaign.raw("shapes");
  const std::string path = campaign.child_path("shapes");
  if (!raw.is_object() || raw.empty())
    throw Error(path, "expected a non-empty object {\"<s>\": {\"<fidelity>\": clump file or shape}}, got " + shown(raw));
  for (auto row = raw.begin(); row != raw.end(); ++row) {
    const std::string row_path = path + "/" + row.key();
    ShapeRow r;
    r.key = row.key();
    std::size_t used = 0;
    try {
      r.s = std::stod(row.key(), &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != row.key().size() || !std::isfinite(r.s) || r.s < 2.0 || r.s > 10.0)
      throw Error(row_path, "a shape-table key must be the superball exponent s, a number in [2, 10]");
    for (const ShapeRow& other : table)
      if (other.s == r.s) throw Error(row_path, "s = " + other.key + " is in the table twice");
    if (!row->is_object() || row->empty())
      throw Error(row_path, "expected a non-empty object {\"<fidelity>\": clump file or shape}, got " + shown(*row));
    for (auto f = row->begin(); f != row->end(); ++f) {
      const std::string entry_path = row_path + "/" + f.key();
      check_case_id(f.key(), entry_path);
      ShapeEntry e;
      e.origin = {file, entry_path};
      if (f->is_string()) {
        e.shape = {{"file", absolute_file(base_dir, f->get<std::string>())}};
        e.exact = true;
      } else {
        const JsonReader er(*f, entry_path);
        if (er.has("file") == er.has("sphere"))
          throw Error(entry_path, "give exactly one of \"file\" (a clump file) and \"sphere\" (its radius)");
        if (er.has("file")) e.shape["file"] = absolute_file(base_dir, er.string("file"));
        if (er.has("sphere")) e.shape["sphere"] = er.raw("sphere");
        if (er.has("mass")) e.shape["mass"] = er.raw("mass");
        if (er.has("size")) e.shape["size"] = er.raw("size");
        er.finish();
      }
      if (e.shape.contains("file")) {
        // The table maps s to a clump built for that s: a file whose header states another s
        // would silently simulate the wrong shape.
        const std::string clump_file = e.shape["file"].get<std::string>();
        ClumpFile clump;
        try {
          clump = read_clump_file(clump_file);
        } catch (const Error& err) {
          throw Error(entry_path, err.what());
        }
        if (clump.superball_s && std::abs(*clump.superball_s - r.s) > 1e-12 * r.s)
          throw Error(entry_path, fmt::format("{} states s = {}, not {}", clump_file, *clump.superball_s, r.key));
        if (!clump.superball_s) e.shape["s"] = r.s;
      } else if (r.s != 2.0) {
        throw Error(entry_path, fmt::format("a sphere is the superball s = 2, not s = {}", r.key));
      }
      r.fidelities.emplace(f.key(), std::move(e));
    }
    table.push_back(std::move(r));
  }
  return table;
}

// ---- building one case -------------------------------------------------------------------

struct CampaignContext {
  std::string file;      ///< the campaign file
  std::string base_dir;  ///< its folder
  json base_case = json::object();
  std::optional<CampaignOrigin> base_origin;
  json defaults = json::object();
  std::optional<std::vector<ShapeRow>> shapes;
};

/// Records where each value of `patch` lands in the merged case (RFC 7386 merge patch: objects
/// merge key by key, everything else replaces).
void record_patch(const json& patch, const json& target, const std::string& case_pointer,
                  const std::string& origin_pointer, const std::string& file, std::vector<CaseProvenance>& out) {
  for (auto it = patch.begin(); it != patch.end(); ++it) {
    json::json_pointer one;
    one /= it.key();
    const std::string token = one.to_string();  // escapes ~ and /
    const std::string cp = case_pointer + token, op = origin_pointer + token;
    const json* below = target.is_object() && target.contains(it.key()) ? &target[it.key()] : nullptr;
    if (it->is_object() && below && below->is_object())
      record_patch(*it, *below, cp, op, file, out);
    else
      out.push_back({cp, {file, op}, false});
  }
}

void apply_shape(const CampaignContext& ctx, CampaignCase& out, const CaseParameter& s_param,
                 const CaseParameter* fidelity_param) {
  const std::string& where = s_param.origin;
  if (!ctx.shapes) throw Error(where, "s is a parameter: give the shape table \"shapes\" ({\"<s>\": {\"<fidelity>\": file}})");
  const double s = s_param.value.get<double>();
  const ShapeRow* row = nullptr;
  for (const ShapeRow& r : *ctx.shapes)
    if (r.s == s) row = &r;
  if (!row) throw Error(where, fmt::format("no shape for s = {} in the shape table /shapes", shown(s_param.value)));
  const ShapeEntry* entry = nullptr;
  std::string fidelity;
  if (fidelity_param) {
    fidelity = fidelity_param->value.get<std::string>();
    auto it = row->fidelities.find(fidelity);
    if (it == row->fidelities.end())
      throw Error(fidelity_param->origin, fmt::format("no fidelity \"{}\" for s = {} in /shapes/{}", fidelity, row->key, row->key));
    entry = &it->second;
  } else {
    if (row->fidelities.size() != 1)
      throw Error(where, fmt::format("s = {} has {} fidelities in /shapes/{}: sweep or set \"fidelity\"", row->key,
                                     row->fidelities.size(), row->key));
    entry = &row->fidelities.begin()->second;
  }
  json& c = out.case_json;
  if (!c.contains("shapes") || !c["shapes"].is_array() || c["shapes"].size() != 1)
    throw Error(where, fmt::format("s is a parameter: the case (base and defaults) must have exactly one shape, it has {}",
                                   c.contains("shapes") && c["shapes"].is_array() ? c["shapes"].size() : 0));
  const std::string old_name = c["shapes"][0].is_object() ? c["shapes"][0].value("name", std::string()) : "";
  const std::string name = "s" + value_label(s_param.value) + (fidelity.empty() ? "" : "_" + fidelity);
  json shape = {{"name", name}};
  shape.update(entry->shape);
  c["shapes"] = json::array({shape});
  // The bodies refer to the shape by name; they follow the renamed shape.
  if (c.contains("bodies") && c["bodies"].is_array())
    for (json& b : c["bodies"])
      if (b.is_object() && b.value("shape", std::string()) == old_name) b["shape"] = name;
  if (c.contains("start") && c["start"].is_object() && c["start"].value("shape", std::string()) == old_name)
    c["start"]["shape"] = name;
  out.provenance.push_back({"/shapes/0", entry->origin, entry->exact});
  out.provenance.push_back({"/shapes/0/name", {ctx.file, where}, true});
}

CampaignCase build_case(const CampaignContext& ctx, std::vector<CaseParameter> params, std::string origin,
                        std::optional<std::string> given_id, const std::string& id_where) {
  std::sort(params.begin(), params.end(), [](const CaseParameter& a, const CaseParameter& b) {
    return parameter_less(a.name, b.name);
  });
  CampaignCase out;
  out.origin = std::move(origin);
  out.case_json = ctx.base_case;
  // Whatever no layer set (a key the case lacks) is the defaults' business.
  out.provenance.push_back({"", ctx.base_origin ? *ctx.base_origin : CampaignOrigin{ctx.file, "/defaults"}, false});
  record_patch(ctx.defaults, out.case_json, "", "/defaults", ctx.file, out.provenance);
  out.case_json.merge_patch(ctx.defaults);

  const CaseParameter* s_param = nullptr;
  const CaseParameter* fidelity_param = nullptr;
  for (const CaseParameter& p : params) {
    if (p.name == "s") s_param = &p;
    if (p.name == "fidelity") fidelity_param = &p;
  }
  if (fidelity_param && !s_param)
    throw Error(fidelity_param->origin, "fidelity selects a clump of the shape table by s: sweep or set s as well");
  if (s_param) apply_shape(ctx, out, *s_param, fidelity_param);
  for (const CaseParameter& p : params) {
    if (p.name == "s" || p.name == "fidelity") continue;
    const std::string target = parameter_target(p.name);
    json value = p.value;
    if (p.name.starts_with("/") && last_token(p.name) == "file" && value.is_string())
      value = absolute_file(ctx.base_dir, value.get<std::string>());
    try {
      out.case_json[json::json_pointer(target)] = value;
    } catch (const json::exception& e) {
      throw Error(p.origin, fmt::format("cannot set {} in the case: {}", target, e.what()));
    }
    out.provenance.push_back({target, {ctx.file, p.origin}, false});
  }

  if (given_id) {
    out.id = *given_id;
  } else {
    std::vector<std::string> parts;
    for (const CaseParameter& p : params) parts.push_back(id_prefix(p.name) + value_label(p.value));
    out.id = fmt::format("{}", fmt::join(parts, "_"));
    if (out.id.empty()) throw Error(id_where, "a case without parameters needs an \"id\"");
  }
  check_case_id(out.id, id_where);
  out.case_json["name"] = out.id;
  out.parameters = std::move(params);
  return out;
}

std::vector<CampaignCase> expand_sweep(const CampaignContext& ctx, const json& sweep, const std::string& path) {
  if (!sweep.is_object()) throw Error(path, "expected an object {\"<parameter>\": [values...]}, got " + shown(sweep));
  if (sweep.empty()) throw Error(path, "the sweep is empty: give at least one parameter and its values");
  struct Axis {
    std::string name;
    std::string path;
    const json* values;
  };
  std::vector<Axis> axes;
  std::vector<std::string> names;
  for (auto it = sweep.begin(); it != sweep.end(); ++it) {
    const std::string where = path + "/" + it.key();
    check_parameter_name(it.key(), where);
    if (!it->is_array()) throw Error(where, "expected an array of values, got " + shown(*it));
    if (it->empty()) throw Error(where, "an empty list of values expands to no cases");
    for (std::size_t k = 0; k < it->size(); ++k)
      check_parameter_value(it.key(), (*it)[k], where + "/" + std::to_string(k), true);
    axes.push_back({it.key(), where, &*it});
    names.push_back(it.key());
  }
  check_no_overlap(names, path);
  std::sort(axes.begin(), axes.end(), [](const Axis& a, const Axis& b) { return parameter_less(a.name, b.name); });
  std::size_t total = 1;
  for (const Axis& a : axes) {
    total *= a.values->size();
    if (total > 100000) throw Error(path, "the sweep expands to more than 100000 cases");
  }
  // Cartesian product, the first axis (canonical order) slowest: nested loops in that order.
  std::vector<CampaignCase> out;
  std::vector<std::size_t> index(axes.size(), 0);
  for (std::size_t n = 0; n < total; ++n) {
    std::vector<CaseParameter> params;
    for (std::size_t a = 0; a < axes.size(); ++a)
      params.push_back({axes[a].name, (*axes[a].values)[index[a]], axes[a].path + "/" + std::to_string(index[a])});
    out.push_back(build_case(ctx, params, path, std::nullopt, path));
    for (std::size_t a = axes.size(); a-- > 0;) {
      if (++index[a] < axes[a].values->size()) break;
      index[a] = 0;
    }
  }
  return out;
}

CampaignCase explicit_case(const CampaignContext& ctx, const json& raw, const std::string& path) {
  const JsonReader r(raw, path);
  std::optional<std::string> id;
  std::vector<CaseParameter> params;
  std::vector<std::string> names;
  for (auto it = raw.begin(); it != raw.end(); ++it) {
    const std::string where = r.child_path(it.key());
    if (it.key() == "id") {
      id = r.string("id");
      continue;
    }
    check_parameter_name(it.key(), where);
    check_parameter_value(it.key(), *it, where, false);
    params.push_back({it.key(), *it, where});
    names.push_back(it.key());
  }
  check_no_overlap(names, r.path());
  return build_case(ctx, params, r.path(), id, id ? r.child_path("id") : r.path());
}

std::string describe_origin(const CampaignCase& c) {
  if (c.parameters.empty() || !c.origin.starts_with("/sweep")) return c.origin;
  std::vector<std::string> where;
  for (const CaseParameter& p : c.parameters) where.push_back(p.origin);
  return fmt::format("{}", fmt::join(where, " "));
}

/// Checks each expanded case with the case reader itself, so that every case key is validated
/// by the one validator there is, and maps its error back into the campaign.
void check_cases(const Campaign& campaign, const std::string& base_dir) {
  for (const CampaignCase& c : campaign.cases) {
    try {
      (void)read_case(c.case_json, base_dir);
    } catch (const Error& e) {
      std::string message = e.what();
      if (!e.where().empty() && message.starts_with(e.where() + ": ")) message = message.substr(e.where().size() + 2);
      if (!e.where().starts_with("/")) throw Error(campaign.file, fmt::format("case {}: {}", c.id, e.what()));
      const CampaignOrigin o = origin_of(c, e.where());
      throw Error(o.file + ": " + (o.pointer.empty() ? "/" : o.pointer),
                  fmt::format("case {}, case key {}: {}", c.id, e.where(), message));
    }
  }
}

}  // namespace

std::string value_label(const json& value) {
  if (value.is_string()) return value.get<std::string>();
  if (value.is_boolean()) return value.get<bool>() ? "true" : "false";
  if (value.is_number_unsigned()) return fmt::format("{}", value.get<std::uint64_t>());
  if (value.is_number_integer()) return fmt::format("{}", value.get<std::int64_t>());
  if (value.is_number_float()) return fmt::format("{}", value.get<double>());  // shortest round-trip form
  return value.dump();
}

void check_case_id(const std::string& id, const std::string& where) {
  if (id.empty()) throw Error(where, "an id or label may not be empty");
  if (id.size() > 120) throw Error(where, fmt::format("\"{}...\" is longer than 120 characters", id.substr(0, 40)));
  if (id.find("..") != std::string::npos)
    throw Error(where, fmt::format("\"{}\" contains '..': a case id may never name a folder outside its campaign", id));
  if (id.find('/') != std::string::npos)
    throw Error(where, fmt::format("\"{}\" contains '/': a case id names one folder under results/<campaign>/", id));
  if (id.front() == '.' || id.front() == '-')
    throw Error(where, fmt::format("\"{}\" starts with '{}' (a hidden file or an option)", id, id.front()));
  for (const char ch : id) {
    const bool ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') || ch == '.' ||
                    ch == '_' || ch == '+' || ch == '-';
    if (!ok) {
      const unsigned code = static_cast<unsigned char>(ch);
      throw Error(where, fmt::format("\"{}\" contains the character {}: ids are made of letters, digits and . _ + - only "
                                     "(no spaces or shell characters)",
                                     id, code >= 32 && code < 127 ? fmt::format("'{}'", ch) : fmt::format("0x{:02x}", code)));
    }
  }
}

CampaignOrigin origin_of(const CampaignCase& c, const std::string& case_pointer) {
  const CaseProvenance* best = nullptr;
  for (const CaseProvenance& p : c.provenance)
    if (is_prefix(p.case_pointer, case_pointer) && (!best || p.case_pointer.size() >= best->case_pointer.size())) best = &p;
  if (!best) return {"", "/defaults" + case_pointer};
  return {best->origin.file,
          best->origin.pointer + (best->exact ? std::string() : case_pointer.substr(best->case_pointer.size()))};
}

std::string tier_name(CampaignTier tier) {
  switch (tier) {
    case CampaignTier::demo: return "demo";
    case CampaignTier::reduced: return "reduced";
    case CampaignTier::paper: return "paper";
  }
  return "demo";
}

Campaign parse_campaign(const json& doc, const std::string& file, const std::string& base_dir) {
  Campaign campaign;
  campaign.file = file;
  CampaignContext ctx;
  ctx.file = file;
  ctx.base_dir = base_dir;
  try {
    const JsonReader r(doc, "");
    campaign.name = r.string("name");
    check_case_id(campaign.name, "/name");
    campaign.description = r.string_or("description", "");
    const std::string tier = r.string("tier");
    if (tier != "demo" && tier != "reduced" && tier != "paper")
      throw Error("/tier", fmt::format("\"{}\" is not one of demo, reduced, paper", tier));
    campaign.tier = tier == "demo" ? CampaignTier::demo : tier == "reduced" ? CampaignTier::reduced : CampaignTier::paper;
    if (r.has("base")) {
      const std::string base_file = absolute_file(base_dir, r.string("base"));
      try {
        ctx.base_case = read_json_file(base_file);
      } catch (const Error& e) {
        throw Error("/base", e.what());
      }
      if (!ctx.base_case.is_object()) throw Error("/base", base_file + " is not a JSON object (a case)");
      resolve_case_files(ctx.base_case, fs::path(base_file).parent_path().string());
      ctx.base_origin = CampaignOrigin{base_file, ""};
    }
    if (r.has("defaults")) {
      ctx.defaults = r.raw("defaults");
      if (!ctx.defaults.is_object()) throw Error("/defaults", "expected an object of case keys, got " + shown(ctx.defaults));
      if (ctx.defaults.empty() && !ctx.base_origin) throw Error("/defaults", "empty, and there is no base case");
      resolve_case_files(ctx.defaults, base_dir);
    }
    if (!r.has("defaults") && !r.has("base")) throw Error("/defaults", "missing: give the case keys (or a \"base\" case file)");
    if (r.has("shapes")) ctx.shapes = read_shape_table(r, file, base_dir);
    if (!r.has("sweep") && !r.has("cases")) throw Error("/sweep", "missing: give a sweep, explicit cases, or both");
    if (r.has("sweep")) {
      const json& sweep = r.raw("sweep");
      if (sweep.is_array()) {
        if (sweep.empty()) throw Error("/sweep", "the list of sweeps is empty");
        for (std::size_t k = 0; k < sweep.size(); ++k)
          for (CampaignCase& c : expand_sweep(ctx, sweep[k], "/sweep/" + std::to_string(k))) campaign.cases.push_back(std::move(c));
      } else {
        campaign.cases = expand_sweep(ctx, sweep, "/sweep");
      }
    }
    if (r.has("cases")) {
      const json& cases = r.raw("cases");
      if (!cases.is_array() || cases.empty()) throw Error("/cases", "expected a non-empty array of objects, got " + shown(cases));
      for (std::size_t k = 0; k < cases.size(); ++k)
        campaign.cases.push_back(explicit_case(ctx, cases[k], "/cases/" + std::to_string(k)));
    }
    r.finish();
    if (ctx.shapes) {
      bool used = false;
      for (const CampaignCase& c : campaign.cases)
        for (const CaseParameter& p : c.parameters) used = used || p.name == "s";
      if (!used) throw Error("/shapes", "a shape table is used through the parameter s, which no case sets");
    }
    std::map<std::string, const CampaignCase*> seen;
    for (const CampaignCase& c : campaign.cases) {
      auto [it, fresh] = seen.emplace(c.id, &c);
      if (!fresh)
        throw Error(c.origin, fmt::format("the case id \"{}\" is made twice: by {} and by {}", c.id,
                                          describe_origin(*it->second), describe_origin(c)));
    }
  } catch (const Error& e) {
    if (e.where().starts_with("/")) {
      std::string message = e.what();
      message = message.substr(std::min(message.size(), e.where().size() + 2));
      throw Error(file + ": " + e.where(), message);
    }
    throw;
  }
  check_cases(campaign, base_dir);
  return campaign;
}

Campaign read_campaign(const std::string& file) {
  const json doc = read_json_file(file);
  const std::string dir = fs::path(file).parent_path().string();
  return parse_campaign(doc, file, dir.empty() ? "." : dir);
}

json campaign_index(const Campaign& campaign) {
  json cases = json::array();
  for (const CampaignCase& c : campaign.cases) {
    json parameters = json::object();
    for (const CaseParameter& p : c.parameters) parameters[p.name] = p.value;
    cases.push_back({{"id", c.id}, {"parameters", parameters}});
  }
  return {{"format", "superdem-campaign-index"},
          {"campaign", campaign.name},
          {"tier", tier_name(campaign.tier)},
          {"description", campaign.description},
          {"file", fs::absolute(campaign.file).lexically_normal().string()},
          {"code_version", code_version()},
          {"cases", cases}};
}

}  // namespace superdem
