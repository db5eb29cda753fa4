#include "bench/pipeline/config_reader.h"

#include <fstream>
#include <sstream>

#include "bench/report/json_text.h"
#include "core/common/check.h"
#include "core/common/input_file.h"

namespace nicobench::pipeline {

ConfigNode::ConfigNode(const nlohmann::json& value, std::string source, std::string path)
    : value_(&value),
      source_(std::make_shared<const std::string>(std::move(source))),
      path_(std::move(path)) {
  NB_THROW_UNLESS(value.is_object(), *source_ << ": " << (path_.empty() ? "top level" : path_)
                                              << ": expected a JSON object, got "
                                              << value.type_name());
}

ConfigNode ConfigNode::Parse(const std::string& text, std::string source) {
  auto document = std::make_shared<nlohmann::json>(report::ParseJsonText(text, source));
  ConfigNode node(*document, std::move(source), "");
  node.owner_ = document;
  return node;
}

ConfigNode ConfigNode::Load(const std::filesystem::path& path) {
  return Parse(ReadInputFile(path, "a JSON config file"), path.string());
}

std::string ConfigNode::KeyPath(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

bool ConfigNode::Has(const std::string& key) const { return value_->contains(key); }

const nlohmann::json* ConfigNode::Find(const std::string& key) {
  used_.insert(key);
  auto it = value_->find(key);
  return it == value_->end() ? nullptr : &*it;
}

long long ConfigNode::Int(const std::string& key, long long fallback, long long min,
                          long long max) {
  const nlohmann::json* v = Find(key);
  if (v == nullptr) return fallback;
  NB_THROW_UNLESS(v->is_number_integer(),
                  source() << ": " << KeyPath(key) << ": expected an integer, got " << v->dump());
  const long long x = v->get<long long>();
  NB_THROW_UNLESS(x >= min && x <= max, source()
                                            << ": " << KeyPath(key) << ": expected an integer in ["
                                            << min << ", " << max << "], got " << x);
  return x;
}

double ConfigNode::Double(const std::string& key, double fallback, double min, double max) {
  const nlohmann::json* v = Find(key);
  if (v == nullptr) return fallback;
  NB_THROW_UNLESS(v->is_number(),
                  source() << ": " << KeyPath(key) << ": expected a number, got " << v->dump());
  const double x = v->get<double>();
  NB_THROW_UNLESS(x >= min && x <= max, source()
                                            << ": " << KeyPath(key) << ": expected a number in ["
                                            << min << ", " << max << "], got " << x);
  return x;
}

double ConfigNode::PositiveDouble(const std::string& key, double fallback, double min_exclusive,
                                  double max) {
  const nlohmann::json* v = Find(key);
  if (v == nullptr) return fallback;
  NB_THROW_UNLESS(v->is_number(),
                  source() << ": " << KeyPath(key) << ": expected a number, got " << v->dump());
  const double x = v->get<double>();
  NB_THROW_UNLESS(x > min_exclusive && x <= max,
                  source() << ": " << KeyPath(key) << ": expected a number in (" << min_exclusive
                           << ", " << max << "], got " << x);
  return x;
}

bool ConfigNode::Bool(const std::string& key, bool fallback) {
  const nlohmann::json* v = Find(key);
  if (v == nullptr) return fallback;
  NB_THROW_UNLESS(v->is_boolean(), source() << ": " << KeyPath(key)
                                            << ": expected true or false, got " << v->dump());
  return v->get<bool>();
}

std::string ConfigNode::String(const std::string& key, const std::string& fallback) {
  const nlohmann::json* v = Find(key);
  if (v == nullptr) return fallback;
  NB_THROW_UNLESS(v->is_string(),
                  source() << ": " << KeyPath(key) << ": expected a string, got " << v->dump());
  return v->get<std::string>();
}

ConfigNode ConfigNode::Object(const std::string& key) {
  static const nlohmann::json kEmpty = nlohmann::json::object();
  const nlohmann::json* v = Find(key);
  ConfigNode child(v == nullptr ? kEmpty : *v, source(), KeyPath(key));
  child.owner_ = owner_;
  child.source_ = source_;
  return child;
}

const nlohmann::json& ConfigNode::Raw(const std::string& key) {
  const nlohmann::json* v = Find(key);
  NB_DEMAND(v != nullptr);
  return *v;
}

void ConfigNode::RejectUnknownKeys() const {
  for (auto it = value_->begin(); it != value_->end(); ++it) {
    NB_THROW_UNLESS(used_.count(it.key()) == 1,
                    source() << ": " << KeyPath(it.key()) << ": unknown key");
  }
}

}  // namespace nicobench::pipeline
