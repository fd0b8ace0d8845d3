// Parameter machinery: YAML files merged in order, --set overrides, rosparam structs, unknown keys
// and type errors named, presets, validation, and the start-up listing.
#include "pointwise_lio/ros/params.hpp"

#include <gtest/gtest.h>
#include <xmlrpcpp/XmlRpcValue.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "pointwise_lio/core/config.hpp"
#include "pointwise_lio/ros/input_config.hpp"

namespace pointwise_lio::ros1 {
namespace {

std::string writeTemp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(Params, YamlFilesMergeInOrderLaterWins) {
  ParamTree tree;
  tree.mergeYamlFile(writeTemp("a.yaml",
                               "imu:\n  gyro_range: 20\n  accel_unit: g\n"
                               "lidar:\n  extrinsic_translation: [0.1, 0.2, 0.3]\n"
                               "imu_topic: /a/imu\n"));
  tree.mergeYamlFile(writeTemp("b.yaml", "imu:\n  gyro_range: 8.5\nlidar_topic: /b/points\n"));
  core::PipelineConfig pipeline;
  InputConfig input;
  loadConfigs(tree, pipeline, input);
  tree.requireNoUnknownKeys();
  EXPECT_DOUBLE_EQ(pipeline.imu.gyro_range_rad_s, 8.5);
  EXPECT_EQ(pipeline.imu.accel_unit, "g");
  EXPECT_EQ(pipeline.lidar.extrinsic_translation, (std::vector<double>{0.1, 0.2, 0.3}));
  EXPECT_EQ(input.imu_topic, "/a/imu");
  EXPECT_EQ(input.lidar_topic, "/b/points");
  EXPECT_NE(tree.origin("imu/gyro_range").find("b.yaml"), std::string::npos);
  EXPECT_DOUBLE_EQ(pipeline.filter.knn, core::FilterConfig{}.knn);  // untouched default
}

TEST(Params, SetOverridesAfterFiles) {
  ParamTree tree;
  tree.mergeYamlText("imu: {gyro_range: 20}\n", "base.yaml");
  tree.set("imu/gyro_range=12.5");
  tree.set("lidar/extrinsic_translation=[0,0,0.1]");
  tree.set("cloud/time_field = timestamp");
  tree.set("cloud/body_box=[-1, -1, -1, 1, 1, 1]");
  tree.set("imu/saturation_check=false");
  tree.set("node/output_dir=");
  core::PipelineConfig pipeline;
  InputConfig input;
  loadConfigs(tree, pipeline, input);
  EXPECT_DOUBLE_EQ(pipeline.imu.gyro_range_rad_s, 12.5);
  EXPECT_EQ(pipeline.lidar.extrinsic_translation, (std::vector<double>{0, 0, 0.1}));
  EXPECT_EQ(input.cloud.time_field, "timestamp");
  EXPECT_EQ(input.cloud.body_box.size(), 6u);
  EXPECT_FALSE(pipeline.imu.saturation_check);
  EXPECT_EQ(tree.origin("imu/gyro_range"), "--set");
  EXPECT_NE(errorOf([&] { tree.set("no_equals_sign"); }).find("expected name=value"),
            std::string::npos);
}

TEST(Params, UnknownKeysAreNamedWithASuggestion) {
  ParamTree tree;
  tree.mergeYamlText("imu:\n  gyro_rnge: 20\nlidar_topik: /x\n", "robot.yaml");
  tree.set("filter/knm=4");
  core::PipelineConfig pipeline;
  InputConfig input;
  loadConfigs(tree, pipeline, input);
  const std::string error = errorOf([&] { tree.requireNoUnknownKeys(); });
  EXPECT_NE(error.find("'imu/gyro_rnge' (from robot.yaml), did you mean 'imu/gyro_range'?"),
            std::string::npos)
      << error;
  EXPECT_NE(error.find("'lidar_topik' (from robot.yaml), did you mean 'lidar_topic'?"),
            std::string::npos);
  EXPECT_NE(error.find("'filter/knm' (from --set), did you mean 'filter/knn'?"),
            std::string::npos);
  EXPECT_EQ(tree.unknownKeys().size(), 3u);
}

TEST(Params, TypeErrorsNameTheParameterAndTheExpectedType) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"imu/gyro_range=fast", "parameter 'imu/gyro_range' = fast (from --set): expected a number"},
      {"filter/knn=5.5", "parameter 'filter/knn' = 5.5 (from --set): expected an integer"},
      {"filter/estimate_extrinsic=2", "expected a boolean"},
      {"lidar/extrinsic_translation=0.1", "expected a list of numbers"},
      {"lidar/extrinsic_translation=[0, a, 1]", "expected a list of numbers"},
      {"imu_topic=[1, 2]", "parameter 'imu_topic' = [1, 2] (from --set): expected a string"},
  };
  for (const auto& [assignment, expected] : cases) {
    ParamTree tree;
    tree.set(assignment);
    core::PipelineConfig pipeline;
    InputConfig input;
    const std::string error = errorOf([&] { loadConfigs(tree, pipeline, input); });
    EXPECT_NE(error.find(expected), std::string::npos) << assignment << " -> " << error;
  }
}

