#include "graspd/config/config.hpp"

#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "cyclonedds_xml.hpp"  // generated: kBuiltinCycloneXml
#include "graspd/common/config_section.hpp"

namespace graspd {

std::vector<std::string> Config::validate() const {
  std::vector<std::string> all;
  for (auto part : {gripper.validate(), perception.validate(), inference.validate(),
                    planner.validate(), service.validate(), ros2.validate()}) {
    all.insert(all.end(), part.begin(), part.end());
  }
  return all;
}

std::string Config::dds_xml() const {
  if (dds.config_file.empty()) {
    // CYCLONEDDS_URI, when set, is Cyclone's own way to configure a process: let it through.
    const char* uri = std::getenv("CYCLONEDDS_URI");
    return uri && *uri ? std::string() : std::string(kBuiltinCycloneXml);
  }
  std::ifstream in(dds.config_file);
  if (!in) throw ConfigError("dds.config_file: cannot read '" + dds.config_file + "'");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string Config::summary() const {
  const auto section = [](const auto& part, auto... more) {
    ConfigSummary s;
    part.summarize(s, more...);
    return "{" + s.str() + "}";
  };
  return "{dds: {config_file: '" + dds.config_file + "'}, gripper: " + section(gripper) +
         ", perception: " + section(perception) + ", inference: " + section(inference) +
         ", planner: " + section(planner, perception.map == "kept") + ", service: " + section(service) +
         ", ros2: " + section(ros2) + "}";
}

Config load_config(const std::string& path) {
  Config c;
  if (!path.empty()) {
    YAML::Node root;
    try {
      root = YAML::LoadFile(path);
    } catch (const YAML::Exception& e) {
      throw ConfigError("cannot read config '" + path + "': " + e.msg);
    }
    if (root && !root.IsNull() && !root.IsMap()) throw ConfigError("config '" + path + "' must be a YAML map");
    const std::set<std::string> sections{"dds", "gripper", "perception", "inference", "planner", "service", "ros2"};
    for (const auto& kv : root) {
      // A key that is a list or a map ("[a]: 1") has no name: as<std::string>() would throw past
      // every handler (the fuzzer found it).
      if (!kv.first.IsScalar()) {
        throw ConfigError("config '" + path + "': a section name must be a plain word, not a list or a map");
      }
      if (!sections.count(kv.first.as<std::string>())) {
        throw ConfigError("config '" + path + "': unknown section '" + kv.first.as<std::string>() + "'");
      }
    }
    try {
      const auto read = [&root](const char* key, auto& part) {
        ConfigSection section(root, key);
        part.read(section);
        section.finish();
      };
      ConfigSection(root, "dds").get("config_file", c.dds.config_file).finish();
      read("gripper", c.gripper);
      read("perception", c.perception);
      read("inference", c.inference);
      read("planner", c.planner);
      read("service", c.service);
      read("ros2", c.ros2);
    } catch (const ConfigError& e) {
      throw ConfigError("config '" + path + "': " + e.what());
    }
  }
  const auto errors = c.validate();
  if (!errors.empty()) {
    std::string msg = "invalid configuration" + (path.empty() ? std::string() : " '" + path + "'") + ":";
    for (const auto& e : errors) msg += "\n  - " + e;
    throw ConfigError(msg);
  }
  return c;
}

}  // namespace graspd
