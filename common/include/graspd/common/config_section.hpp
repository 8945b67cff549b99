#pragma once
/// @file
/// What each component's configuration reads its YAML section with, and writes its part of the
/// start-up log line with (its `read` and `summarize`). Only the configuration's sources include
/// this (it brings yaml-cpp).

#include <functional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "graspd/common/config.hpp"

namespace graspd {

/// Adds `message` to `errors` unless `ok` (the validate() functions).
inline void require(std::vector<std::string>& errors, bool ok, const std::string& message) {
  if (!ok) errors.push_back(message);
}

/// Reads a section's keys over the defaults, rejecting keys it does not know (typos).
class ConfigSection {
 public:
  /// `key` names the section inside `root`; `full_name` is how errors name it ("inference.nms").
  ConfigSection(const YAML::Node& root, const std::string& key, const std::string& full_name = "")
      : section_(full_name.empty() ? key : full_name) {
    if (root && root[key] && !root[key].IsNull()) {  // a section with every key commented out is empty
      node_ = root[key];
      if (!node_.IsMap()) throw ConfigError("section '" + section_ + "' must be a map");
    }
  }
  template <class T>
  ConfigSection& get(const std::string& key, T& value) {
    known_.insert(key);
    if (node_ && node_[key]) {
      try {
        value = node_[key].as<T>();
      } catch (const YAML::Exception& e) {
        throw ConfigError(section_ + "." + key + ": " + e.msg);
      }
    }
    return *this;
  }
  ConfigSection& sub(const std::string& key, const std::function<void(ConfigSection&)>& fn) {
    known_.insert(key);
    ConfigSection inner(node_, key, section_ + "." + key);
    fn(inner);
    inner.finish();
    return *this;
  }
  void finish() const {
    if (!node_) return;
    for (const auto& kv : node_) {
      if (!kv.first.IsScalar()) throw ConfigError("section '" + section_ + "': a key must be a plain word, not a list or a map");
      const auto key = kv.first.as<std::string>();
      if (!known_.count(key)) throw ConfigError("unknown key '" + section_ + "." + key + "'");
    }
  }

 private:
  std::string section_;
  YAML::Node node_;
  std::set<std::string> known_;
};

/// One section of the start-up log line: "key: value" pairs separated by commas (flow-style YAML).
class ConfigSummary {
 public:
  template <class T>
  void emit(const char* key, const T& value) {
    out_ << (first_ ? "" : ", ") << key << ": " << value;
    first_ = false;
  }
  std::string str() const { return out_.str(); }

 private:
  std::ostringstream out_;
  bool first_ = true;
};

}  // namespace graspd
