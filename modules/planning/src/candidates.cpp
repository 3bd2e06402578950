// Candidate stations on the navigable floor (candidates.h).
//
// For each lattice point the voxel column under it is looked up in the navigable space's runs; each
// navigable floor voxel in it is a floor spot. The headroom test walks the column from the voxel
// above the floor to the scanner's voxel; the clearance test looks at the disk of voxels whose
// centres lie within `clearance` of the axis over the same heights. Both are O(column height *
// disk) per spot. With a count, 33 spacings around sqrt(area / N) are tried (below).

#include <voxnav/planning/candidates.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace voxnav {
namespace {

[[noreturn]] void badCandidates(const std::string& m) { throw std::invalid_argument("generateCandidates: " + m); }

void generateAt(const VoxelModel& model, const NavigableSpaceResult& space, const CandidateOptions& o, double spacing,
                CandidateSet& out) {
  out = CandidateSet{};
  out.spacing = spacing;
  const GridGeometry& g = model.geometry();
  const double s = g.voxelSize;
  const int nx = g.dims.x(), ny = g.dims.y(), nz = g.dims.z();
  const int li = std::max(1, static_cast<int>(std::floor(nx * s / spacing)));
  const int lj = std::max(1, static_cast<int>(std::floor(ny * s / spacing)));
  // The lattice is centred on the footprint: the margins left and right are equal.
  const double mx = 0.5 * (nx * s - (li - 1) * spacing), my = 0.5 * (ny * s - (lj - 1) * spacing);
  const int rc = static_cast<int>(std::floor(o.clearance / s + 0.5));
  const double c2 = o.clearance * o.clearance;
  for (int j = 0; j < lj; ++j) {
    for (int i = 0; i < li; ++i) {
      ++out.latticePoints;
      const double wx = g.origin.x() + mx + i * spacing, wy = g.origin.y() + my + j * spacing;
      const int x = static_cast<int>(std::floor((wx - g.origin.x()) / s));
      const int y = static_cast<int>(std::floor((wy - g.origin.y()) / s));
      if (x < 0 || y < 0 || x >= nx || y >= ny) continue;
      const auto& runs = space.space.runs();
      for (std::uint32_t r = space.space.columnBegin(x, y); r < space.space.columnEnd(x, y); ++r) {
        for (int z = runs[r].z0; z < runs[r].z1; ++z) {
          const std::uint32_t idx = runs[r].first + static_cast<std::uint32_t>(z - runs[r].z0);
          if (space.kind[idx] != static_cast<std::uint8_t>(NavLabel::Floor)) continue;
          ++out.floorSpots;
          // The scanner stands at the centre of the voxel layer holding floor top + height, never
          // on a lattice plane: there the horizontal beams would run along voxel faces, and which
          // side of a face a beam carves (a floor's top layer or the air above) would be decided by
          // the rounding of its coordinates, not by the geometry.
          const double floorTop = g.origin.z() + (z + 1) * s;
          const int zs = static_cast<int>(std::floor((floorTop + o.scannerHeight - g.origin.z()) / s + 1e-9));
          const Eigen::Vector3d p(g.center({x, y, z}).x(), g.center({x, y, z}).y(), g.origin.z() + (zs + 0.5) * s);
          bool headroom = true;
          for (int zz = z + 1; zz <= zs && headroom; ++zz) {
            if (zz >= nz) break;  // outside the grid is air
            if (model.at(x, y, zz) != kAir) headroom = false;
          }
          if (!headroom) {
            ++out.droppedHeadroom;
            continue;
          }
          const int zc = z + 1 + static_cast<int>(std::floor(o.clearanceFrom / s + 1e-9));
          bool clear = true;
          for (int dy = -rc; dy <= rc && clear; ++dy) {
            for (int dx = -rc; dx <= rc && clear; ++dx) {
              if ((dx * dx + dy * dy) * s * s > c2 + 1e-12) continue;
              const int xx = x + dx, yy = y + dy;
              if (xx < 0 || yy < 0 || xx >= nx || yy >= ny) continue;
              for (int zz = zc; zz <= std::min(zs, nz - 1); ++zz) {
                if (model.at(xx, yy, zz) != kAir) {
                  clear = false;
                  break;
                }
              }
            }
          }
          if (!clear) {
            ++out.droppedClearance;
            continue;
          }
          Station st;
          char name[32];
          std::snprintf(name, sizeof name, "c%04zu", out.stations.size() + 1);
          st.name = name;
          st.pose.position = p;
          out.stations.push_back(st);
          out.floorVoxel.emplace_back(x, y, z);
        }
      }
    }
  }
}

}  // namespace

