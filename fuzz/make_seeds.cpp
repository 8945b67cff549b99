/// @file
/// graspd-fuzz-seeds: writes the seed corpora of fuzz/corpus/ (one folder per harness): valid
/// inputs of each kind, so that fuzzing starts from what graspd serves and mutates from there.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <opencv2/imgcodecs.hpp>

#include "cdr_sample.hpp"
#include <nlohmann/json.hpp>

#include "graspd/formats/files.hpp"
#include "graspd/ros2/messages.hpp"
#include "parts.hpp"
#include "ros2.h"

using namespace graspd;
namespace fs = std::filesystem;

namespace {

constexpr uint32_t kWidth = 32, kHeight = 24;

void write_file(const fs::path& file, const std::vector<uint8_t>& bytes) {
  fs::create_directories(file.parent_path());
  std::ofstream(file, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  std::printf("%s (%zu bytes)\n", file.string().c_str(), bytes.size());
}

void write_text(const fs::path& file, const std::string& text) { write_file(file, {text.begin(), text.end()}); }

/// A tilted plane 0.6 to 0.9 m away with a box on it, in millimetres.
std::vector<uint16_t> depth_mm() {
  std::vector<uint16_t> mm(kWidth * kHeight);
  for (uint32_t v = 0; v < kHeight; ++v) {
    for (uint32_t u = 0; u < kWidth; ++u) {
      const bool box = u > 10 && u < 20 && v > 8 && v < 16;
      mm[v * kWidth + u] = static_cast<uint16_t>(box ? 650 : 600 + 12 * v);
    }
  }
  mm[0] = 0;  // a missing reading
  return mm;
}

ros2::ImageMessage image_16uc1(const std::string& frame_id) {
  ros2::ImageMessage image;
  image.stamp = {100, 5000};
  image.frame_id = frame_id;
  image.width = kWidth;
  image.height = kHeight;
  image.encoding = "16UC1";
  image.step = kWidth * 2;
  const auto mm = depth_mm();
  image.data.resize(mm.size() * 2);
  std::memcpy(image.data.data(), mm.data(), image.data.size());
  return image;
}

ros2::CameraInfoMessage camera_info(const std::string& frame_id, bool distorted) {
  ros2::CameraInfoMessage info;
  info.stamp = {100, 5000};
  info.frame_id = frame_id;
  info.width = kWidth;
  info.height = kHeight;
  const double k[9] = {30, 0, 15.5, 0, 30, 11.5, 0, 0, 1};
  std::copy(std::begin(k), std::end(k), info.k);
  info.distortion_model = "plumb_bob";
  info.d = distorted ? std::vector<double>{0.05, -0.01, 0.001, 0.0005, 0} : std::vector<double>(5, 0.0);
  return info;
}

Eigen::Isometry3d camera_pose() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(0.3, 0, 1.1);
  T.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  return T;
}

void depth_frames(const fs::path& dir) {
  fuzz::CdrSample<graspd_v1_DepthFrame> codec(graspd_v1_DepthFrame_desc, "graspd_fuzz/seed_depth_frame");
  for (const bool distorted : {false, true}) {
    auto frame = ros2::to_depth_frame(image_16uc1("camera"), camera_info("camera", distorted), camera_pose(), 7,
                                      "seed");
    if (!frame) throw std::runtime_error(frame.error().message);
    graspd_v1_DepthFrame sample = frame->sample();
    write_file(dir / (distorted ? "16uc1_plumb_bob" : "16uc1"), codec.encode(sample));
    if (!distorted) {
      sample.target.kind = graspd_v1_TARGET_BOX;
      sample.target.box = {8, 6, 16, 12};
      write_file(dir / "16uc1_box_target", codec.encode(sample));
    }
  }
  // 32FC1 metres.
  auto frame = ros2::to_depth_frame(image_16uc1("camera"), camera_info("camera", false), camera_pose(), 8, "seed");
  std::vector<float> metres;
  for (const uint16_t mm : depth_mm()) metres.push_back(mm ? mm / 1000.0f : NAN);
  frame->encoding = "32FC1";
  frame->data.resize(metres.size() * 4);
  std::memcpy(frame->data.data(), metres.data(), frame->data.size());
  frame->fields.step = kWidth * 4;
  write_file(dir / "32fc1", codec.encode(frame->sample()));
}

void ros2_frames(const fs::path& dir) {
  fuzz::CdrSample<tf2_msgs_msg_dds__TFMessage_> tf(tf2_msgs_msg_dds__TFMessage__desc, "graspd_fuzz/seed_tf");
  fuzz::CdrSample<sensor_msgs_msg_dds__CameraInfo_> info(sensor_msgs_msg_dds__CameraInfo__desc,
                                                        "graspd_fuzz/seed_camera_info");
  fuzz::CdrSample<sensor_msgs_msg_dds__Image_> image(sensor_msgs_msg_dds__Image__desc, "graspd_fuzz/seed_image");

  const std::string base = "base_link", mount = "camera_link", optical = "camera_depth_optical_frame";
  // rt/tf_static: base_link -> camera_link; rt/tf: camera_link -> optical frame at the image's stamp.
  auto transform = [](const std::string& parent, const std::string& child, int32_t sec,
                      const Eigen::Isometry3d& T) {
    geometry_msgs_msg_dds__TransformStamped_ t{};
    t.header.stamp = {sec, 5000};
    t.header.frame_id = const_cast<char*>(parent.c_str());
    t.child_frame_id = const_cast<char*>(child.c_str());
    const Eigen::Quaterniond q(T.linear());
    t.transform.translation = {T.translation().x(), T.translation().y(), T.translation().z()};
    t.transform.rotation = {q.x(), q.y(), q.z(), q.w()};
    return t;
  };
  auto tf_bytes = [&](std::vector<geometry_msgs_msg_dds__TransformStamped_> ts) {
    tf2_msgs_msg_dds__TFMessage_ m{};
    m.transforms._buffer = ts.data();
    m.transforms._length = m.transforms._maximum = static_cast<uint32_t>(ts.size());
    return tf.encode(m);
  };
  Eigen::Isometry3d mount_pose = Eigen::Isometry3d::Identity();
  mount_pose.translation() = Eigen::Vector3d(0.3, 0, 1.1);
  const Eigen::Isometry3d optical_pose = mount_pose.inverse() * camera_pose();
  const auto tf_static = tf_bytes({transform(base, mount, 0, mount_pose)});
  const auto tf_dynamic = tf_bytes({transform(mount, optical, 100, optical_pose)});

  const auto info_msg = camera_info(optical, false);
  sensor_msgs_msg_dds__CameraInfo_ info_sample{};
  info_sample.header.stamp = {info_msg.stamp.sec, info_msg.stamp.nanosec};
  info_sample.header.frame_id = const_cast<char*>(info_msg.frame_id.c_str());
  info_sample.height = info_msg.height;
  info_sample.width = info_msg.width;
  info_sample.distortion_model = const_cast<char*>(info_msg.distortion_model.c_str());
  std::vector<double> d = info_msg.d;
  info_sample.d._buffer = d.data();
  info_sample.d._length = info_sample.d._maximum = static_cast<uint32_t>(d.size());
  std::copy(std::begin(info_msg.k), std::end(info_msg.k), info_sample.k);
  const auto info_bytes = info.encode(info_sample);

  auto image_msg = image_16uc1(optical);
  sensor_msgs_msg_dds__Image_ image_sample{};
  image_sample.header.stamp = {image_msg.stamp.sec, image_msg.stamp.nanosec};
  image_sample.header.frame_id = const_cast<char*>(image_msg.frame_id.c_str());
  image_sample.height = image_msg.height;
  image_sample.width = image_msg.width;
  image_sample.encoding = const_cast<char*>(image_msg.encoding.c_str());
  image_sample.step = image_msg.step;
  image_sample.data._buffer = image_msg.data.data();
  image_sample.data._length = image_sample.data._maximum = static_cast<uint32_t>(image_msg.data.size());
  const auto image_bytes = image.encode(image_sample);

  write_file(dir / "tf_lookup", fuzz::join_parts(0, {tf_static, tf_dynamic, info_bytes, image_bytes}));
  write_file(dir / "fixed_pose", fuzz::join_parts(1, {{}, {}, info_bytes, image_bytes}));
  write_file(dir / "named_camera_frame", fuzz::join_parts(2, {tf_static, tf_dynamic, info_bytes, image_bytes}));
}

void files(const fs::path& out, const fs::path& source) {
  for (const char* yaml : {"graspd.yaml", "ros2.yaml", "benchmark.yaml"}) {
    if (fs::exists(source / "deploy" / yaml)) fs::copy_file(source / "deploy" / yaml, out / "config" / yaml,
                                                            fs::copy_options::overwrite_existing);
  }
  write_text(out / "config" / "small.yaml", "perception:\n  min_depth: 0.3\ninference:\n  proposer: analytic\n"
                                            "service:\n  max_in_flight: 4\n");

  formats::CameraInfo camera;
  camera.width = kWidth;
  camera.height = kHeight;
  camera.k = {30, 0, 15.5, 0, 30, 11.5, 0, 0, 1};
  camera.T_base_camera = camera_pose();
  write_text(out / "camera_json" / "camera.json", formats::camera_to_json(camera).dump(2));
  camera.d = {0.05, -0.01, 0.001, 0.0005, 0};
  camera.distortion_model = "plumb_bob";
  write_text(out / "camera_json" / "plumb_bob.json", formats::camera_to_json(camera).dump());

  const auto mm = depth_mm();
  cv::Mat1f metres(kHeight, kWidth);
  for (uint32_t i = 0; i < mm.size(); ++i) metres(static_cast<int>(i)) = mm[i] ? mm[i] / 1000.0f : NAN;
  std::vector<uint8_t> png, tiff;
  cv::imencode(".png", formats::depth_to_millimetres(metres), png);
  cv::imencode(".tiff", metres, tiff);
  write_file(out / "depth_image" / "depth.png", png);
  write_file(out / "depth_image" / "depth.tiff", tiff);

  const std::string cube_obj =
      "o cube\nv -0.02 -0.02 -0.02\nv 0.02 -0.02 -0.02\nv 0.02 0.02 -0.02\nv -0.02 0.02 -0.02\n"
      "v -0.02 -0.02 0.02\nv 0.02 -0.02 0.02\nv 0.02 0.02 0.02\nv -0.02 0.02 0.02\n"
      "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";
  const std::string tetra_stl =
      "solid t\nfacet normal 0 0 -1\nouter loop\nvertex 0 0 0\nvertex 0 0.03 0\nvertex 0.03 0 0\nendloop\nendfacet\n"
      "facet normal 0 -1 0\nouter loop\nvertex 0 0 0\nvertex 0.03 0 0\nvertex 0 0 0.03\nendloop\nendfacet\n"
      "facet normal -1 0 0\nouter loop\nvertex 0 0 0\nvertex 0 0 0.03\nvertex 0 0.03 0\nendloop\nendfacet\n"
      "facet normal 1 1 1\nouter loop\nvertex 0.03 0 0\nvertex 0 0.03 0\nvertex 0 0 0.03\nendloop\nendfacet\n"
      "endsolid t\n";
  const std::string tetra_ply =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 4\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n0.03 0 0\n0 0.03 0\n0 0 0.03\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  write_text(out / "mesh" / "cube_obj", std::string(1, '\0') + cube_obj);
  write_text(out / "mesh" / "tetra_stl", std::string(1, '\1') + tetra_stl);
  write_text(out / "mesh" / "tetra_ply", std::string(1, '\2') + tetra_ply);
  write_text(out / "ply" / "tetra_ascii", tetra_ply);
  // The same tetrahedron in both binary byte orders, with a colour per vertex the reader skips.
  for (const bool big_endian : {false, true}) {
    std::string ply = std::string("ply\nformat binary_") + (big_endian ? "big" : "little") +
                      "_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                      "property uchar red\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n";
    const auto put = [&](const void* value, size_t size) {
      std::string bytes(static_cast<const char*>(value), size);
      if (big_endian != (__BYTE_ORDER__ == __ORDER_BIG_ENDIAN__)) std::reverse(bytes.begin(), bytes.end());
      ply += bytes;
    };
    const float corners[4][3] = {{0, 0, 0}, {0.03f, 0, 0}, {0, 0.03f, 0}, {0, 0, 0.03f}};
    for (const auto& c : corners) {
      for (const float v : c) put(&v, sizeof v);
      ply += '\x80';
    }
    const int32_t faces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
    for (const auto& f : faces) {
      ply += '\3';
      for (const int32_t i : f) put(&i, sizeof i);
    }
    const std::string name = big_endian ? "tetra_big_endian" : "tetra_little_endian";
    write_text(out / "mesh" / ("tetra_ply_" + name.substr(6)), std::string(1, '\2') + ply);
    write_text(out / "ply" / name, ply);
  }

  const std::string urdf =
      "<?xml version=\"1.0\"?>\n<robot name=\"thing\">\n  <link name=\"base\">\n"
      "    <contact><lateral_friction value=\"0.8\"/></contact>\n"
      "    <inertial><mass value=\"0.1\"/><inertia ixx=\"1e-4\" ixy=\"0\" ixz=\"0\" iyy=\"1e-4\" iyz=\"0\""
      " izz=\"1e-4\"/></inertial>\n"
      "    <visual><origin xyz=\"0 0 0\" rpy=\"0 0 0\"/><geometry><mesh filename=\"mesh.obj\" scale=\"1 1 1\"/>"
      "</geometry></visual>\n"
      "    <collision><geometry><mesh filename=\"mesh.obj\" scale=\"1 1 1\"/></geometry></collision>\n"
      "  </link>\n</robot>\n";
  const std::string box_urdf =
      "<?xml version=\"1.0\"?>\n<robot name=\"box\">\n  <link name=\"base\">\n"
      "    <inertial><mass value=\"0.05\"/></inertial>\n"
      "    <visual><geometry><box size=\"0.04 0.05 0.06\"/></geometry></visual>\n"
      "    <collision><origin xyz=\"0.01 0 0\" rpy=\"0 0 0.3\"/>"
      "<geometry><mesh filename=\"mesh.obj\" scale=\"1 1.25 1.5\"/></geometry></collision>\n"
      "  </link>\n</robot>\n";
  write_text(out / "object_urdf" / "mesh_urdf", urdf + std::string(1, '\0') + cube_obj);
  write_text(out / "object_urdf" / "box_urdf", box_urdf + std::string(1, '\0') + cube_obj);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"graspd-fuzz-seeds: writes the fuzz harnesses' seed corpora (one folder per harness)"};
  std::string out = "fuzz/corpus", source = ".";
  app.add_option("--out", out, "where the corpora go")->capture_default_str();
  app.add_option("--source", source, "graspd's source folder (the configs of deploy/ are seeds)")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    for (const char* h :
         {"depth_frame", "ros2_frame", "config", "camera_json", "depth_image", "mesh", "ply", "object_urdf"}) {
      fs::create_directories(fs::path(out) / h);
    }
    depth_frames(fs::path(out) / "depth_frame");
    ros2_frames(fs::path(out) / "ros2_frame");
    files(out, source);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "graspd-fuzz-seeds: %s\n", e.what());
    return 1;
  }
  return 0;
}
