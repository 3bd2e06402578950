// MeshScene: Embree against analytic distances in a box room; normals face the origin; results
// do not depend on the thread count; misuse throws naming the class.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <voxnav/simulation/mesh_scene.h>

#include "scan_worlds.h"

namespace voxnav {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

std::vector<Eigen::Vector3f> randomDirections(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> g;
  std::vector<Eigen::Vector3f> dirs(n);
  for (auto& d : dirs) {
    do d = Eigen::Vector3f(g(rng), g(rng), g(rng));
    while (d.norm() < 1e-3f);
    d.normalize();
  }
  return dirs;
}

TEST(MeshScene, BoxRoomDistancesAreAnalyticToFloatPrecision) {
  const MeshScene scene(test::boxRoomMesh());
  EXPECT_EQ(scene.triangleCount(), 12u);
  const auto dirs = randomDirections(100000, 3);
  for (const Eigen::Vector3f& p : {Eigen::Vector3f(2.1f, 1.7f, 1.3f), Eigen::Vector3f(0.4f, 3.55f, 2.8f), Eigen::Vector3f(5.9f, 0.05f, 0.12f)}) {
    RayBatch batch;
    batch.origin = p;
    batch.directions = dirs.data();
    batch.count = dirs.size();
    RayHits hits;
    scene.intersect(batch, hits, true, 2);
    ASSERT_EQ(hits.distance.size(), dirs.size());
    ASSERT_EQ(hits.normal.size(), dirs.size());
    double worstRelative = 0.0;
    for (std::size_t i = 0; i < dirs.size(); ++i) {
      const double expected = test::roomDistance(p.cast<double>(), dirs[i].cast<double>());
      ASSERT_TRUE(std::isfinite(hits.distance[i])) << "a beam escaped the closed room";
      worstRelative = std::max(worstRelative, std::abs(hits.distance[i] - expected) / expected);
      // The normal is the wall's, facing the station: axis-aligned, against the beam.
      const Eigen::Vector3f& n = hits.normal[i];
      EXPECT_NEAR(n.norm(), 1.0f, 1e-6f);
      EXPECT_LT(n.dot(dirs[i]), 0.0f);
      EXPECT_NEAR(n.cwiseAbs().maxCoeff(), 1.0f, 1e-6f);
    }
    EXPECT_LT(worstRelative, 1e-4) << "station " << p.transpose();
  }
}

TEST(MeshScene, NormalsFaceTheOriginWhateverTheWinding) {
  // The same room wound outward: Embree's geometric normal points out, ours still faces the station.
  TriangleMesh outward;
  test::addBoxFaces(outward, test::kRoomMin.cast<float>(), test::kRoomMax.cast<float>(), false);
  const MeshScene scene(outward);
  const Eigen::Vector3f d(0, 0, -1);
  RayBatch batch;
  batch.origin = Eigen::Vector3f(3, 2, 1.5f);
  batch.directions = &d;
  batch.count = 1;
  RayHits hits;
  scene.intersect(batch, hits, true, 1);
  EXPECT_FLOAT_EQ(hits.distance[0], 1.5f);
  EXPECT_EQ(hits.normal[0], Eigen::Vector3f(0, 0, 1));
}

TEST(MeshScene, RangeLimitsAndMisses) {
  TriangleMesh cube;  // a 1 m cube at x 4..5
  test::addBoxFaces(cube, Eigen::Vector3f(4, -0.5f, -0.5f), Eigen::Vector3f(5, 0.5f, 0.5f), false);
  const MeshScene scene(cube);
  const std::vector<Eigen::Vector3f> dirs{{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, Eigen::Vector3f(1, 0.1f, 0).normalized()};
  RayBatch batch;
  batch.origin = Eigen::Vector3f(0, 0, 0);
  batch.directions = dirs.data();
  batch.count = dirs.size();
  RayHits hits;
  scene.intersect(batch, hits, false, 1);
  EXPECT_FLOAT_EQ(hits.distance[0], 4.0f);
  EXPECT_EQ(hits.distance[1], kInf);
  EXPECT_EQ(hits.distance[2], kInf);
  EXPECT_NEAR(hits.distance[3], 4.0 * std::sqrt(1.01), 1e-5);
  EXPECT_TRUE(hits.normal.empty());
  batch.tFar = 3.9f;
  scene.intersect(batch, hits, false, 1);
  EXPECT_EQ(hits.distance[0], kInf);
  batch.tFar = kInf;
  batch.tNear = 4.5f;  // past the near face: the far face (from inside the cube) at 5
  scene.intersect(batch, hits, false, 1);
  EXPECT_FLOAT_EQ(hits.distance[0], 5.0f);
  const Eigen::AlignedBox3f box = scene.bounds();
  EXPECT_EQ(box.min(), Eigen::Vector3f(4, -0.5f, -0.5f));
  EXPECT_EQ(box.max(), Eigen::Vector3f(5, 0.5f, 0.5f));
}

TEST(MeshScene, IdenticalResultsForOneTwoAndThreeThreads) {
  const MeshScene scene(voxelSurfaceMesh(*test::buildingModel(1), kHard));
  const auto dirs = randomDirections(40001, 9);  // not a multiple of a chunk or a packet
  RayBatch batch;
  batch.origin = Eigen::Vector3f(2.3f, 2.9f, 1.55f);
  batch.directions = dirs.data();
  batch.count = dirs.size();
  batch.tNear = 0.3f;
  RayHits h1, h2, h3;
  scene.intersect(batch, h1, true, 1);
  scene.intersect(batch, h2, true, 2);
  scene.intersect(batch, h3, true, 3);
  std::size_t finite = 0;
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    ASSERT_EQ(h1.distance[i], h2.distance[i]);
    ASSERT_EQ(h1.distance[i], h3.distance[i]);
    ASSERT_EQ(h1.normal[i], h2.normal[i]);
    ASSERT_EQ(h1.normal[i], h3.normal[i]);
    finite += std::isfinite(h1.distance[i]);
  }
  EXPECT_GT(finite, dirs.size() * 9 / 10);
}

TEST(MeshScene, RejectsMisuse) {
  EXPECT_THROW(MeshScene(TriangleMesh{}), std::invalid_argument);
  TriangleMesh bad;
  bad.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  bad.triangles = {{0, 1, 3}};
  try {
    MeshScene scene(bad);
    ADD_FAILURE() << "an index out of range was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("MeshScene"), std::string::npos);
  }
  bad.triangles = {{0, 1, 2}};
  const MeshScene scene(bad);
  RayBatch batch;
  batch.count = 2;
  RayHits hits;
  EXPECT_THROW(scene.intersect(batch, hits, false, 1), std::invalid_argument);
  const Eigen::Vector3f d(0, 0, -1);
  batch.directions = &d;
  batch.count = 1;
  batch.tNear = NAN;
  EXPECT_THROW(scene.intersect(batch, hits, false, 1), std::invalid_argument);
}

}  // namespace
}  // namespace voxnav
