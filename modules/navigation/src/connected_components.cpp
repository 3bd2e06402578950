/// \file connected_components.cpp
/// \brief Connected-component labelling with union-find, on dense masks and on vertical runs.
///
/// Dense: one raster pass visits every set voxel and unites it with its already-visited
/// neighbours (the "backward" half of the 6/18/26 neighbourhood: 3, 9 or 13 offsets), then a
/// second pass resolves roots. Runs: the same over runs instead of voxels; two runs in
/// neighbouring columns touch when their z intervals overlap (face) or overlap after growing one
/// by a voxel (edge/corner), found by a merge of the two columns' sorted runs. Labels are then
/// renumbered by decreasing size, ties by first voxel in x-fastest linear order, so they do not
/// depend on the traversal and the dense and run labellings of one set give the same labels.
/// Union-find uses path halving and union by index, O(n alpha(n)).
/// Reference: Wu, Otoo, Suzuki, "Optimizing two-pass connected-component labeling", 2009.

#include <voxnav/navigation/connected_components.h>

#include <algorithm>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace voxnav {
namespace {

struct UnionFind {
  std::vector<std::uint32_t> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  std::uint32_t find(std::uint32_t a) {
    while (parent[a] != a) {
      parent[a] = parent[parent[a]];
      a = parent[a];
    }
    return a;
  }
  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (a < b) parent[b] = a;  // the root is the smallest index: first voxel / run in order
    else parent[a] = b;
  }
};

/// Renumbers roots 1..K by decreasing size, ties by the smallest `orderOf(i)` over the component's
/// elements (its first voxel in x-fastest linear order). `sizeOf(i)` is the weight of element i;
/// returns the sizes and writes the label of every element.
template <typename SizeOf, typename OrderOf>
std::vector<std::size_t> renumber(UnionFind& uf, std::size_t n, SizeOf sizeOf, OrderOf orderOf,
                                  std::vector<std::uint32_t>& label) {
  std::vector<std::size_t> rootSize(n, 0);
  std::vector<std::uint64_t> rootFirst(n, std::numeric_limits<std::uint64_t>::max());
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t r = uf.find(static_cast<std::uint32_t>(i));
    rootSize[r] += sizeOf(i);
    rootFirst[r] = std::min<std::uint64_t>(rootFirst[r], orderOf(i));
  }
  std::vector<std::uint32_t> roots;
  for (std::size_t i = 0; i < n; ++i) {
    if (uf.parent[i] == i) roots.push_back(static_cast<std::uint32_t>(i));
  }
  std::sort(roots.begin(), roots.end(), [&](std::uint32_t a, std::uint32_t b) {
    return rootSize[a] != rootSize[b] ? rootSize[a] > rootSize[b] : rootFirst[a] < rootFirst[b];
  });
  std::vector<std::uint32_t> rootLabel(n, 0);
  std::vector<std::size_t> sizes;
  for (std::size_t k = 0; k < roots.size(); ++k) {
    rootLabel[roots[k]] = static_cast<std::uint32_t>(k + 1);
    sizes.push_back(rootSize[roots[k]]);
  }
  label.resize(n);
  for (std::size_t i = 0; i < n; ++i) label[i] = rootLabel[uf.find(static_cast<std::uint32_t>(i))];
  return sizes;
}

/// The backward neighbour offsets (visited earlier in x-fastest order) of a connectivity.
std::vector<Eigen::Vector3i> backwardOffsets(Connectivity conn) {
  std::vector<Eigen::Vector3i> out;
  for (int dz = -1; dz <= 0; ++dz) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (dz == 0 && (dy > 0 || (dy == 0 && dx >= 0))) continue;  // not earlier
        const int n = std::abs(dx) + std::abs(dy) + std::abs(dz);
        if (conn == Connectivity::Face6 && n > 1) continue;
        if (conn == Connectivity::Edge18 && n > 2) continue;
        out.emplace_back(dx, dy, dz);
      }
    }
  }
  return out;
}

}  // namespace

