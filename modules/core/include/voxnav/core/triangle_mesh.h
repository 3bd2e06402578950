#pragma once
/// \file triangle_mesh.h
/// \brief An indexed triangle mesh (the boundary surface of a voxel set is in voxel_surface.h).

#include <vector>

#include <Eigen/Core>

namespace voxnav {

/// Triangles as indices into a shared vertex list. Vertices are world positions in metres
/// (z up); each triangle is wound counter-clockwise seen from the side its normal points to.
struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3i> triangles;

  [[nodiscard]] bool empty() const { return triangles.empty(); }

  /// Appends `other`'s vertices and triangles (its indices shifted past ours).
  void append(const TriangleMesh& other) {
    const int base = static_cast<int>(vertices.size());
    vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
    triangles.reserve(triangles.size() + other.triangles.size());
    for (const Eigen::Vector3i& t : other.triangles) triangles.push_back(t + Eigen::Vector3i::Constant(base));
  }
};

}  // namespace voxnav
