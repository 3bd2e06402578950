#include <gtest/gtest.h>

#include "../common/temp_dir.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include <Eigen/Geometry>

#include <voxnav/core/errors.h>
#include <voxnav/io/mesh_export.h>
#include <voxnav/io/mesh_import.h>

using namespace voxnav;
using namespace voxnav::io;
using voxnav::test::TempDir;

namespace {

// The unit cube [0,1]^3: 8 corners, 6 faces, as OBJ quads (triangulated on import).
const char* kCubeObj =
    "# unit cube\n"
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
    "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";

// The cube's 12 triangles as corner indices (0-based, counter-clockwise from outside).
const int kCubeTriangles[12][3] = {{0, 3, 2}, {0, 2, 1}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                                   {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};
const float kCubeCorners[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};

void writeAsciiStl(const std::string& path, double scale) {
  std::ofstream out(path);
  out << "solid cube\n";
  for (const auto& t : kCubeTriangles) {
    out << "facet normal 0 0 0\nouter loop\n";
    for (int k = 0; k < 3; ++k) {
      const float* c = kCubeCorners[t[k]];
      out << "vertex " << c[0] * scale << " " << c[1] * scale << " " << c[2] * scale << "\n";
    }
    out << "endloop\nendfacet\n";
  }
  out << "endsolid cube\n";
}

void writeBinaryStl(const std::string& path) {
  std::ofstream out(path, std::ios::binary);
  char header[80] = {};
  std::strncpy(header, "binary unit cube", sizeof header - 1);
  out.write(header, 80);
  const std::uint32_t n = 12;
  out.write(reinterpret_cast<const char*>(&n), 4);
  for (const auto& t : kCubeTriangles) {
    const float normal[3] = {0, 0, 0};
    out.write(reinterpret_cast<const char*>(normal), 12);
    for (int k = 0; k < 3; ++k) out.write(reinterpret_cast<const char*>(kCubeCorners[t[k]]), 12);
    const std::uint16_t attr = 0;
    out.write(reinterpret_cast<const char*>(&attr), 2);
  }
}

void writeAsciiPly(const std::string& path) {
  std::ofstream out(path);
  out << "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\nproperty float z\n"
         "element face 12\nproperty list uchar int vertex_indices\nend_header\n";
  for (const auto& c : kCubeCorners) out << c[0] << " " << c[1] << " " << c[2] << "\n";
  for (const auto& t : kCubeTriangles) out << "3 " << t[0] << " " << t[1] << " " << t[2] << "\n";
}

Eigen::AlignedBox3f bounds(const TriangleMesh& m) {
  Eigen::AlignedBox3f b;
  for (const auto& v : m.vertices) b.extend(v);
  return b;
}

// Sum of the signed volumes of the tetrahedra (origin, triangle): the enclosed volume when the
// triangles are wound counter-clockwise seen from outside.
double signedVolume(const TriangleMesh& m) {
  double v = 0;
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d a = m.vertices[t[0]].cast<double>(), b = m.vertices[t[1]].cast<double>(),
                          c = m.vertices[t[2]].cast<double>();
    v += a.dot(b.cross(c)) / 6.0;
  }
  return v;
}

void expectUnitCube(const TriangleMesh& m, float size = 1.0f) {
  EXPECT_EQ(m.triangles.size(), 12u);
  EXPECT_EQ(m.vertices.size(), 8u) << "identical vertices are joined";
  const Eigen::AlignedBox3f b = bounds(m);
  EXPECT_TRUE(b.min().isApprox(Eigen::Vector3f::Zero(), 1e-6f) || b.min().norm() < 1e-6f) << b.min().transpose();
  EXPECT_TRUE(b.max().isApprox(Eigen::Vector3f::Constant(size), 1e-6f)) << b.max().transpose();
  EXPECT_NEAR(signedVolume(m), static_cast<double>(size) * size * size, 1e-5 * size * size * size);
}

}  // namespace

TEST(MeshImport, ObjCubeHasTwelveTrianglesAndUnitBounds) {
  TempDir dir;
  std::ofstream(dir.file("cube.obj")) << kCubeObj;
  expectUnitCube(readMesh(dir.file("cube.obj")));
}

