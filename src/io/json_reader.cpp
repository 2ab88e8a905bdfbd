#include "io/json_reader.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>

namespace superdem {

namespace {
std::string shown(const nlohmann::json& value) {
  std::string text = value.dump();
  if (text.size() > 40) text = text.substr(0, 37) + "...";
  return text;
}
}  // namespace

JsonReader::JsonReader(const nlohmann::json& object, std::string path) : object_(object), path_(std::move(path)) {
  if (!object_.is_object()) throw Error(path_.empty() ? "/" : path_, "expected an object, got " + shown(object_));
}

bool JsonReader::has(const std::string& key) const {
  seen_.insert(key);
  return object_.contains(key);
}

const nlohmann::json& JsonReader::get(const std::string& key) const {
  seen_.insert(key);
  auto it = object_.find(key);
  if (it == object_.end()) throw Error(child_path(key), "missing (required)");
  return *it;
}

const nlohmann::json& JsonReader::raw(const std::string& key) const { return get(key); }

double JsonReader::number(const std::string& key, double lo, double hi) const {
  const nlohmann::json& v = get(key);
  if (!v.is_number()) throw Error(child_path(key), "expected a number, got " + shown(v));
  const double x = v.get<double>();
  if (!std::isfinite(x) || x < lo || x > hi)
    throw Error(child_path(key), fmt::format("{} is out of range [{}, {}]", shown(v), lo, hi));
  return x;
}

double JsonReader::number_or(const std::string& key, double fallback, double lo, double hi) const {
  return has(key) ? number(key, lo, hi) : fallback;
}

std::int64_t JsonReader::integer(const std::string& key, std::int64_t lo, std::int64_t hi) const {
  const nlohmann::json& v = get(key);
  if (!v.is_number_integer()) throw Error(child_path(key), "expected an integer, got " + shown(v));
  const std::int64_t x = v.get<std::int64_t>();
  if (x < lo || x > hi) throw Error(child_path(key), fmt::format("{} is out of range [{}, {}]", x, lo, hi));
  return x;
}

std::int64_t JsonReader::integer_or(const std::string& key, std::int64_t fallback, std::int64_t lo,
                                    std::int64_t hi) const {
  return has(key) ? integer(key, lo, hi) : fallback;
}

bool JsonReader::boolean_or(const std::string& key, bool fallback) const {
  if (!has(key)) return fallback;
  const nlohmann::json& v = get(key);
  if (!v.is_boolean()) throw Error(child_path(key), "expected true or false, got " + shown(v));
  return v.get<bool>();
}

std::string JsonReader::string(const std::string& key) const {
  const nlohmann::json& v = get(key);
  if (!v.is_string()) throw Error(child_path(key), "expected a string, got " + shown(v));
  return v.get<std::string>();
}

std::string JsonReader::string_or(const std::string& key, const std::string& fallback) const {
  return has(key) ? string(key) : fallback;
}

std::string JsonReader::choice_or(const std::string& key, const std::string& fallback,
                                  const std::vector<std::string>& choices) const {
  const std::string value = string_or(key, fallback);
  for (const std::string& c : choices)
    if (c == value) return value;
  throw Error(child_path(key), fmt::format("\"{}\" is not one of {}", value, fmt::join(choices, ", ")));
}

std::vector<double> JsonReader::numbers(const std::string& key, std::size_t count, double lo, double hi) const {
  const nlohmann::json& v = get(key);
  if (!v.is_array() || v.size() != count)
    throw Error(child_path(key), fmt::format("expected an array of {} numbers, got {}", count, shown(v)));
  std::vector<double> out;
  for (std::size_t k = 0; k < count; ++k) {
    const std::string where = child_path(key) + "/" + std::to_string(k);
    if (!v[k].is_number()) throw Error(where, "expected a number, got " + shown(v[k]));
    const double x = v[k].get<double>();
    if (!std::isfinite(x) || x < lo || x > hi) throw Error(where, fmt::format("{} is out of range [{}, {}]", x, lo, hi));
    out.push_back(x);
  }
  return out;
}

JsonReader JsonReader::object(const std::string& key) const { return JsonReader(get(key), child_path(key)); }

std::vector<JsonReader> JsonReader::objects(const std::string& key) const {
  const nlohmann::json& v = get(key);
  if (!v.is_array() || v.empty()) throw Error(child_path(key), "expected a non-empty array of objects, got " + shown(v));
  std::vector<JsonReader> out;
  for (std::size_t k = 0; k < v.size(); ++k) out.emplace_back(v[k], child_path(key) + "/" + std::to_string(k));
  return out;
}

void JsonReader::finish() const {
  for (auto it = object_.begin(); it != object_.end(); ++it) {
    if (!seen_.count(it.key())) throw Error(child_path(it.key()), "unknown key");
  }
}

nlohmann::json read_json_file(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw Error(file, "cannot open the file");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw Error(file, std::string("not valid JSON: ") + e.what());
  }
}

}  // namespace superdem