void generateCandidates(const VoxelModel& model, const NavigableSpaceResult& space, const CandidateOptions& o,
                        CandidateSet& out) {
  if (model.geometry() != space.geometry) badCandidates("the navigable space belongs to another grid");
  if (!(o.scannerHeight > 0.0) || !std::isfinite(o.scannerHeight)) badCandidates("scanner height must be > 0 m");
  if (!(o.clearance >= 0.0) || !std::isfinite(o.clearance)) badCandidates("clearance must be >= 0 m");
  if (!(o.clearanceFrom >= 0.0) || !std::isfinite(o.clearanceFrom)) badCandidates("clearance height must be >= 0 m");
  if (o.spacing > 0.0) {
    if (!std::isfinite(o.spacing)) badCandidates("spacing must be finite");
    generateAt(model, space, o, o.spacing, out);
    return;
  }
  if (o.count == 0) badCandidates("set a spacing or a count");
  const double area = space.floorArea();
  if (area <= 0.0) {
    out = CandidateSet{};
    return;
  }
  // The count is not monotonic in the spacing (lattice points fall on or off the floor as the
  // lattice shifts), so spacings from S0 / 2 to 2 S0 (S0 = sqrt(area / N)) are tried in 32
  // geometric steps and the closest count wins (ties: the larger spacing, fewer near-duplicates).
  const double s0 = std::sqrt(area / static_cast<double>(o.count));
  CandidateSet best;
  bool have = false;
  const auto diff = [&](const CandidateSet& c) {
    return std::abs(static_cast<double>(c.stations.size()) - static_cast<double>(o.count));
  };
  for (int k = 0; k <= 32; ++k) {
    const double spacing = s0 * std::pow(2.0, 1.0 - k / 16.0);  // 2 S0 down to S0 / 2
    if (spacing < model.geometry().voxelSize) break;
    CandidateSet cur;
    generateAt(model, space, o, spacing, cur);
    if (!have || diff(cur) < diff(best)) {
      best = std::move(cur);
      have = true;
    }
    if (diff(best) == 0.0) break;
  }
  out = std::move(best);
}

void CandidateGenerator::validate() const {
  if (!model_) fail("no input model; call setInputModel() first");
  if (!space_) fail("no input navigable space; call setInputSpace() first");
  if (options_.spacing > 0.0) {
    if (!std::isfinite(options_.spacing)) badParameter("spacing", "must be finite, got " + number(options_.spacing));
  } else if (options_.count == 0) {
    badParameter("spacing", "must be > 0 m (or set a count > 0), got " + number(options_.spacing));
  }
  if (!(options_.scannerHeight > 0.0) || !std::isfinite(options_.scannerHeight)) {
    badParameter("scannerHeight", "must be > 0 m, got " + number(options_.scannerHeight));
  }
  if (!(options_.clearance >= 0.0) || !std::isfinite(options_.clearance)) {
    badParameter("clearance", "must be >= 0 m, got " + number(options_.clearance));
  }
  if (!(options_.clearanceFrom >= 0.0) || !std::isfinite(options_.clearanceFrom)) {
    badParameter("clearanceFrom", "must be >= 0 m, got " + number(options_.clearanceFrom));
  }
  if (model_->geometry() != space_->geometry) badParameter("space", "belongs to another grid than the model");
}

void CandidateGenerator::compute(CandidateSet& out) const {
  validate();
  generateCandidates(*model_, *space_, options_, out);
}

}  // namespace voxnav