TEST(MeshImport, AsciiAndBinaryStlCubesJoinTheirCorners) {
  TempDir dir;
  writeAsciiStl(dir.file("ascii.stl"), 1.0);
  writeBinaryStl(dir.file("binary.stl"));
  expectUnitCube(readMesh(dir.file("ascii.stl")));
  expectUnitCube(readMesh(dir.file("binary.stl")));
}

TEST(MeshImport, PlyCubeReadsBackAndSoDoesOurOwnPlyExport) {
  TempDir dir;
  writeAsciiPly(dir.file("cube.ply"));
  const TriangleMesh m = readMesh(dir.file("cube.ply"));
  expectUnitCube(m);
  writeMeshPly(dir.file("again.ply"), m);  // mesh_export.h's binary PLY
  expectUnitCube(readMesh(dir.file("again.ply")));
}

TEST(MeshImport, ScaleConvertsMillimetres) {
  TempDir dir;
  writeAsciiStl(dir.file("mm.stl"), 1000.0);  // a 1 m cube written in millimetres
  MeshImportOptions mm;
  mm.scale = 0.001;
  expectUnitCube(readMesh(dir.file("mm.stl"), mm));
  MeshImportOptions bad;
  bad.scale = 0.0;
  EXPECT_THROW((void)readMesh(dir.file("mm.stl"), bad), std::invalid_argument);
}

TEST(MeshImport, YUpTurnsTheFileYAxisIntoWorldZ) {
  TempDir dir;
  // A 1 x 2 x 3 box in y-up coordinates: 2 m tall along the file's y.
  std::ofstream(dir.file("box.obj")) << "v 0 0 0\nv 1 0 0\nv 1 2 0\nv 0 2 0\nv 0 0 3\nv 1 0 3\nv 1 2 3\nv 0 2 3\n"
                                        "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";
  MeshImportOptions yUp;
  yUp.up = MeshUpAxis::Y;
  const Eigen::AlignedBox3f b = bounds(readMesh(dir.file("box.obj"), yUp));
  EXPECT_TRUE(b.min().isApprox(Eigen::Vector3f(0, -3, 0))) << b.min().transpose();
  EXPECT_TRUE(b.max().isApprox(Eigen::Vector3f(1, 0, 2))) << b.max().transpose();
  const TriangleMesh m = readMesh(dir.file("box.obj"), yUp);
  EXPECT_NEAR(signedVolume(m), 6.0, 1e-5) << "a rotation keeps the winding";
}

namespace {

/// A Z_UP Collada file of the box [0,1] x [0,2] x [0,3] m, its coordinates in units of
/// `metresPerUnit` (stated by <unit meter>).
std::string colladaBox(double metresPerUnit, const std::string& unitName) {
  std::string positions;
  for (const double c : {0., 0., 0., 1., 0., 0., 1., 2., 0., 0., 2., 0., 0., 0., 3., 1., 0., 3., 1., 2., 3., 0., 2., 3.}) {
    char v[32];
    std::snprintf(v, sizeof v, "%s%g", positions.empty() ? "" : " ", c / metresPerUnit);
    positions += v;
  }
  char unit[96];
  std::snprintf(unit, sizeof unit, "<unit name=\"%s\" meter=\"%g\"/>", unitName.c_str(), metresPerUnit);
  return std::string("<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
                     "<COLLADA xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" version=\"1.4.1\">\n"
                     "<asset>") +
         unit +
         "<up_axis>Z_UP</up_axis></asset>\n"
         "<library_geometries><geometry id=\"box\"><mesh>\n"
         "<source id=\"pos\"><float_array id=\"pos-a\" count=\"24\">" +
         positions +
         "</float_array><technique_common><accessor source=\"#pos-a\" count=\"8\" stride=\"3\">"
         "<param name=\"X\" type=\"float\"/><param name=\"Y\" type=\"float\"/><param name=\"Z\" type=\"float\"/>"
         "</accessor></technique_common></source>\n"
         "<vertices id=\"vtx\"><input semantic=\"POSITION\" source=\"#pos\"/></vertices>\n"
         "<triangles count=\"12\"><input semantic=\"VERTEX\" source=\"#vtx\" offset=\"0\"/>"
         "<p>0 3 2 0 2 1 4 5 6 4 6 7 0 1 5 0 5 4 1 2 6 1 6 5 2 3 7 2 7 6 3 0 4 3 4 7</p></triangles>\n"
         "</mesh></geometry></library_geometries>\n"
         "<library_visual_scenes><visual_scene id=\"s\"><node id=\"n\"><instance_geometry url=\"#box\"/></node>"
         "</visual_scene></library_visual_scenes><scene><instance_visual_scene url=\"#s\"/></scene></COLLADA>\n";
}

}  // namespace

