#pragma once
/// \file gltf.h
/// \brief A Scene (core/scene.h) as glTF 2.0 binary (.glb): what Blender, three.js and BIM and
///        web viewers open (src/gltf.cpp; [docs/formats.md](../../../../docs/formats.md#gltf-scenes-glb)).
///
/// One buffer in the GLB's BIN chunk; per node one mesh with one primitive (TRIANGLES, LINES or
/// POINTS), POSITION as float32 with its min/max, COLOR_0 as normalized unsigned bytes (RGBA,
/// linear, converted from voxnav's sRGB bytes as the specification requires), indices as
/// unsigned short or int (the smallest that holds them). Materials are metallic-roughness with
/// metallic 0, roughness 1; unlit ones use KHR_materials_unlit (listed in extensionsUsed, not
/// required: a viewer without it shades them). Units are metres and the axes glTF's: voxnav's
/// z-up (x east, y north) becomes y-up by (x, y, z) -> (x, z, -y), a rotation, so handedness
/// and winding are kept. Node names, the layer and extras go to each node's `extras`; the
/// legends and the scene's extras to `scenes[0].extras`.

#include <cstdint>
#include <string>
#include <vector>

#include <voxnav/core/scene.h>

namespace voxnav::io {

/// voxnav's world point (z up) in glTF's frame (y up).
[[nodiscard]] inline Eigen::Vector3f toGltfFrame(const Eigen::Vector3f& p) { return {p.x(), p.z(), -p.y()}; }

/// The scene as the bytes of a .glb file. Nodes without positions are left out.
/// Throws std::invalid_argument for a node whose colours or indices do not match its positions.
[[nodiscard]] std::vector<std::uint8_t> encodeGlb(const Scene& scene);

/// encodeGlb() written atomically to `path` (atomic_file.h).
void writeGlb(const std::string& path, const Scene& scene);

}  // namespace voxnav::io