TEST(Params, FileErrorsAreClear) {
  ParamTree tree;
  EXPECT_NE(errorOf([&] { tree.mergeYamlFile("/nonexistent/x.yaml"); })
                .find("cannot read parameter file '/nonexistent/x.yaml'"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { tree.mergeYamlText("imu: [1, 2\n", "bad.yaml"); })
                .find("bad.yaml: YAML syntax error"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { tree.mergeYamlText("- 1\n- 2\n", "list.yaml"); })
                .find("expected a map"),
            std::string::npos);
  EXPECT_NO_THROW(tree.mergeYamlText("", "empty.yaml"));
}

// Fuzzing finding F5 (test/fuzz/corpus/config/F5_config_non_scalar_key.yaml).
TEST(Params, NonScalarKeyIsRefusedWithItsLine) {
  ParamTree tree;
  bool param_error = false;
  std::string what;
  try {
    tree.mergeYamlText("lidar:\n  [a, b]: 1\n", "keys.yaml");
  } catch (const ParamError& e) {
    param_error = true;
    what = e.what();
  } catch (const std::exception& e) {
    what = e.what();
  }
  EXPECT_TRUE(param_error) << "not a ParamError: " << what;
  EXPECT_EQ(what, "parameters from keys.yaml: key at line 2 is not a name");
  EXPECT_NE(errorOf([&] { tree.mergeYamlText("{a: 1}: 2\n", "map_key.yaml"); })
                .find("map_key.yaml: key at line 1 is not a name"),
            std::string::npos);
}

TEST(Params, ValidationNamesTheParameter) {
  ParamTree tree;
  tree.set("imu/saturation_margin=2");
  core::PipelineConfig pipeline;
  InputConfig input;
  EXPECT_NE(errorOf([&] { loadConfigs(tree, pipeline, input); }).find("imu/saturation_margin"),
            std::string::npos);
  ParamTree tree2;
  tree2.set("time_source=wallclock");
  EXPECT_NE(errorOf([&] { loadConfigs(tree2, pipeline, input); })
                .find("parameter 'time_source' = wallclock is invalid: expected header or receive"),
            std::string::npos);
}

TEST(Params, ImuPresetSetsRangesUnlessGivenExplicitly) {
  ParamTree tree;
  tree.set("imu_input/preset=vn100");
  core::PipelineConfig pipeline;
  InputConfig input;
  loadConfigs(tree, pipeline, input);
  EXPECT_NEAR(pipeline.imu.gyro_range_rad_s, 2000.0 * M_PI / 180.0, 1e-9);
  EXPECT_NEAR(pipeline.imu.accel_range_m_s2, 16.0 * 9.80665, 1e-9);

  ParamTree explicit_tree;
  explicit_tree.set("imu_input/preset=3dm_gx5");
  explicit_tree.set("imu/gyro_range=3.0");
  core::PipelineConfig p2;
  loadConfigs(explicit_tree, p2, input);
  EXPECT_DOUBLE_EQ(p2.imu.gyro_range_rad_s, 3.0);                // explicit wins
  EXPECT_NEAR(p2.imu.accel_range_m_s2, 8.0 * 9.80665, 1e-9);     // from the preset

  for (const char* name : {"vn100", "3dm_gx5", "bmi088", "ouster"}) {
    const ImuPreset* preset = findImuPreset(name);
    ASSERT_NE(preset, nullptr) << name;
    EXPECT_GT(preset->gyro_range_rad_s, 1.0);
    EXPECT_GT(preset->accel_range_m_s2, 9.81);
  }
  ParamTree bad;
  bad.set("imu_input/preset=adis");
  EXPECT_NE(errorOf([&] { loadConfigs(bad, p2, input); }).find("imu_input/preset"),
            std::string::npos);
}

