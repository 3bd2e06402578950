#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <map>
#include <memory>
#include <random>
#include <stdexcept>
#include <vector>

#include <voxnav/core/column_runs.h>
#include <voxnav/navigation/connected_components.h>

#include "reference.h"

using namespace voxnav;
using voxnav::reference::referenceComponents;
using voxnav::reference::samePartition;

namespace {

using Mask = DenseGrid<std::uint8_t>;
using Labels = DenseGrid<std::uint32_t>;

constexpr Connectivity kAllConnectivities[] = {Connectivity::Face6, Connectivity::Edge18, Connectivity::Vertex26};

Mask emptyMask(int nx, int ny, int nz) { return Mask(GridGeometry({nx, ny, nz}, {0, 0, 0}, 0.05), 0); }

/// Number of components of a mask by labelComponents.
std::size_t componentCount(const Mask& m, Connectivity c) {
  Labels labels;
  return labelComponents(m, c, labels).size();
}

/// The mask's voxels as vertical runs (every maximal run of set voxels of a column).
ColumnRuns runsOf(const Mask& m) {
  ColumnRuns runs(m.geometry());
  const Eigen::Vector3i d = m.dims();
  for (int y = 0; y < d.y(); ++y) {
    for (int x = 0; x < d.x(); ++x) {
      int z = 0;
      while (z < d.z()) {
        if (m.at(x, y, z) == 0) {
          ++z;
          continue;
        }
        const int z0 = z;
        while (z < d.z() && m.at(x, y, z) != 0) ++z;
        runs.append(x, y, z0, z);
      }
    }
  }
  runs.finish();
  return runs;
}

/// A dense label grid from run labels: every voxel of run r gets runLabel[r].
Labels denseRunLabels(const ColumnRuns& runs, const std::vector<std::uint32_t>& runLabel) {
  Labels out(runs.geometry(), 0u);
  runs.forEachRun([&](int x, int y, const ColumnRuns::Run& run) {
    const auto r = static_cast<std::size_t>(&run - runs.runs().data());
    for (int z = run.z0; z < run.z1; ++z) out.at(x, y, z) = runLabel[r];
  });
  return out;
}

/// A sparse random mask made of vertical runs: each column has 0..3 runs of random lengths.
Mask randomRunMask(unsigned seed, int nx, int ny, int nz) {
  std::mt19937 rng(seed);
  Mask m = emptyMask(nx, ny, nz);
  std::uniform_int_distribution<int> runsPerColumn(0, 3), zPick(0, nz - 1), len(1, 5);
  std::bernoulli_distribution empty(0.55);
  for (int y = 0; y < ny; ++y) {
    for (int x = 0; x < nx; ++x) {
      if (empty(rng)) continue;
      const int n = runsPerColumn(rng);
      for (int k = 0; k < n; ++k) {
        const int z0 = zPick(rng);
        for (int z = z0; z < std::min(nz, z0 + len(rng)); ++z) m.at(x, y, z) = 1;
      }
    }
  }
  return m;
}

/// A random mask of independent voxels, set with probability p.
Mask randomVoxelMask(unsigned seed, int nx, int ny, int nz, double p) {
  std::mt19937 rng(seed);
  std::bernoulli_distribution set(p);
  Mask m = emptyMask(nx, ny, nz);
  for (std::size_t i = 0; i < m.size(); ++i) m[i] = set(rng) ? 1 : 0;
  return m;
}

/// Sizes of the components of a label grid, indexed by label - 1.
std::vector<std::size_t> sizesOf(const Labels& labels, std::size_t k) {
  std::vector<std::size_t> sizes(k, 0);
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (labels[i] != 0) ++sizes.at(labels[i] - 1);
  }
  return sizes;
}

