// readMesh and FBX units: an ASCII FBX file written by assimp's own exporter (an independent
// writer; assimp 5.2 cannot read back its own binary FBX) states its UnitScaleFactor (centimetres
// per unit); readMesh applies it unless told the unit.

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <Eigen/Geometry>

#include <voxnav/io/mesh_import.h>

#include "../common/temp_dir.h"

namespace {

Eigen::AlignedBox3f fbxBounds(const voxnav::TriangleMesh& m) {
  Eigen::AlignedBox3f b;
  for (const auto& v : m.vertices) b.extend(v);
  return b;
}

}  // namespace

TEST(MeshImportFbx, UnitScaleFactorIsHonouredUnlessTheUnitIsGiven) {
  voxnav::test::TempDir dir;
  std::ofstream(dir.file("box.obj")) << "v 0 0 0\nv 2 0 0\nv 2 2 0\nv 0 2 0\nv 0 0 2\nv 2 0 2\nv 2 2 2\nv 0 2 2\n"
                                        "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";
  Assimp::Importer source;
  const aiScene* scene = source.ReadFile(dir.file("box.obj"), aiProcess_Triangulate);
  ASSERT_NE(scene, nullptr) << source.GetErrorString();
  Assimp::Exporter exporter;
  ASSERT_EQ(exporter.Export(scene, "fbxa", dir.file("box.fbx")), AI_SUCCESS) << exporter.GetErrorString();

  // What the file states, read independently.
  Assimp::Importer check;
  const aiScene* written = check.ReadFile(dir.file("box.fbx"), 0);
  ASSERT_NE(written, nullptr) << check.GetErrorString();
  ASSERT_NE(written->mMetaData, nullptr);
  double factor = 0.0;
  float f = 0.0f;
  if (written->mMetaData->Get("UnitScaleFactor", f)) factor = f;
  else ASSERT_TRUE(written->mMetaData->Get("UnitScaleFactor", factor));
  ASSERT_GT(factor, 0.0);

  const Eigen::AlignedBox3f stated = fbxBounds(voxnav::io::readMesh(dir.file("box.fbx")));
  EXPECT_NEAR(stated.sizes().maxCoeff(), 2.0 * factor / 100.0, 1e-5) << "UnitScaleFactor " << factor;
  voxnav::io::MeshImportOptions given;
  given.fileUnits = false;  // the caller says: metres
  EXPECT_NEAR(fbxBounds(voxnav::io::readMesh(dir.file("box.fbx"), given)).sizes().maxCoeff(), 2.0, 1e-5);
}
