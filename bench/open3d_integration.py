#!/usr/bin/python3
"""Open3D's volumetric integration on the same scans voxnav carves (issue 12's peer benchmark).

Open3D (Debian's python3-open3d 0.16) integrates depth images of pinhole cameras into a
VoxelBlockGrid (a TSDF with weights, blocks of 16^3 voxels hashed on the CPU). A terrestrial
scanner's organised scan is a sphere of beams, not a pinhole image, so each scan is cut into the six
90-degree faces of a cube map around its station, each face a pinhole depth image whose pixel angle
at its centre is the scan's step (0.1 degrees: 900 x 900 pixels): every return lands in the pixel
of its direction, with its depth along the face's axis (the nearest return where two share a
pixel). That is "where it applies": what Open3D then does, per face, is the voxel-centric pass of
KinectFusion-style integration (compute the blocks in the frustum, project each of their voxels
into the image, update its TSDF and weight), the same kind of pass as voxnav's projection carver.
The results are not the same thing (a truncated signed distance near surfaces, not three classes
everywhere a beam passed), so only the times are compared, with the voxels each method touches.

Usage (the scans of `voxnav simulate` with the terrestrial scanner, or any organised binary PCDs
with a VIEWPOINT):
    /usr/bin/python3 bench/open3d_integration.py SCAN.pcd [SCAN.pcd ...] [--voxel 0.05] [--repeat 3]
Prints the cube-map preparation time (numpy, not Open3D's), the integration time (Open3D:
block coordinates and integrate, all faces of all scans) per repetition, its median, and the
blocks and voxels allocated.
"""

import argparse
import statistics
import time

import numpy as np
import open3d as o3d
import open3d.core as o3c