/// Checks the documented label order: labels 1..K by decreasing size, equal sizes by their first
/// voxel (smallest linear index).
void expectDocumentedOrder(const Labels& labels, const std::vector<std::size_t>& sizes) {
  const std::size_t none = std::numeric_limits<std::size_t>::max();
  std::vector<std::size_t> first(sizes.size(), none);
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (labels[i] == 0) continue;
    ASSERT_LE(labels[i], sizes.size());
    if (first[labels[i] - 1] == none) first[labels[i] - 1] = i;
  }
  EXPECT_EQ(sizesOf(labels, sizes.size()), sizes);
  for (std::size_t k = 1; k < sizes.size(); ++k) {
    ASSERT_GE(sizes[k - 1], sizes[k]) << "label " << k + 1;
    if (sizes[k - 1] == sizes[k]) {
      EXPECT_LT(first[k - 1], first[k]) << "labels " << k << " and " << k + 1 << " have size " << sizes[k];
    }
  }
}

}  // namespace

TEST(ConnectedComponents, VoxelsSharingAFaceAreOneComponentInEveryConnectivity) {
  Mask m = emptyMask(4, 4, 4);
  m.at(1, 1, 1) = 1;
  m.at(1, 1, 2) = 1;
  for (Connectivity c : kAllConnectivities) EXPECT_EQ(componentCount(m, c), 1u);
}

TEST(ConnectedComponents, VoxelsSharingOnlyAnEdgeAreOneComponentWithEighteenAndTwentySix) {
  // Three orientations of the shared edge: along z, along x, along y.
  const std::vector<Eigen::Vector3i> seconds = {{2, 2, 1}, {1, 2, 2}, {2, 1, 2}};
  for (const Eigen::Vector3i& s : seconds) {
    Mask m = emptyMask(4, 4, 4);
    m.at(1, 1, 1) = 1;
    m.at(s) = 1;
    EXPECT_EQ(componentCount(m, Connectivity::Face6), 2u) << s.transpose();
    EXPECT_EQ(componentCount(m, Connectivity::Edge18), 1u) << s.transpose();
    EXPECT_EQ(componentCount(m, Connectivity::Vertex26), 1u) << s.transpose();
  }
}

TEST(ConnectedComponents, VoxelsSharingOnlyACornerAreOneComponentOnlyWithTwentySix) {
  // All four body diagonals (the others are their mirror images).
  const std::vector<Eigen::Vector3i> seconds = {{2, 2, 2}, {0, 2, 2}, {2, 0, 2}, {0, 0, 2}};
  for (const Eigen::Vector3i& s : seconds) {
    Mask m = emptyMask(3, 3, 3);
    m.at(1, 1, 1) = 1;
    m.at(s) = 1;
    EXPECT_EQ(componentCount(m, Connectivity::Face6), 2u) << s.transpose();
    EXPECT_EQ(componentCount(m, Connectivity::Edge18), 2u) << s.transpose();
    EXPECT_EQ(componentCount(m, Connectivity::Vertex26), 1u) << s.transpose();
  }
}

TEST(ConnectedComponents, VoxelsTwoApartAreNeverConnected) {
  Mask m = emptyMask(5, 5, 5);
  m.at(0, 0, 0) = 1;
  m.at(2, 2, 2) = 1;
  m.at(4, 0, 0) = 1;
  for (Connectivity c : kAllConnectivities) EXPECT_EQ(componentCount(m, c), 3u);
}

TEST(ConnectedComponents, EmptyMaskHasNoComponents) {
  const Mask m = emptyMask(3, 3, 3);
  Labels labels;
  EXPECT_TRUE(labelComponents(m, Connectivity::Vertex26, labels).empty());
  EXPECT_EQ(labels.geometry(), m.geometry());
  EXPECT_EQ(labels.count(0u), 27u);
}

TEST(ConnectedComponents, LabelsAreOrderedByDecreasingSizeThenFirstVoxel) {
  // Components (6-connected): A = 2 voxels at the far corner (linear index large), B = 3 voxels,
  // C = 2 voxels at the origin, D = 1 voxel. Expected: B (3) = 1, C (2, first index 0) = 2,
  // A (2) = 3, D (1) = 4.
  Mask m = emptyMask(6, 6, 6);
  m.at(5, 5, 5) = m.at(4, 5, 5) = 1;                  // A
  m.at(0, 3, 2) = m.at(1, 3, 2) = m.at(2, 3, 2) = 1;  // B
  m.at(0, 0, 0) = m.at(0, 1, 0) = 1;                  // C
  m.at(5, 0, 3) = 1;                                  // D
  Labels labels;
  const auto sizes = labelComponents(m, Connectivity::Face6, labels);
  EXPECT_EQ(sizes, (std::vector<std::size_t>{3, 2, 2, 1}));
  EXPECT_EQ(labels.at(1, 3, 2), 1u);
  EXPECT_EQ(labels.at(0, 1, 0), 2u);
  EXPECT_EQ(labels.at(4, 5, 5), 3u);
  EXPECT_EQ(labels.at(5, 0, 3), 4u);
  EXPECT_EQ(labels.at(1, 1, 1), 0u);
  expectDocumentedOrder(labels, sizes);
}

