// ScanSimulator: simulated terrestrial laser scans (the paper's section 4).
//
// What: from a station (a pose), every beam (row, column) of the scanner is cast into a ray
// scene: direction = orientation * scanner.direction(row, column), segment [minRange, maxRange].
// Its range is the hit distance plus Gaussian noise; a beam without a hit, or whose noisy range
// falls outside [minRange, maxRange], has no return (NaN), "disappears into infinity and remains
// undefined in the range image; [it generates] no points in the point cloud". The outputs are
// the range image, the organised cloud origin + range * direction (world frame), and on request
// the surface normals and the angles of incidence.
//
// How: the sines and cosines of the rows' elevations and the columns' azimuths are tabulated
// once (the same expressions as ScannerModel::direction, so the directions are identical), and
// the beams are processed in blocks of whole rows that threads take in turn (parallel.h); each
// block builds its directions, casts them with the scene on the calling thread and turns the hits
// into ranges and points. Noise is drawn per beam from a counter-based generator: the beam's
// index i = row * columns + column gives the pair p = i / 2, which is hashed with the seed
// (SplitMix64's finaliser, a bijection of 64-bit words) into two 53-bit uniforms u1 in (0, 1],
// u2 in [0, 1); the Box-Muller transform gives sqrt(-2 ln u1) cos(2 pi u2) to the even beam and
// the sine to the odd one (one logarithm for two beams: at 2 mm noise on 6.48 M beams the
// transcendental functions cost about as much as the rays). Nothing depends on which thread
// handles a beam or in what order, so the output is the same bit for bit for any thread count.
//
// Cost: O(beams) plus the scene's ray cost; memory 12 bytes per beam for the points, 4 for the
// ranges (and 16 more with normals), plus one block of directions per thread.
//
// References: G. E. P. Box and M. E. Muller, "A note on the generation of random normal
// deviates", Ann. Math. Statist. 29(2), 1958. J. K. Salmon, M. A. Moraes, R. O. Dror, D. E. Shaw,
// "Parallel random numbers: as easy as 1, 2, 3", SC 2011 (counter-based generators). G. Steele,
// D. Lea, C. Flood, "Fast splittable pseudorandom number generators", OOPSLA 2014 (SplitMix64).

#include <voxnav/core/memory.h>
#include <voxnav/simulation/scan_simulator.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <voxnav/core/parallel.h>
#include <voxnav/sensor/scanner_angles.h>

