#include "bench/report/json_path.h"

#include <cctype>
#include <charconv>
#include <nlohmann/json.hpp>
#include <vector>

#include "core/common/check.h"

namespace nicobench::report {
namespace {

struct Selector {
  bool is_index = false;
  std::size_t index = 0;
  std::vector<std::pair<std::string, std::string>> fields;  // key = value
};

struct Step {
  std::string key;  // empty for a bare selector on the previous value
  std::vector<Selector> selectors;
};

bool IsKeyChar(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == ' ';
}

std::vector<Step> ParseDotted(std::string_view path) {
  NB_THROW_UNLESS(!path.empty(), "path: expected a metric path, got an empty string");
  std::vector<Step> steps;
  std::size_t i = 0;
  auto fail_at = [&](const std::string& what) {
    NB_THROW_UNLESS(false, "path '" << path << "': " << what << " at character " << i + 1);
  };
  while (true) {
    Step step;
    while (i < path.size() && IsKeyChar(path[i])) step.key += path[i++];
    if (step.key.empty()) fail_at("expected a key");
    while (i < path.size() && path[i] == '[') {
      ++i;
      const std::size_t close = path.find(']', i);
      if (close == std::string_view::npos) fail_at("expected ']'");
      const std::string_view body = path.substr(i, close - i);
      Selector selector;
      if (!body.empty() && std::isdigit(static_cast<unsigned char>(body[0]))) {
        const auto [end, error] =
            std::from_chars(body.data(), body.data() + body.size(), selector.index);
        if (error != std::errc() || end != body.data() + body.size())
          fail_at("expected an array index");
        selector.is_index = true;
      } else {
        std::size_t start = 0;
        while (start <= body.size()) {
          std::size_t comma = body.find(',', start);
          if (comma == std::string_view::npos) comma = body.size();
          const std::string_view item = body.substr(start, comma - start);
          const std::size_t eq = item.find('=');
          if (eq == std::string_view::npos || eq == 0) fail_at("expected key=value in a selector");
          selector.fields.emplace_back(std::string(item.substr(0, eq)),
                                       std::string(item.substr(eq + 1)));
          start = comma + 1;
        }
      }
      step.selectors.push_back(std::move(selector));
      i = close + 1;
    }
    steps.push_back(std::move(step));
    if (i == path.size()) break;
    if (path[i] != '.') fail_at("expected '.' or '['");
    ++i;
  }
  return steps;
}

bool FieldMatches(const nlohmann::json& value, const std::string& wanted) {
  if (value.is_string()) return value.get<std::string>() == wanted;
  if (value.is_number()) {
    double parsed = 0.0;
    const auto [end, error] = std::from_chars(wanted.data(), wanted.data() + wanted.size(), parsed);
    return error == std::errc() && end == wanted.data() + wanted.size() &&
           parsed == value.get<double>();
  }
  if (value.is_boolean()) return (value.get<bool>() ? "true" : "false") == wanted;
  return false;
}

}  // namespace

void ValidateJsonPath(std::string_view path) {
  if (!path.empty() && path[0] == '/') {
    try {
      nlohmann::json::json_pointer pointer{std::string(path)};
    } catch (const nlohmann::json::exception& e) {
      NB_THROW_UNLESS(false, "path '" << path << "': not a valid JSON pointer: " << e.what());
    }
    return;
  }
  ParseDotted(path);
}

const nlohmann::json* FindJsonPath(const nlohmann::json& root, std::string_view path) {
  if (!path.empty() && path[0] == '/') {
    ValidateJsonPath(path);
    const nlohmann::json::json_pointer pointer{std::string(path)};
    return root.contains(pointer) ? &root.at(pointer) : nullptr;
  }
  const nlohmann::json* node = &root;
  for (const Step& step : ParseDotted(path)) {
    if (!node->is_object()) return nullptr;
    const auto it = node->find(step.key);
    if (it == node->end()) return nullptr;
    node = &*it;
    for (const Selector& selector : step.selectors) {
      if (!node->is_array()) return nullptr;
      if (selector.is_index) {
        if (selector.index >= node->size()) return nullptr;
        node = &(*node)[selector.index];
        continue;
      }
      const nlohmann::json* match = nullptr;
      for (const nlohmann::json& element : *node) {
        bool all = element.is_object();
        for (const auto& [key, wanted] : selector.fields) {
          if (!all) break;
          const auto field = element.find(key);
          all = field != element.end() && FieldMatches(*field, wanted);
        }
        if (!all) continue;
        NB_THROW_UNLESS(match == nullptr, "path '" << path << "': the selector on '" << step.key
                                                   << "' matches more than one element");
        match = &element;
      }
      if (match == nullptr) return nullptr;
      node = match;
    }
  }
  return node;
}

std::string JsonPathLeafName(std::string_view path) {
  if (!path.empty() && path[0] == '/') {
    const std::size_t slash = path.rfind('/');
    return std::string(path.substr(slash + 1));
  }
  const std::vector<Step> steps = ParseDotted(path);
  return steps.back().key;
}

}  // namespace nicobench::report