TEST(ConnectedComponents, DenseLabelsAgreeWithFloodFillOnRandomMasks) {
  int seeds = 0;
  for (unsigned seed = 1; seed <= 12; ++seed) {
    for (double p : {0.15, 0.3, 0.5}) {
      const Mask m = randomVoxelMask(seed, 17, 13, 11, p);
      for (Connectivity c : kAllConnectivities) {
        Labels labels;
        const auto sizes = labelComponents(m, c, labels);
        std::vector<std::size_t> refSizes;
        const Labels ref = referenceComponents(m, c, &refSizes);
        ASSERT_EQ(sizes.size(), refSizes.size()) << "seed " << seed << " p " << p << " conn " << static_cast<int>(c);
        EXPECT_TRUE(samePartition(labels, ref)) << "seed " << seed << " p " << p << " conn " << static_cast<int>(c);
        std::sort(refSizes.begin(), refSizes.end(), std::greater<>());
        EXPECT_EQ(sizes, refSizes);
        expectDocumentedOrder(labels, sizes);
        ++seeds;
      }
    }
  }
  EXPECT_EQ(seeds, 12 * 3 * 3);
}

TEST(ConnectedComponents, RunLabelsAgreeWithDenseLabelsOnRandomRunMasks) {
  std::size_t multiRun = 0;
  for (unsigned seed = 1; seed <= 40; ++seed) {
    const Mask m = randomRunMask(seed, 30, 30, 20);
    const ColumnRuns runs = runsOf(m);
    ASSERT_EQ(runs.voxelCount(), m.count(1));
    for (Connectivity c : kAllConnectivities) {
      Labels dense;
      const auto sizes = labelComponents(m, c, dense);
      std::vector<std::uint32_t> runLabel;
      const auto runSizes = labelRunComponents(runs, c, runLabel);
      ASSERT_EQ(runLabel.size(), runs.runCount());
      EXPECT_EQ(runSizes, sizes) << "seed " << seed << " conn " << static_cast<int>(c);
      EXPECT_TRUE(samePartition(denseRunLabels(runs, runLabel), dense)) << "seed " << seed << " conn " << static_cast<int>(c);
      // Sizes are voxel counts of the labelled runs.
      EXPECT_EQ(sizesOf(denseRunLabels(runs, runLabel), runSizes.size()), runSizes);
      if (sizes.size() > 1) ++multiRun;
    }
  }
  EXPECT_GT(multiRun, 100u);  // the worlds are not trivially one component
}

TEST(ConnectedComponents, RunLabelsDistinguishTheThreeConnectivities) {
  // Column (0,0): z 0..2; column (1,0): z 3..4 (edge contact at z 2|3); column (2,1): z 5 (corner
  // contact with (1,0,4)); column (3,3): z 0..9 (isolated).
  Mask m = emptyMask(4, 4, 10);
  for (int z = 0; z < 3; ++z) m.at(0, 0, z) = 1;
  for (int z = 3; z < 5; ++z) m.at(1, 0, z) = 1;
  m.at(2, 1, 5) = 1;
  for (int z = 0; z < 10; ++z) m.at(3, 3, z) = 1;
  const ColumnRuns runs = runsOf(m);
  std::vector<std::uint32_t> runLabel;
  EXPECT_EQ(labelRunComponents(runs, Connectivity::Face6, runLabel), (std::vector<std::size_t>{10, 3, 2, 1}));
  EXPECT_EQ(labelRunComponents(runs, Connectivity::Edge18, runLabel), (std::vector<std::size_t>{10, 5, 1}));
  EXPECT_EQ(labelRunComponents(runs, Connectivity::Vertex26, runLabel), (std::vector<std::size_t>{10, 6}));
}