namespace voxnav {

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

inline std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/// Standard normal deviates for beams i = 2p and 2p + 1 of a scan: pair p is hashed with the
/// scan's key into two 53-bit uniforms, u1 in (0, 1] and u2 in [0, 1), and the Box-Muller
/// transform gives R cos(theta) to the even beam and R sin(theta) to the odd one.
inline void gaussianPair(std::uint64_t key, std::uint64_t pair, double& even, double& odd) {
  const std::uint64_t a = mix64(key + 2 * pair * 0x9E3779B97F4A7C15ull);
  const std::uint64_t b = mix64(key + (2 * pair + 1) * 0x9E3779B97F4A7C15ull);
  const double u1 = (static_cast<double>(a >> 11) + 1.0) * 0x1.0p-53;  // (0, 1]
  const double u2 = static_cast<double>(b >> 11) * 0x1.0p-53;          // [0, 1)
  const double radius = std::sqrt(-2.0 * std::log(u1)), theta = 2.0 * detail::kPi * u2;
  even = radius * std::cos(theta);
  odd = radius * std::sin(theta);
}

/// The deviates of beams [first, first + count) into z: each pair computed once; a pair cut by
/// the block's ends is computed whole and half used, so every beam gets the same value whichever
/// block (and thread) handles it.
void gaussians(std::uint64_t key, std::size_t first, std::size_t count, std::vector<double>& z) {
  z.resize(count);
  const std::size_t end = first + count;
  for (std::size_t p = first / 2; 2 * p < end; ++p) {
    double even = 0, odd = 0;
    gaussianPair(key, p, even, odd);
    if (2 * p >= first) z[2 * p - first] = even;
    if (2 * p + 1 < end) z[2 * p + 1 - first] = odd;
  }
}

/// The station checks of both entry points; messages start with `who`.
void checkStation(const Station& station, const std::string& who) {
  if (!station.pose.position.allFinite()) throw std::invalid_argument(who + ": the station position is not finite");
  const double qn = station.pose.orientation.norm();
  if (!std::isfinite(qn) || qn < 1e-9) throw std::invalid_argument(who + ": the station orientation is not a rotation");
}

/// The simulation (see the file comment); arguments checked by the callers.
void simulateBeams(const RayScene& scene, const ScannerModel& scanner, const Station& station, bool wantNormals, int threads,
                   ScanResult& result) {
  const auto start = std::chrono::steady_clock::now();

  const ScannerModel& sc = scanner;
  const int rows = sc.rows, columns = sc.columns;
  const std::size_t beams = sc.beams();
  result.station = station;
  result.scanner = sc;
  result.image.rows = rows;
  result.image.columns = columns;
  // Sized here, written by the blocks below (every beam, NaN where no return): a serial fill of
  // 100 MB would cost as much as the noise.
  resizeOnHugePages(result.image.range, beams);
  resizeOnHugePages(result.points, beams);
  if (wantNormals) {
    resizeOnHugePages(result.normals, beams);
    resizeOnHugePages(result.incidenceDeg, beams);
  } else {
    result.normals.clear();
    result.incidenceDeg.clear();
  }
  result.beams = beams;

  // Per-row and per-column sines and cosines, as ScannerModel::direction() forms them.
  std::vector<double> cosPhi(static_cast<std::size_t>(rows)), sinPhi(static_cast<std::size_t>(rows));
  std::vector<double> cosTheta(static_cast<std::size_t>(columns)), sinTheta(static_cast<std::size_t>(columns));
  for (int r = 0; r < rows; ++r) {
    const double phi = detail::beamAngleRad(sc.elevationMaxDeg, -sc.elevationStepDeg, r);
    cosPhi[static_cast<std::size_t>(r)] = std::cos(phi);
    sinPhi[static_cast<std::size_t>(r)] = std::sin(phi);
  }
  for (int c = 0; c < columns; ++c) {
    const double theta = detail::beamAngleRad(sc.azimuthStartDeg, sc.azimuthStepDeg, c);
    cosTheta[static_cast<std::size_t>(c)] = std::cos(theta);
    sinTheta[static_cast<std::size_t>(c)] = std::sin(theta);
  }
  const Eigen::Matrix3d R = station.pose.orientation.normalized().toRotationMatrix();
  const Eigen::Vector3d origin = station.pose.position;
  const Eigen::Vector3f originF = origin.cast<float>();
  const double sigma = sc.rangeNoiseSigma;
  const std::uint64_t key = mix64(sc.seed ^ 0x6A09E667F3BCC909ull);
  const float minRange = static_cast<float>(sc.minRange), maxRange = static_cast<float>(sc.maxRange);

  // Blocks of whole rows, about 16 k beams each: large enough to amortise a scene call, small
  // enough for two threads to balance and for the directions to stay in cache.
  const std::size_t rowsPerBlock = std::max<std::size_t>(1, 16384 / static_cast<std::size_t>(columns));
  std::atomic<std::size_t> hitCount{0};
  detail::parallelChunks(static_cast<std::size_t>(rows), rowsPerBlock, threads, [&](std::size_t r0, std::size_t r1) {
    const std::size_t first = r0 * static_cast<std::size_t>(columns);
    const std::size_t count = (r1 - r0) * static_cast<std::size_t>(columns);
    std::vector<Eigen::Vector3f> dirs(count);
    for (std::size_t r = r0; r < r1; ++r) {
      for (int c = 0; c < columns; ++c) {
        const Eigen::Vector3d local(cosPhi[r] * cosTheta[static_cast<std::size_t>(c)],
                                    cosPhi[r] * sinTheta[static_cast<std::size_t>(c)], sinPhi[r]);
        dirs[(r - r0) * static_cast<std::size_t>(columns) + static_cast<std::size_t>(c)] = (R * local).cast<float>();
      }
    }
    RayBatch batch;
    batch.origin = originF;
    batch.directions = dirs.data();
    batch.count = count;
    batch.tNear = minRange;
    batch.tFar = maxRange;
    RayHits hits;
    scene.intersect(batch, hits, wantNormals, 1);
    std::vector<double> z;
    if (sigma > 0.0) gaussians(key, first, count, z);
    std::size_t localHits = 0;
    const Eigen::Vector3f none = Eigen::Vector3f::Constant(kNaN);
    for (std::size_t j = 0; j < count; ++j) {
      const std::size_t i = first + j;
      const float t = hits.distance[j];
      const auto rf = static_cast<float>(sigma > 0.0 ? static_cast<double>(t) + sigma * z[j] : static_cast<double>(t));
      if (!std::isfinite(t) || !(rf >= minRange && rf <= maxRange)) {
        result.image.range[i] = kNaN;
        result.points[i] = none;
        if (wantNormals) {
          result.normals[i] = none;
          result.incidenceDeg[i] = kNaN;
        }
        continue;
      }
      ++localHits;
      result.image.range[i] = rf;
      const Eigen::Vector3d d = dirs[j].cast<double>();
      result.points[i] = (origin + static_cast<double>(rf) * d).cast<float>();
      if (wantNormals) {
        const Eigen::Vector3f& n = hits.normal[j];
        result.normals[i] = n;
        const double cosine = std::min(1.0, std::max(0.0, -static_cast<double>(n.dot(dirs[j]))));
        result.incidenceDeg[i] = static_cast<float>(std::acos(cosine) * (180.0 / detail::kPi));
      }
    }
    hitCount.fetch_add(localHits, std::memory_order_relaxed);
  });
  result.hits = hitCount.load();
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

void simulateScan(const RayScene& scene, const ScannerModel& scanner, const Station& station, bool wantNormals,
                  int threads, ScanResult& result) {
  scanner.validate();
  if (threads < 0) throw std::invalid_argument("simulateScan: threads must be >= 0, got " + std::to_string(threads));
  checkStation(station, "simulateScan");
  simulateBeams(scene, scanner, station, wantNormals, threads, result);
}

void ScanSimulator::validate() const {
  if (!scene_) fail("no scene; call setScene() first");
  try {
    scanner_.validate();
  } catch (const std::invalid_argument& e) {
    badParameter("scanner", std::string("is not valid: ") + e.what());
  }
  if (threads_ < 0) badParameter("threads", "must be >= 0 (0: all cores), got " + std::to_string(threads_));
}

void ScanSimulator::simulate(const Station& station, ScanResult& result) const {
  validate();
  checkStation(station, className());
  simulateBeams(*scene_, scanner_, station, normals_, threads_, result);
}

}  // namespace voxnav
