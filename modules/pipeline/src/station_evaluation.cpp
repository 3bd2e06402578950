// Stations evaluated against a truth model (station_evaluation.h): incremental carving
// (ThreeClassCarver::addScans: after k scans the model of the first k) into the truth's padded grid,
// evidence completion of the stations so far, and per step a class comparison and the carved
// model's navigable space against the truth's (computed once). Cost per step: the scan's beams
// walked through the grid, the completion, two NavigableSpace runs and one class comparison over
// the grid. completeByCarving reuses the same judge: per trial a copy of the carved grid, one scan
// carved into it, the completion and one NavigableSpace run.

#include <voxnav/pipeline/station_evaluation.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <unordered_map>

#include <voxnav/pipeline/carve_scans.h>
#include <voxnav/pipeline/carving_study.h>

namespace voxnav::pipeline {
namespace {

/// The truth padded, its navigable spaces (once), and how a carved model is completed and compared.
class Judge {
 public:
  Judge(const VoxelModel& truth, const StationEvaluationSettings& settings, int padding)
      : settings_(settings), padded_(paddedGrid(truth, padding, 0, kAir)) {
    carver_.setGeometry(padded_.geometry());
    carver_.setMissPolicy(settings.misses);
    carver_.setThreads(settings.threads);
    all_.keepAllAbove(settings.minArea);
    all_.setInputGrid(padded_, ClassScheme::Model);
    all_.compute(truthAll_);
    if (settings.keepAt) kept_.keepContaining(*settings.keepAt);
    kept_.setInputGrid(padded_, ClassScheme::Model);
    kept_.compute(truthKept_);
    completion_.setStationPrior(settings.stationPrior);
    completion_.setFloorInference(settings.floorInference);
    completion_.setAirInference(settings.airInference);
    completion_.setThreads(settings.threads);
  }

  /// Carves `cloud` into `carved` and keeps its station in `evidence`.
  void carve(const ScanCloud& cloud, CarvedModel& carved, std::vector<EvidenceStation>& evidence) {
    carver_.setInputScan(cloud);
    carver_.addScans(carved);
    if (settings_.completes()) evidence.push_back(evidenceStation(cloud, settings_.airInference));
  }

  /// The model navigation sees: `carved` completed with `evidence` into `completed`, or `carved`.
  const VoxelModel& complete(const CarvedModel& carved, const std::vector<EvidenceStation>& evidence,
                             CompletedModel& completed) {
    if (!settings_.completes()) return carved.model;
    completion_.setInputGrid(carved.model, ClassScheme::Carved);
    completion_.setStations(evidence);
    completion_.compute(completed);
    return completed.model;
  }

  /// The navigable component at keepAt (or the largest) of `model` against the truth's; `space`
  /// gets the carved one (empty when keepAt lies in no component: nothing navigable there yet).
  FloorAgreement keptFloors(const VoxelModel& model, std::shared_ptr<NavigableSpaceResult>& space) {
    kept_.setInputGrid(model, ClassScheme::Carved);
    space = std::make_shared<NavigableSpaceResult>();
    try {
      kept_.compute(*space);
      return compareFloors(*space, truthKept_);
    } catch (const std::invalid_argument&) {
      space.reset();
      return FloorAgreement{0, truthKept_.floorVoxels, 0};
    }
  }

  StationEvaluationRow row(const VoxelModel& model, std::size_t stations) {
    StationEvaluationRow r;
    r.stations = stations;
    std::shared_ptr<NavigableSpaceResult> space;
    r.floors = keptFloors(model, space);
    const double cell = padded_.geometry().voxelSize * padded_.geometry().voxelSize;
    r.floorArea = static_cast<double>(r.floors.found) * cell;
    r.truthFloorArea = static_cast<double>(r.floors.truth) * cell;
    r.surfaceObserved = evaluateCarving(model, padded_).surfaceObservedFraction();
    NavigableSpaceResult carvedAll;
    all_.setInputGrid(model, ClassScheme::Carved);
    all_.compute(carvedAll);
    r.allFloors = compareFloors(carvedAll, truthAll_);
    r.allFloorArea = carvedAll.floorArea();
    return r;
  }