TEST(ConnectedComponents, RunLabelsFollowTheDocumentedOrder) {
  // connected_components.h: "equal sizes are ordered by their first voxel (smallest linear index,
  // x fastest)". Two single-voxel components: A at (3,3,0) (linear index 15) and B at (0,0,2)
  // (linear index 32). A comes first in linear order, B first in column order.
  Mask m = emptyMask(4, 4, 3);
  m.at(3, 3, 0) = 1;
  m.at(0, 0, 2) = 1;
  Labels dense;
  labelComponents(m, Connectivity::Face6, dense);
  EXPECT_EQ(dense.at(3, 3, 0), 1u);
  EXPECT_EQ(dense.at(0, 0, 2), 2u);
  const ColumnRuns runs = runsOf(m);
  std::vector<std::uint32_t> runLabel;
  const auto sizes = labelRunComponents(runs, Connectivity::Face6, runLabel);
  const Labels fromRuns = denseRunLabels(runs, runLabel);
  EXPECT_EQ(fromRuns.at(3, 3, 0), 1u) << "labelRunComponents orders equal sizes by column, not by linear index";
  EXPECT_EQ(fromRuns.at(0, 0, 2), 2u);
  expectDocumentedOrder(fromRuns, sizes);
}

TEST(ConnectedComponents, OperatorLabelsItsInputGridAndRequiresOne) {
  ConnectedComponents cc;
  Labels labels;
  EXPECT_THROW(cc.compute(labels), std::logic_error);
  auto m = std::make_shared<Mask>(emptyMask(4, 4, 4));
  m->at(0, 0, 0) = 1;
  m->at(1, 1, 0) = 1;
  cc.setInputGrid(m);
  cc.setConnectivity(Connectivity::Face6);
  cc.compute(labels);
  EXPECT_EQ(cc.sizes(), (std::vector<std::size_t>{1, 1}));
  cc.setConnectivity(Connectivity::Edge18);
  cc.compute(labels);
  EXPECT_EQ(cc.sizes(), (std::vector<std::size_t>{2}));
  EXPECT_EQ(labels.at(1, 1, 0), 1u);
}

TEST(ReferenceSamePartition, DetectsMergedSplitAndMovedComponents) {
  // The partition check of reference.h must be able to fail, or the agreement tests above prove nothing.
  Labels a(GridGeometry({4, 1, 1}, {0, 0, 0}, 0.05), 0u);
  a[0] = 1;
  a[1] = 1;
  a[2] = 2;
  Labels renumbered = a.clone();
  renumbered[0] = renumbered[1] = 7;
  renumbered[2] = 3;
  EXPECT_TRUE(samePartition(a, renumbered));
  Labels merged = a.clone();
  merged[2] = 1;
  EXPECT_FALSE(samePartition(a, merged));
  EXPECT_FALSE(samePartition(merged, a));  // split
  Labels moved = a.clone();
  moved[2] = 0;
  moved[3] = 2;
  EXPECT_FALSE(samePartition(a, moved));
}

TEST(ConnectedComponents, BadParameterNamesClassAndParameter) {
  ConnectedComponents cc;
  const Mask mask = emptyMask(4, 4, 4);
  cc.setInputGrid(mask);  // borrowed
  cc.setConnectivity(static_cast<Connectivity>(7));
  Labels labels;
  try {
    cc.compute(labels);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "ConnectedComponents: parameter 'connectivity' must be 6, 18 or 26, got 7");
  }
}

TEST(ConnectedComponents, ComputeOverwritesItsOutput) {
  auto m = std::make_shared<Mask>(emptyMask(4, 4, 4));
  m->at(0, 0, 0) = 1;
  m->at(2, 2, 2) = 1;
  ConnectedComponents cc;
  cc.setInputGrid(m);
  Labels once, twice;
  cc.compute(once);
  cc.compute(twice);
  cc.compute(twice);
  ASSERT_EQ(once.size(), twice.size());
  EXPECT_TRUE(std::equal(once.data(), once.data() + once.size(), twice.data()));
  EXPECT_EQ(cc.sizes().size(), 2u);
}
