// The graspd_msgs ROS 2 interface package (ros2/graspd_msgs/msg/*.msg) and the wire types graspd
// writes (idl/ros2.idl) must agree field for field, or a ROS 2 node reads garbage.
#include <fstream>
#include <regex>
#include <sstream>

#include <gtest/gtest.h>

namespace {

struct Field {
  std::string type, name;
  bool operator==(const Field& o) const { return type == o.type && name == o.name; }
};
std::ostream& operator<<(std::ostream& os, const Field& f) { return os << f.type << " " << f.name; }

std::string read(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << "cannot read " << path;
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// A .msg type in IDL spelling, as rosidl maps it.
std::string idl_type(const std::string& msg_type, const std::string& package) {
  static const std::map<std::string, std::string> primitives{
      {"bool", "boolean"},   {"byte", "octet"},     {"char", "uint8"},    {"float32", "float"},
      {"float64", "double"}, {"int8", "int8"},      {"uint8", "uint8"},   {"int16", "int16"},
      {"uint16", "uint16"},  {"int32", "int32"},    {"uint32", "uint32"}, {"int64", "int64"},
      {"uint64", "uint64"},  {"string", "string"}};
  if (auto it = primitives.find(msg_type); it != primitives.end()) return it->second;
  const auto slash = msg_type.find('/');
  const std::string pkg = slash == std::string::npos ? package : msg_type.substr(0, slash);
  const std::string name = slash == std::string::npos ? msg_type : msg_type.substr(slash + 1);
  return pkg + "::msg::dds_::" + name + "_";
}

/// Fields and constants of a .msg file, in IDL spelling; arrays as sequence<T> / name[N].
void parse_msg(const std::string& text, const std::string& package, std::vector<Field>& fields,
               std::vector<Field>& constants) {
  std::istringstream lines(text);
  const std::regex constant(R"(^\s*(\S+)\s+([A-Z][A-Z0-9_]*)\s*=\s*(\S+)\s*$)");
  const std::regex field(R"(^\s*([A-Za-z0-9_/]+)(\[(\d*)\])?\s+([a-z][a-z0-9_]*)\s*$)");
  std::string line;
  while (std::getline(lines, line)) {
    line = line.substr(0, line.find('#'));
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    std::smatch m;
    if (std::regex_match(line, m, constant)) {
      constants.push_back({idl_type(m[1], package), m[2].str() + "=" + m[3].str()});
    } else if (std::regex_match(line, m, field)) {
      const std::string type = idl_type(m[1], package);
      if (!m[2].matched) {
        fields.push_back({type, m[4]});
      } else if (m[3].length() == 0) {
        fields.push_back({"sequence<" + type + ">", m[4]});
      } else {
        fields.push_back({type, m[4].str() + "[" + m[3].str() + "]"});
      }
    } else {
      ADD_FAILURE() << "cannot read .msg line: " << line;
    }
  }
}

/// The body of `keyword name { ... };` in the IDL text (no nested braces inside).
std::string idl_block(const std::string& idl, const std::string& head) {
  const auto start = idl.find(head);
  if (start == std::string::npos) return "";
  const auto open = idl.find('{', start), close = idl.find('}', start);
  return idl.substr(open + 1, close - open - 1);
}

std::vector<Field> idl_members(const std::string& block) {
  std::vector<Field> out;
  const std::regex member(R"(^\s*(.+?)\s+([A-Za-z0-9_]+(\[\d+\])?)\s*;)");
  std::istringstream lines(block);
  std::string line;
  while (std::getline(lines, line)) {
    line = line.substr(0, line.find("//"));
    std::smatch m;
    if (std::regex_search(line, m, member)) out.push_back({m[1], m[2]});
  }
  return out;
}

std::vector<Field> idl_constants(const std::string& block) {
  std::vector<Field> out;
  const std::regex constant(R"(const\s+(\S+)\s+([A-Z0-9_]+)\s*=\s*([^;\s]+)\s*;)");
  for (std::sregex_iterator it(block.begin(), block.end(), constant), end; it != end; ++it) {
    out.push_back({(*it)[1], (*it)[2].str() + "=" + (*it)[3].str()});
  }
  return out;
}

class Ros2Messages : public ::testing::TestWithParam<std::string> {};

TEST_P(Ros2Messages, MsgFileMatchesTheIdlFieldForField) {
  const std::string name = GetParam();
  const std::string idl = read(std::string(GRASPD_SOURCE_DIR) + "/idl/ros2.idl");
  std::vector<Field> msg_fields, msg_constants;
  parse_msg(read(std::string(GRASPD_SOURCE_DIR) + "/ros2/graspd_msgs/msg/" + name + ".msg"), "graspd_msgs",
            msg_fields, msg_constants);
  const auto graspd_msgs = idl.substr(idl.find("module graspd_msgs"));
  const auto idl_fields = idl_members(idl_block(graspd_msgs, "@final struct " + name + "_ {"));
  ASSERT_FALSE(msg_fields.empty());
  EXPECT_EQ(msg_fields, idl_fields);
  EXPECT_EQ(msg_constants, idl_constants(idl_block(graspd_msgs, "module " + name + "_Constants {")));
}

INSTANTIATE_TEST_SUITE_P(GraspdMsgs, Ros2Messages, ::testing::Values("Grasp", "GraspArray"));

}  // namespace
