// Strict reading of JSON configuration files: every key is checked for type and range,
// unknown keys are errors, and every error names the file and the dotted key path:
//   "small.json: som.arm.rows: expected an integer >= 1, got -3"
#pragma once

#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

namespace nicobench::pipeline {

class ConfigNode {
 public:
  // @param source  the file name used in error messages.
  ConfigNode(const nlohmann::json& value, std::string source, std::string path);
  // Parses `path`. @throws InputError if unreadable or not valid JSON (with line/column).
  static ConfigNode Load(const std::filesystem::path& path);
  static ConfigNode Parse(const std::string& text, std::string source);

  bool Has(const std::string& key) const;
  // Each getter returns `fallback` when the key is absent. @throws InputError on a wrong
  // type or a value outside [min, max].
  long long Int(const std::string& key, long long fallback, long long min, long long max);
  double Double(const std::string& key, double fallback, double min, double max);
  // Like Double, but the lower bound is exclusive: value > min_exclusive.
  double PositiveDouble(const std::string& key, double fallback, double min_exclusive, double max);
  bool Bool(const std::string& key, bool fallback);
  std::string String(const std::string& key, const std::string& fallback);
  // A nested object (an empty one when absent). @throws InputError if not an object.
  // The caller calls RejectUnknownKeys() on it after reading its keys.
  ConfigNode Object(const std::string& key);
  // The raw value of a key (for arrays), marked as used. @pre Has(key).
  const nlohmann::json& Raw(const std::string& key);

  // @throws InputError naming the first key that no getter asked for.
  void RejectUnknownKeys() const;

  const std::string& source() const { return *source_; }
  // "som.arm.rows" for `key` = "rows" in this node.
  std::string KeyPath(const std::string& key) const;

 private:
  const nlohmann::json* Find(const std::string& key);

  std::shared_ptr<const nlohmann::json> owner_;  // keeps a parsed document alive
  const nlohmann::json* value_;
  std::shared_ptr<const std::string> source_;
  std::string path_;
  std::set<std::string> used_;
};

}  // namespace nicobench::pipeline