TEST(Params, ExtrinsicRotationAsQuaternionOrRpy) {
  const Eigen::Matrix3d expected =
      Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  for (const char* assignment : {"lidar/extrinsic_quaternion_xyzw=[0, 0, 0.7071067811865476, "
                                 "0.7071067811865476]",
                                 "lidar/extrinsic_rpy=[0, 0, 1.5707963267948966]"}) {
    ParamTree tree;
    tree.set(assignment);
    core::PipelineConfig pipeline;
    InputConfig input;
    loadConfigs(tree, pipeline, input);
    tree.requireNoUnknownKeys();
    EXPECT_TRUE(pipeline.lidar.R_imu_lidar().isApprox(expected, 1e-12)) << assignment;
  }
  // rpy order: R = Rz(yaw) Ry(pitch) Rx(roll).
  ParamTree tree;
  tree.set("lidar/extrinsic_rpy=[0.1, 0.2, 0.3]");
  core::PipelineConfig pipeline;
  InputConfig input;
  loadConfigs(tree, pipeline, input);
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  EXPECT_TRUE(pipeline.lidar.R_imu_lidar().isApprox(R, 1e-12));
  ParamTree both;
  both.set("lidar/extrinsic_rpy=[0, 0, 1]");
  both.set("lidar/extrinsic_rotation=[1, 0, 0, 0, 1, 0, 0, 0, 1]");
  EXPECT_NE(errorOf([&] { loadConfigs(both, pipeline, input); }).find("only one of"),
            std::string::npos);
  ParamTree bad;
  bad.set("lidar/extrinsic_quaternion_xyzw=[0, 0, 1]");
  EXPECT_NE(errorOf([&] { loadConfigs(bad, pipeline, input); }).find("4 values"),
            std::string::npos);
}

TEST(Params, RosparamStructFlattensLikeYaml) {
  XmlRpc::XmlRpcValue root, imu, cloud, translation;
  imu["gyro_range"] = 17;  // an int where a double is expected is fine
  imu["saturation_check"] = false;
  translation[0] = 0.0;
  translation[1] = 0.5;
  translation[2] = 1;
  cloud["time_unit"] = std::string("ns");
  root["imu"] = imu;
  root["cloud"] = cloud;
  root["lidar_topic"] = std::string("/os/points");
  XmlRpc::XmlRpcValue lidar;
  lidar["extrinsic_translation"] = translation;
  root["lidar"] = lidar;
  ParamTree tree;
  mergeXmlRpc(tree, root, "rosparam /lio");
  core::PipelineConfig pipeline;
  InputConfig input;
  loadConfigs(tree, pipeline, input);
  tree.requireNoUnknownKeys();
  EXPECT_DOUBLE_EQ(pipeline.imu.gyro_range_rad_s, 17.0);
  EXPECT_FALSE(pipeline.imu.saturation_check);
  EXPECT_EQ(pipeline.lidar.extrinsic_translation, (std::vector<double>{0.0, 0.5, 1.0}));
  EXPECT_EQ(input.cloud.time_unit, "ns");
  EXPECT_EQ(input.lidar_topic, "/os/points");
  EXPECT_EQ(tree.origin("imu/gyro_range"), "rosparam /lio");
}

// Counts the fields a visit() lists, independently of ListVisitor.
struct FieldCounter {
  std::size_t& n;
  template <class T>
  void operator()(const char*, T&, const char*, const char*) {
    ++n;
  }
  template <class S>
  void section(const char*, S& s) {
    s.visit(*this);
  }
};

TEST(Params, ListingShowsEveryResolvedValueWithUnitsAndOrigin) {
  ParamTree tree;
  tree.set("imu/gyro_range=20");
  core::PipelineConfig pipeline;
  InputConfig input;
  loadConfigs(tree, pipeline, input);
  const auto entries = listParams(pipeline);
  std::size_t visited = 0;
  FieldCounter counter{visited};
  pipeline.visit(counter);
  EXPECT_EQ(entries.size(), visited);
  const std::string text = formatParams(entries, &tree);
  EXPECT_NE(text.find("imu/gyro_range"), std::string::npos);
  EXPECT_NE(text.find("= 20 rad/s"), std::string::npos) << text;
  EXPECT_NE(text.find("[--set]"), std::string::npos);
  EXPECT_NE(text.find("lidar/extrinsic_rotation"), std::string::npos);
  EXPECT_EQ(formatValue(std::vector<double>{0, 0.5}), "[0, 0.5]");
}

}  // namespace
}  // namespace pointwise_lio::ros1
