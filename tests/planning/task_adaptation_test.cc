#include "planning/task_adaptation.h"

#include <gtest/gtest.h>

#include "core/triangle_bvh.h"
#include "tests/support/mesh_shapes.h"

namespace ihm::planning {
namespace {

const Eigen::Vector3d kCentre(0.02, 0.02, 0.02);  // of the 4 cm cube [0, 0.04]³

fixtures::GripperModel Franka() {
  GripperSpec spec;
  spec.preset = "franka_hand";
  return fixtures::GripperFromSpec(spec, "test", "preset");
}

// A turn about the line through the cube's centre along `axis`.
Pose TurnAboutCentre(const Eigen::Vector3d& axis, double degrees) {
  const Eigen::Quaterniond q(Eigen::AngleAxisd(degrees * M_PI / 180.0, axis.normalized()));
  return Pose(kCentre - q * kCentre, q);
}

struct Cube {
  TriangleMesh mesh = testing::GridBox(0.04, 4);
  TriangleBvh bvh{mesh};
  AdaptationOptions options;
  PinchCandidates candidates;
  Cube() {
    options.sampling.mass_kg = 0.1;
    options.sampling.bvh = &bvh;
    candidates = CandidatePinches(mesh, kCentre, Franka(), options);
  }
};

// A source hand 3 mm and 2 mm off the cube's centre, its closing axis along the cube's x, tilted
// 5° about its own y; the task turns it 20° about that axis through the centre (a pivot).
TEST(TaskAdaptation, AnOffCentreHandOnACubeGetsTheNearestCentredPinchAndKeepsT) {
  const Cube cube;
  ASSERT_FALSE(cube.candidates.pinches.empty());
  Eigen::Matrix3d R;
  R.col(0) = -Eigen::Vector3d::UnitZ();  // the approach: down onto the cube
  R.col(1) = Eigen::Vector3d::UnitY();
  R.col(2) = Eigen::Vector3d::UnitX();  // the closing axis
  const Eigen::Quaterniond tilt(Eigen::AngleAxisd(5 * M_PI / 180.0, Eigen::Vector3d::UnitY()));
  const Pose X_OH_i(kCentre + Eigen::Vector3d(0.0, 0.003, 0.002), Eigen::Quaterniond(R) * tilt);
  const Pose T = TurnAboutCentre(Eigen::Vector3d::UnitX(), 20.0);
  const Pose X_OH_d = T * X_OH_i;

  const AdaptationResult result =
      AdaptChange(X_OH_i, X_OH_d, cube.candidates, cube.mesh, kCentre, Franka(), cube.options);
  ASSERT_TRUE(result.adaptation) << result.why_not;
  const Adaptation& a = *result.adaptation;
  const Eigen::Vector3d z = a.X_OH_initial.rotation() * Eigen::Vector3d::UnitZ();
  EXPECT_GT(std::abs(z.x()), 0.999) << z.transpose();         // the same face pair
  EXPECT_NEAR(a.X_OH_initial.translation().x(), 0.02, 1e-6);  // centred between the faces
  EXPECT_LT(a.position_m, 0.006);  // the nearest of the pinches sampled 5 mm apart
  EXPECT_NEAR(a.position_m, (a.X_OH_initial.translation() - X_OH_i.translation()).norm(), 1e-12);
  // T kept exactly, and its goal a pinch the gripper holds.
  const Pose kept = a.X_OH_desired * a.X_OH_initial.inverse();
  EXPECT_LT((kept.translation() - T.translation()).norm(), 1e-9);
  EXPECT_LT(kept.rotation().angularDistance(T.rotation()), 1e-9);
  const auto goal = PinchAt(cube.mesh, kCentre, Franka(), a.X_OH_desired, cube.options.sampling);
  ASSERT_TRUE(goal);
  EXPECT_LT((goal->X_OH.translation() - a.X_OH_desired.translation()).norm(), 0.001);
}

// Moved 10 cm, every pinch of a 4 cm cube leaves it: the task is reported, with its counts.
TEST(TaskAdaptation, AChangeNoPinchCanKeepIsReportedWithWhy) {
  const Cube cube;
  const Pose X_OH_i = cube.candidates.pinches.front().X_OH;
  const Pose X_OH_d = Pose::FromTranslation({0.0, 0.1, 0.0}) * X_OH_i;
  const AdaptationResult result =
      AdaptChange(X_OH_i, X_OH_d, cube.candidates, cube.mesh, kCentre, Franka(), cube.options);
  EXPECT_FALSE(result.adaptation);
  EXPECT_NE(result.why_not.find("none of the " + std::to_string(cube.candidates.pinches.size()) +
                                " pinches the franka_hand can make"),
            std::string::npos)
      << result.why_not;
}

// A gripper that cannot hold the object at all says so.
TEST(TaskAdaptation, AnObjectTooHeavyForTheGripperHasNoCandidates) {
  const TriangleMesh mesh = testing::GridBox(0.04, 4);
  AdaptationOptions options;
  options.sampling.mass_kg = 10.0;  // 98 N against 2 · 0.5 · 70 N of friction
  const PinchCandidates none = CandidatePinches(mesh, kCentre, Franka(), options);
  EXPECT_TRUE(none.pinches.empty());
  const Pose X_OH = Pose::FromTranslation(kCentre);
  const AdaptationResult result = AdaptChange(X_OH, X_OH, none, mesh, kCentre, Franka(), options);
  EXPECT_FALSE(result.adaptation);
  EXPECT_NE(result.why_not.find("has no pinch of this object that holds it"), std::string::npos)
      << result.why_not;
}

}  // namespace
}  // namespace ihm::planning