std::vector<std::size_t> labelComponents(const DenseGrid<std::uint8_t>& mask, Connectivity conn,
                                         DenseGrid<std::uint32_t>& labels) {
  const GridGeometry& g = mask.geometry();
  // Compact index of every set voxel, in raster order.
  labels = DenseGrid<std::uint32_t>(g, 0u);
  std::uint32_t n = 0;
  for (std::size_t i = 0; i < mask.size(); ++i) {
    if (mask[i] != 0) {
      if (n == std::numeric_limits<std::uint32_t>::max()) throw std::length_error("labelComponents: too many voxels");
      labels[i] = ++n;  // 1-based compact index for now
    }
  }
  UnionFind uf(n);
  const auto offsets = backwardOffsets(conn);
  for (int z = 0; z < g.dims.z(); ++z) {
    for (int y = 0; y < g.dims.y(); ++y) {
      for (int x = 0; x < g.dims.x(); ++x) {
        const std::uint32_t a = labels.at(x, y, z);
        if (a == 0) continue;
        for (const auto& o : offsets) {
          const int nx = x + o.x(), ny = y + o.y(), nz = z + o.z();
          if (!g.contains(nx, ny, nz)) continue;
          const std::uint32_t b = labels.at(nx, ny, nz);
          if (b != 0) uf.unite(a - 1, b - 1);
        }
      }
    }
  }
  std::vector<std::uint32_t> label;
  // Compact indices follow the raster order, so the smallest index of a component is its first voxel.
  const auto sizes = renumber(uf, n, [](std::size_t) { return std::size_t{1}; }, [](std::size_t i) { return std::uint64_t{i}; }, label);
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (labels[i] != 0) labels[i] = label[labels[i] - 1];
  }
  return sizes;
}

std::vector<std::size_t> labelRunComponents(const ColumnRuns& set, Connectivity conn, std::vector<std::uint32_t>& runLabel) {
  const auto& runs = set.runs();
  const int nx = set.geometry().dims.x(), ny = set.geometry().dims.y();
  UnionFind uf(runs.size());
  // Columns visited earlier: (x-1,y) and the row below; diagonal ones only beyond Face6.
  struct Nb {
    int dx, dy;
    bool diagonal;
  };
  const Nb nbs[] = {{-1, 0, false}, {0, -1, false}, {-1, -1, true}, {1, -1, true}};
  const bool grow = conn != Connectivity::Face6;  // edge/corner contact: intervals one voxel apart touch
  for (int y = 0; y < ny; ++y) {
    for (int x = 0; x < nx; ++x) {
      const std::uint32_t b0 = set.columnBegin(x, y), b1 = set.columnEnd(x, y);
      if (b0 == b1) continue;
      for (std::uint32_t r = b0 + 1; r < b1; ++r) {  // touching runs of one column (merged by ColumnRuns, kept for safety)
        if (runs[r].z0 == runs[r - 1].z1) uf.unite(r - 1, r);
      }
      for (const Nb& nb : nbs) {
        if (nb.diagonal && conn == Connectivity::Face6) continue;
        const int cx = x + nb.dx, cy = y + nb.dy;
        if (cx < 0 || cy < 0 || cx >= nx || cy >= ny) continue;
        // Face-diagonal columns touch along an edge (Edge18) only when z overlaps; Vertex26 also at corners.
        const int slack = nb.diagonal ? (conn == Connectivity::Vertex26 ? 1 : 0) : (grow ? 1 : 0);
        std::uint32_t i = b0, j = set.columnBegin(cx, cy);
        const std::uint32_t je = set.columnEnd(cx, cy);
        while (i < b1 && j < je) {
          const auto& a = runs[i];
          const auto& b = runs[j];
          if (a.z0 < b.z1 + slack && b.z0 < a.z1 + slack) uf.unite(i, j);
          if (a.z1 < b.z1) ++i;
          else ++j;
        }
      }
    }
  }
  // A run's first voxel in linear order is its bottom voxel: x + nx * (y + ny * z0).
  std::vector<std::uint64_t> runFirst(runs.size());
  set.forEachRun([&](int x, int y, const ColumnRuns::Run& run) {
    runFirst[static_cast<std::size_t>(&run - runs.data())] = set.geometry().index(x, y, run.z0);
  });
  return renumber(
      uf, runs.size(), [&](std::size_t r) { return static_cast<std::size_t>(runs[r].z1 - runs[r].z0); },
      [&](std::size_t r) { return runFirst[r]; }, runLabel);
}

void ConnectedComponents::validate() const {
  validateInput();
  if (conn_ != Connectivity::Face6 && conn_ != Connectivity::Edge18 && conn_ != Connectivity::Vertex26) {
    badParameter("connectivity", "must be 6, 18 or 26, got " + std::to_string(static_cast<int>(conn_)));
  }
}

void ConnectedComponents::compute(DenseGrid<std::uint32_t>& labels) {
  validate();
  sizes_ = labelComponents(resolveInput(), conn_, labels);
}

}  // namespace voxnav