TEST(MeshImport, ColladaZUpComesBackZUp) {
  // assimp turns a Z_UP Collada file y up; readMesh turns it back (MeshUpAxis::Auto).
  TempDir dir;
  std::ofstream(dir.file("box.dae")) << colladaBox(1.0, "meter");
  const TriangleMesh m = readMesh(dir.file("box.dae"));
  const Eigen::AlignedBox3f b = bounds(m);
  EXPECT_TRUE(b.min().isApprox(Eigen::Vector3f(0, 0, 0)) || b.min().norm() < 1e-6f) << b.min().transpose();
  EXPECT_TRUE(b.max().isApprox(Eigen::Vector3f(1, 2, 3))) << b.max().transpose();
  EXPECT_EQ(m.triangles.size(), 12u);
}

TEST(MeshImport, ColladaUnitIsHonoured) {
  // The same box in millimetres, stated by <unit meter="0.001">: read back in metres.
  TempDir dir;
  std::ofstream(dir.file("mm.dae")) << colladaBox(0.001, "millimetre");
  const Eigen::AlignedBox3f b = bounds(readMesh(dir.file("mm.dae")));
  EXPECT_LT(b.min().norm(), 1e-5f) << b.min().transpose();
  EXPECT_TRUE(b.max().isApprox(Eigen::Vector3f(1, 2, 3), 1e-5f)) << b.max().transpose();
}

TEST(MeshImport, MissingFileIsAnInputErrorNamingIt) {
  try {
    (void)readMesh("/nonexistent/dir/building.ifc");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/dir/building.ifc: no such file");
  }
}

TEST(MeshImport, GarbageIsAnInputErrorQuotingAssimp) {
  TempDir dir;
  std::ofstream(dir.file("garbage.stl")) << "this is not a mesh at all \x01\x02\x03 just text\n";
  try {
    (void)readMesh(dir.file("garbage.stl"));
    FAIL() << "no exception";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(dir.file("garbage.stl") + ": ", 0), 0u) << what;
    EXPECT_NE(what.find("assimp"), std::string::npos) << what;
  }
}

TEST(MeshImport, FileWithoutTrianglesIsAnInputError) {
  TempDir dir;
  std::ofstream(dir.file("points.obj")) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\n";
  try {
    (void)readMesh(dir.file("points.obj"));
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), dir.file("points.obj"));
  }
}

TEST(MeshImport, ExtensionListNamesTheBuildingFormats) {
  const std::string ext = meshImportExtensions();
  for (const char* e : {".obj", ".ply", ".stl", ".gltf", ".glb", ".ifc"}) {
    EXPECT_NE(ext.find(std::string(e) + " "), std::string::npos) << e << " in " << ext;
  }
}

TEST(MeshImport, DuplexIfcLoads) {
  const std::string path = "/work/shared/data/ifc/duplex.ifc";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is not here (the shared data folder is optional)";
  const TriangleMesh m = readMesh(path);
  const Eigen::AlignedBox3f b = bounds(m);
  const Eigen::Vector3f size = b.sizes();
  std::printf("duplex.ifc: %zu triangles, %zu vertices, bounds (%.3f, %.3f, %.3f) - (%.3f, %.3f, %.3f) m\n",
              m.triangles.size(), m.vertices.size(), b.min().x(), b.min().y(), b.min().z(), b.max().x(), b.max().y(),
              b.max().z());
  EXPECT_GT(m.triangles.size(), 1000u);
  // A two-storey duplex with a basement, in metres and z up: about 9 x 27 m, 8 m tall.
  EXPECT_GT(size.x(), 5.0f);
  EXPECT_LT(size.x(), 40.0f);
  EXPECT_GT(size.y(), 5.0f);
  EXPECT_LT(size.y(), 40.0f);
  EXPECT_GT(size.z(), 5.0f);
  EXPECT_LT(size.z(), 12.0f);
  EXPECT_LT(size.z(), std::max(size.x(), size.y())) << "a house is wider than it is tall: z must be up";
}