def read_organised_pcd(path):
    """(points (H*W, 3) float32 world, NaN for misses; width, height; position (3,), rotation 3x3)."""
    with open(path, "rb") as f:
        header = {}
        while True:
            line = f.readline().decode("ascii").strip()
            key, _, value = line.partition(" ")
            header[key] = value
            if key == "DATA":
                break
        if header["DATA"] != "binary" or header["FIELDS"].split()[:3] != ["x", "y", "z"]:
            raise SystemExit(f"{path}: expected a binary PCD with fields x y z first")
        width, height = int(header["WIDTH"]), int(header["HEIGHT"])
        fields = len(header["FIELDS"].split())
        data = np.fromfile(f, dtype=np.float32, count=width * height * fields).reshape(-1, fields)[:, :3]
    vp = [float(v) for v in header.get("VIEWPOINT", "0 0 0 1 0 0 0").split()]
    w, x, y, z = vp[3:7]
    rotation = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                         [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                         [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
    return data, width, height, np.array(vp[:3]), rotation


# The six faces: the camera's x (right), y (down) and z (forward) axes in the scanner frame.
FACES = [
    ((0, -1, 0), (0, 0, -1), (1, 0, 0)),
    ((0, 1, 0), (0, 0, -1), (-1, 0, 0)),
    ((1, 0, 0), (0, 0, -1), (0, 1, 0)),
    ((-1, 0, 0), (0, 0, -1), (0, -1, 0)),
    ((1, 0, 0), (0, 1, 0), (0, 0, 1)),
    ((1, 0, 0), (0, -1, 0), (0, 0, -1)),
]


def cube_faces(points, position, rotation, size):
    """Per face: (depth image float32 size x size, 0 where empty; intrinsic 3x3; extrinsic 4x4)."""
    valid = np.isfinite(points).all(axis=1)
    d = (points[valid].astype(np.float64) - position) @ rotation  # scanner frame
    focal = size / 2.0  # 90 degrees across
    intrinsic = np.array([[focal, 0, size / 2.0], [0, focal, size / 2.0], [0, 0, 1]])
    out = []
    for axes in FACES:
        cam = np.array(axes, dtype=np.float64)  # rows: camera x, y, z in the scanner frame
        c = d @ cam.T
        front = c[:, 2] > 0
        u = np.floor(focal * c[front, 0] / c[front, 2] + size / 2.0).astype(np.int64)
        v = np.floor(focal * c[front, 1] / c[front, 2] + size / 2.0).astype(np.int64)
        z = c[front, 2]
        inside = (u >= 0) & (u < size) & (v >= 0) & (v < size)
        u, v, z = u[inside], v[inside], z[inside]
        depth = np.full(size * size, np.inf)
        np.minimum.at(depth, v * size + u, z)
        depth[~np.isfinite(depth)] = 0.0
        # World to camera: camera axes in the world are rotation @ cam.T.
        world_axes = rotation @ cam.T
        extrinsic = np.eye(4)
        extrinsic[:3, :3] = world_axes.T
        extrinsic[:3, 3] = -world_axes.T @ position
        out.append((depth.reshape(size, size).astype(np.float32), intrinsic, extrinsic))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("scans", nargs="+")
    ap.add_argument("--voxel", type=float, default=0.05)
    ap.add_argument("--step", type=float, default=0.1, help="the scans' angular step (degrees): the faces' pixel angle")
    ap.add_argument("--depth-max", type=float, default=30.0)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--trunc", type=float, default=8.0,
                    help="the TSDF's truncation in voxels (Open3D's trunc_voxel_multiplier): only blocks within it of a "
                         "return are allocated and updated, so free space beyond it is not represented")
    ap.add_argument("--check", action="store_true",
                    help="check the cube faces: the surface Open3D extracts must lie on the scans' returns")
    a = ap.parse_args()
    size = int(round(90.0 / a.step))
    t0 = time.perf_counter()
    faces, beams, returns = [], 0, []
    for path in a.scans:
        points, width, height, position, rotation = read_organised_pcd(path)
        beams += width * height
        if a.check:
            returns.append(points[np.isfinite(points).all(axis=1)])
        faces += cube_faces(points, position, rotation, size)
    prep = time.perf_counter() - t0
    print(f"{len(a.scans)} scans, {beams} beams, {len(faces)} cube faces of {size} x {size}: prepared in {prep:.2f} s (numpy)")
    device = o3c.Device("CPU:0")
    tensors = [(o3d.t.geometry.Image(o3c.Tensor(depth)), o3c.Tensor(k, o3c.float64), o3c.Tensor(e, o3c.float64))
               for depth, k, e in faces]
    times = []
    vbg = None
    for _ in range(a.repeat):
        del vbg  # one grid at a time
        vbg = o3d.t.geometry.VoxelBlockGrid(attr_names=("tsdf", "weight"), attr_dtypes=(o3c.float32, o3c.float32),
                                            attr_channels=((1), (1)), voxel_size=a.voxel, block_resolution=16,
                                            block_count=20000, device=device)
        t = time.perf_counter()
        for depth, k, e in tensors:
            blocks = vbg.compute_unique_block_coordinates(depth, k, e, depth_scale=1.0, depth_max=a.depth_max,
                                                          trunc_voxel_multiplier=a.trunc)
            vbg.integrate(blocks, depth, k, e, depth_scale=1.0, depth_max=a.depth_max, trunc_voxel_multiplier=a.trunc)
        times.append(time.perf_counter() - t)
        print(f"  integration {times[-1]:.3f} s")
    allocated = vbg.hashmap().size()
    print(f"integration median {statistics.median(times):.3f} s ({beams / statistics.median(times) / 1e6:.1f} M beams/s); "
          f"{allocated} blocks of 16^3 = {allocated * 4096} voxels allocated; threads: Open3D's own")
    if a.check:
        surface = vbg.extract_point_cloud(weight_threshold=0.5).to_legacy()
        scans = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(np.concatenate(returns)[::20].astype(np.float64)))
        dist = np.asarray(surface.compute_point_cloud_distance(scans))
        print(f"check: {len(dist)} surface points, distance to the nearest return: median {np.median(dist):.4f} m, "
              f"95 % {np.quantile(dist, 0.95):.4f} m (voxel {a.voxel} m)")


if __name__ == "__main__":
    main()
