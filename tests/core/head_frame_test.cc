#include "lipcart/head_frame.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "lipcart/model_io.h"
#include "test_models.h"

namespace lipcart {
namespace {

Eigen::Matrix3d Rotation(double ax, double ay, double az) {
  return (Eigen::AngleAxisd(az, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(ay, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(ax, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

TEST(FitRigid, RecoversAPlantedRotationAndTranslation) {
  Eigen::Matrix3Xd from(3, 5);
  from << 0, 60, -60, 0, 10, 100, 80, 80, 70, 30, 10, -30, -30, 15, 35;
  const Eigen::Matrix3d r = Rotation(0.02, -0.05, 0.01);
  const Eigen::Vector3d t(1.5, -2.0, 0.7);
  const Eigen::Matrix3Xd to = (r * from).colwise() + t;
  const RigidTransform x = FitRigid(from, to);
  EXPECT_LT((x.rotation - r).norm(), 1e-9);
  EXPECT_LT((x.translation - t).norm(), 1e-9);
  EXPECT_NEAR(x.rotation.determinant(), 1.0, 1e-12);
}

TEST(FitRigid, NeverReturnsAReflection) {
  Eigen::Matrix3Xd from(3, 4);
  from << 1, -1, 0, 0, 0, 0, 1, -1, 0, 0, 0, 0;  // planar points
  Eigen::Matrix3Xd mirrored = from;
  mirrored.row(0) *= -1;
  EXPECT_NEAR(FitRigid(from, mirrored).rotation.determinant(), 1.0, 1e-12);
}

// A static face moved rigidly frame by frame comes back still after stabilisation.
TEST(StabiliseTrack, RemovesRigidHeadMotion) {
  MarkerTrack track;
  track.marker_names = {"Forehead", "TempleL", "TempleR", "NoseBridge", "LipCenter"};
  track.rate_hz = 60;
  Eigen::Matrix3Xd face(3, 5);
  face << 0, 62, -62, 0, 0, 105, 78, 78, 72, 0, 8, -30, -30, 14, 10;
  const int frames = 50;
  track.positions.resize(frames, 15);
  for (int f = 0; f < frames; ++f) {
    const Eigen::Matrix3Xd moved =
        (Rotation(0.01 * std::sin(f * 0.3), 0.02 * std::cos(f * 0.2), 0.005 * f / frames) * face)
            .colwise() +
        Eigen::Vector3d(0.05 * f, -0.02 * f, 0.5 * std::sin(f * 0.1));
    for (int m = 0; m < 5; ++m) track.positions.row(f).segment<3>(3 * m) = moved.col(m).transpose();
  }
  auto frame = FitHeadFrame({&track}, {"Forehead", "TempleL", "TempleR", "NoseBridge"});
  ASSERT_TRUE(frame.ok()) << frame.status().ToString();
  auto motion = StabiliseTrack(*frame, &track);
  ASSERT_TRUE(motion.ok());
  EXPECT_GT(motion->rms_rotation_deg, 0.3);
  EXPECT_GT(motion->rms_translation_mm, 0.5);
  for (int f = 1; f < frames; ++f) {
    EXPECT_LT((track.positions.row(f) - track.positions.row(0)).cwiseAbs().maxCoeff(), 1e-6) << f;
  }
}

TEST(FitHeadFrame, RejectsTooFewRepeatedOrUnknownMarkers) {
  MarkerTrack t;
  t.marker_names = {"A", "B", "C"};
  t.rate_hz = 60;
  t.positions = Eigen::MatrixXd::Random(4, 9);
  EXPECT_FALSE(FitHeadFrame({&t}, {"A", "B"}).ok());
  EXPECT_FALSE(FitHeadFrame({&t}, {"A", "B", "B"}).ok());
  EXPECT_EQ(FitHeadFrame({&t}, {"A", "B", "Z"}).status().code(), StatusCode::kNotFound);
  EXPECT_TRUE(FitHeadFrame({&t}, {"A", "B", "C"}).ok());
}

TEST(ModelFile, KeepsTheHeadFrameAndRejectsABrokenOne) {
  Model m = testing::TinyModel();
  m.head_frame.rigid_markers = {"A", "B", "C"};
  m.head_frame.reference = Eigen::Matrix3d::Identity();
  auto back = ParseModel(SerializeModel(m), "m.lcm");
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(back->head_frame.rigid_markers, m.head_frame.rigid_markers);
  EXPECT_EQ(back->head_frame.reference, m.head_frame.reference);
  // A model without one writes no HEAD section and reads back without one.
  const std::string plain = SerializeModel(testing::TinyModel());
  EXPECT_EQ(plain.find("HEAD"), std::string::npos);
  EXPECT_FALSE(ParseModel(plain, "m.lcm")->head_frame.enabled());
  m.head_frame.rigid_markers = {"A", "B", "Nope"};
  EXPECT_NE(m.Validate().message().find("rigid marker 'Nope'"), std::string::npos);
}

}  // namespace
}  // namespace lipcart
