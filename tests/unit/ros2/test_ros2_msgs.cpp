// The graspd_msgs ROS 2 interface package (ros2/graspd_msgs/msg/*.msg) and the wire types graspd
// writes (idl/ros2.idl) must agree field for field, or a ROS 2 node reads garbage.
#include <fstream>
#include <map>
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

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t"), e = s.find_last_not_of(" \t");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

std::vector<std::string> words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

/// Fields and constants of a .msg file, in IDL spelling; arrays as sequence<T> / name[N].
/// (Plain string handling: std::regex trips GCC 12's -Wmaybe-uninitialized under ASan.)
void parse_msg(const std::string& text, const std::string& package, std::vector<Field>& fields,
               std::vector<Field>& constants) {
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    line = trim(line.substr(0, line.find('#')));
    if (line.empty()) continue;
    const auto space = line.find_first_of(" \t");
    ASSERT_NE(space, std::string::npos) << "cannot read .msg line: " << line;
    std::string type = line.substr(0, space);
    const std::string rest = trim(line.substr(space));
    if (const auto eq = rest.find('='); eq != std::string::npos) {
      constants.push_back({idl_type(type, package), trim(rest.substr(0, eq)) + "=" + trim(rest.substr(eq + 1))});
      continue;
    }
    const auto bracket = type.find('[');
    if (bracket == std::string::npos) {
      fields.push_back({idl_type(type, package), rest});
      continue;
    }
    const std::string bound = type.substr(bracket + 1, type.size() - bracket - 2);
    type = idl_type(type.substr(0, bracket), package);
    if (bound.empty()) {
      fields.push_back({"sequence<" + type + ">", rest});
    } else {
      fields.push_back({type, rest + "[" + bound + "]"});
    }
  }
}

/// The body of `head { ... };` in the IDL text (no nested braces inside).
std::string idl_block(const std::string& idl, const std::string& head) {
  const auto start = idl.find(head);
  if (start == std::string::npos) return "";
  const auto open = idl.find('{', start), close = idl.find('}', start);
  return idl.substr(open + 1, close - open - 1);
}

/// The statements of an IDL block, comments removed, split into words.
std::vector<std::vector<std::string>> idl_statements(const std::string& block) {
  std::vector<std::vector<std::string>> out;
  std::istringstream lines(block);
  std::string line;
  while (std::getline(lines, line)) {
    line = trim(line.substr(0, line.find("//")));
    if (line.empty() || line.back() != ';') continue;
    out.push_back(words(line.substr(0, line.size() - 1)));
  }
  return out;
}

std::vector<Field> idl_members(const std::string& block) {
  std::vector<Field> out;
  for (const auto& w : idl_statements(block)) {
    if (w.size() == 2) out.push_back({w[0], w[1]});
  }
  return out;
}

std::vector<Field> idl_constants(const std::string& block) {
  std::vector<Field> out;
  for (const auto& w : idl_statements(block)) {
    if (w.size() == 5 && w[0] == "const" && w[3] == "=") out.push_back({w[1], w[2] + "=" + w[4]});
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

INSTANTIATE_TEST_SUITE_P(GraspdMsgs, Ros2Messages, ::testing::Values("Grasp", "GraspArray", "ArmPlan", "ArmPlanArray"));

}  // namespace