  [[nodiscard]] const NavigableSpaceResult& truthKept() const { return truthKept_; }
  [[nodiscard]] const GridGeometry& geometry() const { return padded_.geometry(); }

 private:
  StationEvaluationSettings settings_;
  VoxelModel padded_;
  ThreeClassCarver carver_;
  NavigableSpace all_, kept_;
  NavigableSpaceResult truthAll_, truthKept_;
  EvidenceCompletion completion_;
};

int paddingOf(const VoxelModel& truth, const StationEvaluationSettings& settings) {
  return settings.padding >= 0 ? settings.padding : doorwayPadding(Actor::pedestrian(), truth.geometry().voxelSize);
}

/// Per candidate: the sizes of the missing floor pieces whose edge lies within `reach` (m) of it,
/// each weighted by 1 - (distance to its nearest edge voxel) / reach.
/// Missing: the truth's kept floor that `carved` (null: nothing) does not hold; neighbours: within
/// one voxel across and `stepVoxels` up or down (a stair's treads are one piece); the edge: missing
/// voxels with a carved floor voxel among their neighbours (all of them when nothing is carved).
std::vector<double> rankCandidates(const NavigableSpaceResult& truth, const NavigableSpaceResult* carved,
                                   const std::vector<Eigen::Vector3d>& candidates, double reach, int stepVoxels) {
  const GridGeometry& g = truth.geometry;
  std::vector<Eigen::Vector3i> missing;
  for (const Eigen::Vector3i& v : truth.floor()) {
    if (!carved || !carved->isFloor(v.x(), v.y(), v.z())) missing.push_back(v);
  }
  std::unordered_map<std::size_t, std::size_t> at;  // grid index -> position in `missing`
  for (std::size_t i = 0; i < missing.size(); ++i) at.emplace(g.index(missing[i]), i);
  auto neighbours = [&](const Eigen::Vector3i& v, auto&& fn) {
    for (int dz = -stepVoxels; dz <= stepVoxels; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const Eigen::Vector3i n = v + Eigen::Vector3i(dx, dy, dz);
          if ((dx || dy || dz) && g.contains(n)) fn(n);
        }
  };
  // Pieces by breadth-first search, in the order of `missing` (raster order: deterministic).
  std::vector<std::size_t> piece(missing.size(), SIZE_MAX), pieceSize;
  for (std::size_t seed = 0; seed < missing.size(); ++seed) {
    if (piece[seed] != SIZE_MAX) continue;
    const std::size_t id = pieceSize.size();
    pieceSize.push_back(0);
    std::vector<std::size_t> queue{seed};
    piece[seed] = id;
    while (!queue.empty()) {
      const std::size_t i = queue.back();
      queue.pop_back();
      ++pieceSize[id];
      neighbours(missing[i], [&](const Eigen::Vector3i& n) {
        const auto it = at.find(g.index(n));
        if (it != at.end() && piece[it->second] == SIZE_MAX) {
          piece[it->second] = id;
          queue.push_back(it->second);
        }
      });
    }
  }
  std::vector<std::pair<Eigen::Vector3d, std::size_t>> edge;  // (centre, piece)
  for (std::size_t i = 0; i < missing.size(); ++i) {
    bool next = !carved;
    if (carved) neighbours(missing[i], [&](const Eigen::Vector3i& n) { next = next || carved->isFloor(n.x(), n.y(), n.z()); });
    if (next) edge.emplace_back(g.center(missing[i]), piece[i]);
  }
  // A piece counts by its size, weighted down linearly with the distance to its nearest edge voxel
  // (1 at the edge, 0 at `reach`): of the candidates that see into the same piece, the ones next to
  // where the carved floor stops rank first.
  std::vector<double> score(candidates.size(), 0.0);
  for (std::size_t c = 0; c < candidates.size(); ++c) {
    std::vector<double> nearest(pieceSize.size(), reach);
    for (const auto& [p, id] : edge) nearest[id] = std::min(nearest[id], (p - candidates[c]).norm());
    for (std::size_t id = 0; id < pieceSize.size(); ++id) {
      if (nearest[id] < reach) score[c] += static_cast<double>(pieceSize[id]) * (1.0 - nearest[id] / reach);
    }
  }
  return score;
}

}  // namespace

StationEvaluation evaluateStations(const VoxelModel& truth, std::size_t stations, const ScanSource& scan,
                                   const StationEvaluationSettings& settings) {
  if (!scan) throw std::invalid_argument("evaluateStations: no scan source");
  StationEvaluation out;
  out.padding = paddingOf(truth, settings);
  Judge judge(truth, settings, out.padding);
  std::vector<EvidenceStation> evidence;
  for (std::size_t k = 0; k < stations; ++k) {
    const auto start = std::chrono::steady_clock::now();
    judge.carve(scan(k), out.carved, evidence);
    if (!settings.everyStep && k + 1 < stations) continue;
    StationEvaluationRow row = judge.row(judge.complete(out.carved, evidence, out.completed), k + 1);
    row.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    out.rows.push_back(row);
  }
  return out;
}

CarvedCompletion completeByCarving(const VoxelModel& truth, std::size_t stations, const ScanSource& scan,
                                   const std::vector<Eigen::Vector3d>& candidates, const ScanSource& candidateScan,
                                   const StationEvaluationSettings& settings, const CarvedCompletionSettings& cs) {
  if (!scan || !candidateScan) throw std::invalid_argument("completeByCarving: no scan source");
  const auto start = std::chrono::steady_clock::now();
  CarvedCompletion out;
  Judge judge(truth, settings, paddingOf(truth, settings));
  CarvedModel carved;
  std::vector<EvidenceStation> evidence;
  for (std::size_t k = 0; k < stations; ++k) judge.carve(scan(k), carved, evidence);
  if (carved.model.empty()) carved.model = VoxelModel(judge.geometry(), kUnknown);
  CompletedModel completed;
  std::shared_ptr<NavigableSpaceResult> space;
  out.iouBefore = out.iouAfter = judge.keptFloors(judge.complete(carved, evidence, completed), space).iou();
  const int stepVoxels = std::max(1, static_cast<int>(Actor::pedestrian().maxStep / truth.geometry().voxelSize));
  std::map<std::size_t, ScanCloud> scans;  // the candidates' scans, simulated once
  std::vector<char> used(candidates.size(), 0);
  while (out.iouAfter < cs.targetIoU && out.added.size() < cs.maxAdded) {
    const std::vector<double> score = rankCandidates(judge.truthKept(), space.get(), candidates, cs.reach, stepVoxels);
    std::vector<std::size_t> order;
    for (std::size_t c = 0; c < candidates.size(); ++c) {
      if (!used[c] && score[c] > 0.0) order.push_back(c);
    }
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return score[a] > score[b]; });
    if (order.size() > cs.trials) order.resize(cs.trials);
    double best = out.iouAfter;
    std::size_t bestCandidate = SIZE_MAX;
    for (const std::size_t c : order) {
      auto it = scans.find(c);
      if (it == scans.end()) it = scans.emplace(c, candidateScan(c)).first;
      CarvedModel trial{carved.model.clone(), carved.stats};
      std::vector<EvidenceStation> trialEvidence = evidence;
      judge.carve(it->second, trial, trialEvidence);
      CompletedModel trialCompleted;
      std::shared_ptr<NavigableSpaceResult> trialSpace;
      const double iou = judge.keptFloors(judge.complete(trial, trialEvidence, trialCompleted), trialSpace).iou();
      ++out.trials;
      if (iou > best) {
        best = iou;
        bestCandidate = c;
      }
    }
    if (bestCandidate == SIZE_MAX || best < out.iouAfter + cs.minGain) break;
    used[bestCandidate] = 1;
    judge.carve(scans.at(bestCandidate), carved, evidence);
    out.iouAfter = judge.keptFloors(judge.complete(carved, evidence, completed), space).iou();
    out.added.push_back(bestCandidate);
    out.iou.push_back(out.iouAfter);
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace voxnav::pipeline
