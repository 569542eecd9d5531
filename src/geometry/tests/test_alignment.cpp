#include <random>

#include <gtest/gtest.h>

#include "core/error.h"
#include "geometry/alignment.h"

namespace orslam {
namespace {

TEST(Umeyama, RecoversKnownSim3AndSE3) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  Eigen::Matrix3Xd src(3, 50);
  for (int i = 0; i < 50; ++i) src.col(i) = Eigen::Vector3d(u(rng), u(rng), u(rng));
  const Eigen::Matrix3d r = so3_exp(Eigen::Vector3d(0.4, -1.1, 0.7));
  const Eigen::Vector3d t(1.0, 2.0, -3.0);
  for (double scale : {1.0, 2.5}) {
    const Eigen::Matrix3Xd dst = ((scale * r) * src).colwise() + t;
    const Sim3 est = align_umeyama(src, dst, scale != 1.0);
    EXPECT_LT((est.rotation - r).norm(), 1e-10);
    EXPECT_LT((est.translation - t).norm(), 1e-10);
    EXPECT_NEAR(est.scale, scale, 1e-10);
  }
}

TEST(Umeyama, NeverReturnsReflection) {
  // Planar, mirrored points: the best orthogonal map is a reflection; we want a rotation.
  Eigen::Matrix3Xd src(3, 4), dst(3, 4);
  src << 0, 1, 0, 1, 0, 0, 1, 1, 0, 0, 0, 0;
  dst = src;
  dst.row(0) *= -1.0;
  const Sim3 est = align_umeyama(src, dst, false);
  EXPECT_NEAR(est.rotation.determinant(), 1.0, 1e-12);
}

TEST(Umeyama, RejectsDegenerateInput) {
  Eigen::Matrix3Xd two(3, 2);
  two.setRandom();
  EXPECT_THROW(align_umeyama(two, two, false), DegenerateInputError);
  Eigen::Matrix3Xd same = Eigen::Matrix3Xd::Ones(3, 5);
  EXPECT_THROW(align_umeyama(same, same, false), DegenerateInputError);
}

}  // namespace
}  // namespace orslam
