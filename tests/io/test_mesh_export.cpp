#include <gtest/gtest.h>

#include "../common/temp_dir.h"

#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <voxnav/core/voxel_surface.h>
#include <voxnav/io/cloud_export.h>
#include <voxnav/io/mesh_export.h>

using namespace voxnav;
using namespace voxnav::io;
namespace fs = std::filesystem;

using voxnav::test::TempDir;

namespace {


std::string readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TriangleMesh oneVoxelMesh() {
  VoxelModel m(GridGeometry({3, 3, 3}, {1.0, 2.0, 3.0}, 0.5), kAir);
  m.at(1, 1, 1) = kHard;
  return voxelSurfaceMesh(m, kHard);
}

}  // namespace

TEST(MeshPly, HeaderCountsAndBinaryRecordsMatchTheMesh) {
  TempDir dir;
  const std::string path = dir.file("voxel.ply");
  const TriangleMesh mesh = oneVoxelMesh();
  ASSERT_EQ(mesh.vertices.size(), 8u);
  ASSERT_EQ(mesh.triangles.size(), 12u);
  writeMeshPly(path, mesh);

  const std::string bytes = readBytes(path);
  const std::string expectedHeader =
      "ply\nformat binary_little_endian 1.0\ncomment voxnav triangle mesh, metres, z up\n"
      "element vertex 8\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 12\nproperty list uchar int vertex_indices\nend_header\n";
  ASSERT_EQ(bytes.substr(0, expectedHeader.size()), expectedHeader);
  ASSERT_EQ(bytes.size(), expectedHeader.size() + 8 * 12 + 12 * 13);

  const char* p = bytes.data() + expectedHeader.size();
  for (const auto& v : mesh.vertices) {
    float xyz[3];
    std::memcpy(xyz, p, sizeof xyz);
    p += sizeof xyz;
    EXPECT_EQ(Eigen::Vector3f(xyz[0], xyz[1], xyz[2]), v);
  }
  for (const auto& t : mesh.triangles) {
    EXPECT_EQ(static_cast<unsigned char>(*p), 3u);
    int idx[3];
    std::memcpy(idx, p + 1, sizeof idx);
    p += 13;
    EXPECT_EQ(Eigen::Vector3i(idx[0], idx[1], idx[2]), t);
  }
  EXPECT_EQ(dir.entries(), 1u);
}

TEST(MeshPly, AnIndependentPlyReaderSeesTheVertices) {
  TempDir dir;
  const std::string path = dir.file("voxel.ply");
  const TriangleMesh mesh = oneVoxelMesh();
  writeMeshPly(path, mesh);
  const PointSet points = readPointCloud(path);  // PCL's PLY reader
  EXPECT_EQ(points, mesh.vertices);
}

TEST(MeshPly, EmptyMeshIsAValidFile) {
  TempDir dir;
  const std::string path = dir.file("empty.ply");
  writeMeshPly(path, TriangleMesh{});
  const std::string bytes = readBytes(path);
  EXPECT_NE(bytes.find("element vertex 0\n"), std::string::npos);
  EXPECT_NE(bytes.find("element face 0\n"), std::string::npos);
  EXPECT_EQ(bytes.substr(bytes.size() - 11), "end_header\n");
}

TEST(MeshPly, TriangleWithABadIndexIsRefusedAndNothingIsWritten) {
  TempDir dir;
  TriangleMesh mesh = oneVoxelMesh();
  mesh.triangles.back() = Eigen::Vector3i(0, 1, 8);
  EXPECT_THROW(writeMeshPly(dir.file("bad.ply"), mesh), std::invalid_argument);
  EXPECT_EQ(dir.entries(), 0u);
}
