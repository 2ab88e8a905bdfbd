#pragma once
/// Validated reading of JSON input. A JsonReader wraps one object and its JSON path; every
/// access checks presence, type and range and throws superdem::Error naming the path
/// (`/contact/mu`), the value seen and what was expected. finish() rejects unknown keys, so a
/// misspelt key is an error, not a silently ignored default.
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "io/error.hpp"

namespace superdem {

class JsonReader {
 public:
  JsonReader(const nlohmann::json& object, std::string path);

  const std::string& path() const { return path_; }
  bool has(const std::string& key) const;
  std::string child_path(const std::string& key) const { return path_ + "/" + key; }

  double number(const std::string& key, double lo, double hi) const;
  double number_or(const std::string& key, double fallback, double lo, double hi) const;
  std::int64_t integer(const std::string& key, std::int64_t lo, std::int64_t hi) const;
  std::int64_t integer_or(const std::string& key, std::int64_t fallback, std::int64_t lo, std::int64_t hi) const;
  bool boolean_or(const std::string& key, bool fallback) const;
  std::string string(const std::string& key) const;
  std::string string_or(const std::string& key, const std::string& fallback) const;
  /// A string that must be one of `choices`.
  std::string choice_or(const std::string& key, const std::string& fallback,
                        const std::vector<std::string>& choices) const;
  std::vector<double> numbers(const std::string& key, std::size_t count, double lo, double hi) const;
  JsonReader object(const std::string& key) const;
  std::vector<JsonReader> objects(const std::string& key) const;  ///< a non-empty array of objects
  const nlohmann::json& raw(const std::string& key) const;

  /// Throws if the object has a key that was never asked for.
  void finish() const;

 private:
  const nlohmann::json& get(const std::string& key) const;
  const nlohmann::json& object_;
  std::string path_;
  mutable std::set<std::string> seen_;
};

/// Parses a JSON file; a missing file or a syntax error is an Error naming the file.
nlohmann::json read_json_file(const std::string& file);

}  // namespace superdem
