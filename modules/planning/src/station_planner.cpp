// Station selection (station_planner.h): greedy weighted partial set cover with a registration
// constraint, reverse-delete, 2-for-1 swaps.
//
// State: per target the number of chosen stations that see it, per zone the covered cells, the
// covered surfaces. A greedy step evaluates every admissible candidate's gain over its seen list
// (O(sum of |seen|) per step; at a few dozen steps this is well under a second for 500 candidates,
// so no lazy evaluation). Swaps use an inverted index (target -> candidates that see it): removing
// two stations loses the targets only they covered; only the candidates that see one of those can
// make up the deficit, and their per-zone tallies over the lost targets decide it exactly.
//
// Greedy set cover is within a factor H(max set size) of the optimum (Chvatal 1979); the local
// search removes the redundancy greedy leaves behind (an early station made superfluous by later
// ones), which is the usual source of extra stations.

#include <voxnav/planning/station_planner.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>

namespace voxnav {
namespace {

[[noreturn]] void badPlan(const std::string& m) { throw std::invalid_argument("planStations: " + m); }

/// The overlap constraint for one station: `shared` of its `surf` surface targets are seen before
/// it (a station that sees no surface passes only when overlap is 0).
bool overlapMet(std::size_t shared, std::size_t surf, double overlap) {
  return surf == 0 ? overlap <= 0.0 : static_cast<double>(shared) >= overlap * static_cast<double>(surf) - 1e-9;
}

class Planner {
 public:
  Planner(const PlanTargets& t, const Visibility& v, const PlanOptions& o) : t_(t), v_(v), o_(o) {
    const std::size_t T = t.size();
    zones_ = t.zones.size();
    count_.assign(T, 0);
    std::vector<std::uint8_t> coverable(T, 0);
    for (const auto& s : v.seen) {
      for (std::uint32_t x : s) coverable[x] = 1;
    }
    coverableZone_.assign(zones_, 0);
    coveredZone_.assign(zones_, 0);
    for (std::size_t c = 0; c < t.floorCells; ++c) {
      if (!coverable[c]) continue;
      ++coverableFloor_;
      for (int z : zonesOf(c)) {
        if (z >= 0) ++coverableZone_[static_cast<std::size_t>(z)];
      }
    }
    for (std::size_t x = t.floorCells; x < T; ++x) coverableSurf_ += coverable[x];
    requiredZone_.resize(zones_);
    for (std::size_t z = 0; z < zones_; ++z) requiredZone_[z] = required(o.floorTarget, coverableZone_[z]);
    requiredSurf_ = required(o.surfaceTarget, coverableSurf_);
  }

  void run(StationPlan& out) {
    greedy();
    out.greedyStations = order_.size();
    if (o_.improve) {
      reverseDelete();
      out.afterReverseDelete = order_.size();
      swaps(out.swaps);
      orderByGain();
    } else {
      out.afterReverseDelete = order_.size();
    }
    out.afterSwaps = order_.size();
    report(out);
  }

 private:
  const PlanTargets& t_;
  const Visibility& v_;
  const PlanOptions& o_;
  std::size_t zones_ = 0;
  std::vector<std::uint32_t> count_;
  std::vector<std::size_t> coverableZone_, coveredZone_, requiredZone_;
  std::size_t coverableFloor_ = 0, coverableSurf_ = 0, coveredSurf_ = 0, requiredSurf_ = 0;
  std::vector<std::size_t> order_;

  static std::size_t required(double fraction, std::size_t n) {
    return static_cast<std::size_t>(std::ceil(fraction * static_cast<double>(n) - 1e-9));
  }
  [[nodiscard]] std::array<int, 2> zonesOf(std::size_t cell) const { return {t_.cellZone[cell], t_.cellRoom[cell]}; }
  [[nodiscard]] bool zoneShort(int z) const {
    return z >= 0 && coveredZone_[static_cast<std::size_t>(z)] < requiredZone_[static_cast<std::size_t>(z)];
  }
  [[nodiscard]] bool met() const {
    for (std::size_t z = 0; z < zones_; ++z) {
      if (coveredZone_[z] < requiredZone_[z]) return false;
    }
    return coveredSurf_ >= requiredSurf_;
  }

  void add(std::size_t c) {
    for (std::uint32_t x : v_.seen[c]) {
      if (count_[x]++ != 0) continue;
      if (t_.isFloor(x)) {
        for (int z : zonesOf(x)) {
          if (z >= 0) ++coveredZone_[static_cast<std::size_t>(z)];
        }
      } else {
        ++coveredSurf_;
      }
    }
  }
  void remove(std::size_t c) {
    for (std::uint32_t x : v_.seen[c]) {
      if (--count_[x] != 0) continue;
      if (t_.isFloor(x)) {
        for (int z : zonesOf(x)) {
          if (z >= 0) --coveredZone_[static_cast<std::size_t>(z)];
        }
      } else {
        --coveredSurf_;
      }
    }
  }

  /// Overlap of candidate c with what the chosen see (count > 0): admissible?
  [[nodiscard]] bool admissible(std::size_t c) const {
    if (order_.empty()) return true;
    std::size_t surf = 0, shared = 0;
    for (std::uint32_t x : v_.seen[c]) {
      if (t_.isFloor(x)) continue;
      ++surf;
      shared += count_[x] > 0;
    }
    return overlapMet(shared, surf, o_.overlap);
  }

  /// The greedy step over `pool`: the admissible candidate not yet `chosen` with the largest gain
  /// (station_planner.h: primary the targets that still count, then everything new it covers, then
  /// the lowest index), or pool.size() for none. With `anyGain` a candidate whose primary gain is
  /// zero still qualifies (the ordering of a set that already meets the requirements).
  [[nodiscard]] std::size_t bestOf(const std::vector<std::size_t>& pool, const std::vector<std::uint8_t>& chosen, bool anyGain) const {
    double bestPrimary = anyGain ? -1.0 : 0.0, bestSecondary = -1.0;
    std::size_t best = pool.size();
    const bool surfShort = coveredSurf_ < requiredSurf_;
    for (std::size_t k = 0; k < pool.size(); ++k) {
      const std::size_t c = pool[k];
      if (chosen[c]) continue;
      double primary = 0.0, secondary = 0.0;
      for (std::uint32_t x : v_.seen[c]) {
        if (count_[x] != 0) continue;
        if (t_.isFloor(x)) {
          secondary += o_.floorWeight;
          if (zoneShort(t_.cellZone[x]) || zoneShort(t_.cellRoom[x])) primary += o_.floorWeight;
        } else {
          secondary += o_.surfaceWeight;
          if (surfShort) primary += o_.surfaceWeight;
        }
      }
      if (!anyGain && primary <= 0.0) continue;
      if (primary < bestPrimary || (primary == bestPrimary && secondary <= bestSecondary)) continue;
      if (!admissible(c)) continue;
      bestPrimary = primary;
      bestSecondary = secondary;
      best = k;
    }
    return best;
  }

  /// Candidate c joins the order.
  void take(std::size_t c, std::vector<std::uint8_t>& chosen) {
    chosen[c] = 1;
    add(c);
    order_.push_back(c);
  }

  void greedy() {
    const std::size_t limit = o_.maxStations == 0 ? v_.seen.size() : std::min(o_.maxStations, v_.seen.size());
    std::vector<std::uint8_t> chosen(v_.seen.size(), 0);
    std::vector<std::size_t> all(v_.seen.size());
    for (std::size_t c = 0; c < all.size(); ++c) all[c] = c;
    while (!met() && order_.size() < limit) {
      const std::size_t k = bestOf(all, chosen, false);
      if (k == all.size()) break;  // nothing admissible gains anything
      take(all[k], chosen);
    }
  }

  /// The final set in greedy order: the local search leaves its stations in the order the swaps
  /// and deletions happened to produce, which makes its prefixes (the first k stations scanned)
  /// weaker than greedy's. The same greedy step over the set alone puts the station that adds the
  /// most first, then always the admissible one that adds the most; the set and so the plan's
  /// coverage do not change. When no admissible station is left before the end (the overlap can
  /// force a station that adds little to come early) the local search's order is kept.
  void orderByGain() {
    const std::vector<std::size_t> set = order_;
    for (std::size_t c : set) remove(c);
    order_.clear();
    std::vector<std::uint8_t> chosen(v_.seen.size(), 0);
    // The first station: among those that see the floor cell nearest startNear, the one that adds
    // the most (any station may come first: the overlap binds only the later ones).
    if (o_.startNear.allFinite() && t_.floorCells > 0) {
      std::size_t nearest = 0;
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t x = 0; x < t_.floorCells; ++x) {
        const double d = (t_.point[x].cast<double>() - o_.startNear).squaredNorm();
        if (d < best) {
          best = d;
          nearest = x;
        }
      }
      std::vector<std::size_t> seeing;
      for (std::size_t c : set) {
        if (std::binary_search(v_.seen[c].begin(), v_.seen[c].end(), static_cast<std::uint32_t>(nearest))) seeing.push_back(c);
      }
      const std::size_t k = bestOf(seeing, chosen, true);
      if (k < seeing.size()) take(seeing[k], chosen);
    }
    while (order_.size() < set.size()) {
      const std::size_t k = bestOf(set, chosen, true);
      if (k == set.size()) break;
      take(set[k], chosen);
    }
    if (order_.size() == set.size()) return;
    for (std::size_t c : order_) remove(c);
    order_ = set;
    for (std::size_t c : set) add(c);
  }

  [[nodiscard]] std::vector<std::size_t> admissibleOrder(const std::vector<std::size_t>& set) const {
    return overlapOrder(t_, v_, set, o_.overlap);
  }

  void reverseDelete() {
    // Least useful first: the fewest targets covered by this station only (weighted).
    std::vector<std::pair<double, std::size_t>> tries;
    for (std::size_t c : order_) {
      double unique = 0.0;
      for (std::uint32_t x : v_.seen[c]) {
        if (count_[x] == 1) unique += t_.isFloor(x) ? o_.floorWeight : o_.surfaceWeight;
      }
      tries.emplace_back(unique, c);
    }
    std::stable_sort(tries.begin(), tries.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    for (const auto& tr : tries) {
      const std::size_t c = tr.second;
      remove(c);
      if (met()) {
        std::vector<std::size_t> rest;
        for (std::size_t d : order_) {
          if (d != c) rest.push_back(d);
        }
        std::vector<std::size_t> ord = admissibleOrder(rest);
        if (!ord.empty() || rest.empty()) {
          order_ = ord;
          continue;
        }
      }
      add(c);
    }
  }

  /// A pair is given up after this many replacements that make up its losses and join the rest but
  /// for which no admissible order is found: on the office's full dome (a hundred stations, 5,000
  /// pairs) an unbounded search of those orders did not finish in half an hour.
  static constexpr int kOrderSearchesPerPair = 4;

  void swaps(std::size_t& made) {
    if (!met() || order_.size() < 2) return;
    // Inverted index: target -> the candidates that see it.
    const std::size_t T = t_.size(), C = v_.seen.size();
    std::vector<std::uint32_t> start(T + 1, 0);
    for (const auto& s : v_.seen) {
      for (std::uint32_t x : s) ++start[x + 1];
    }
    for (std::size_t x = 0; x < T; ++x) start[x + 1] += start[x];
    std::vector<std::uint32_t> seers(start[T]);
    {
      std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
      for (std::size_t c = 0; c < C; ++c) {
        for (std::uint32_t x : v_.seen[c]) seers[fill[x]++] = static_cast<std::uint32_t>(c);
      }
    }
    const std::size_t W = zones_ + 1;  // zone tallies and the surfaces
    std::vector<std::uint32_t> tally(C * W, 0);
    std::vector<std::uint8_t> touched(C, 0), lostMark(T, 0);
    std::vector<std::size_t> touchedList;
    std::vector<std::uint32_t> lost;
    bool improved = true;
    while (improved && order_.size() >= 2) {
      improved = false;
      for (std::size_t i = 0; i < order_.size() && !improved; ++i) {
        for (std::size_t j = i + 1; j < order_.size() && !improved; ++j) {
          const std::size_t a = order_[i], b = order_[j];
          remove(a);
          remove(b);
          lost.clear();
          for (std::size_t s : {a, b}) {
            for (std::uint32_t x : v_.seen[s]) {
              if (count_[x] == 0 && !lostMark[x]) {
                lostMark[x] = 1;
                lost.push_back(x);
              }
            }
          }
          touchedList.clear();
          for (std::uint32_t x : lost) {
            lostMark[x] = 0;
            for (std::uint32_t k = start[x]; k < start[x + 1]; ++k) {
              const std::uint32_t c = seers[k];
              if (c == a || c == b) continue;
              if (!touched[c]) {
                touched[c] = 1;
                touchedList.push_back(c);
              }
              std::uint32_t* row = &tally[static_cast<std::size_t>(c) * W];
              if (t_.isFloor(x)) {
                for (int z : zonesOf(x)) {
                  if (z >= 0) ++row[static_cast<std::size_t>(z)];
                }
              } else {
                ++row[zones_];
              }
            }
          }
          std::sort(touchedList.begin(), touchedList.end());
          std::size_t replacement = C;
          int searches = 0;  // order searches for this pair (bounded: the local search's cost)
          for (std::size_t c : touchedList) {
            if (searches == kOrderSearchesPerPair) break;
            const std::uint32_t* row = &tally[c * W];
            bool ok = true;
            for (std::size_t z = 0; z < zones_ && ok; ++z) {
              if (coveredZone_[z] + row[z] < requiredZone_[z]) ok = false;
            }
            if (ok && coveredSurf_ + row[zones_] < requiredSurf_) ok = false;
            if (!ok) continue;
            // The replacement must overlap what the others see (a and b are removed from the
            // counts), or it could only come first: the order search is not tried for a candidate
            // that cannot join them (cheap; most candidates that make up the losses cannot).
            if (!admissible(c)) continue;
            ++searches;
            std::vector<std::size_t> next;
            for (std::size_t k = 0; k < order_.size(); ++k) {
              if (k == i) next.push_back(c);
              else if (k != j) next.push_back(order_[k]);
            }
            std::vector<std::size_t> ord = admissibleOrder(next);
            if (ord.empty()) continue;
            replacement = c;
            order_ = ord;
            break;
          }
          for (std::size_t c : touchedList) {
            touched[c] = 0;
            std::fill(tally.begin() + static_cast<std::ptrdiff_t>(c * W), tally.begin() + static_cast<std::ptrdiff_t>((c + 1) * W), 0u);
          }
          if (replacement != C) {
            add(replacement);
            ++made;
            improved = true;
          } else {
            add(a);
            add(b);
          }
        }
      }
    }
  }

  void report(StationPlan& out) {
    const std::size_t T = t_.size();
    out.firstCover.assign(T, -1);
    std::vector<std::uint8_t> mark(T, 0);
    std::size_t floorCovered = 0, surfCovered = 0;
    for (std::size_t k = 0; k < order_.size(); ++k) {
      PlannedStation ps;
      ps.candidate = order_[k];
      std::size_t shared = 0;
      for (std::uint32_t x : v_.seen[order_[k]]) {
        if (!t_.isFloor(x)) {
          ++ps.surfacesSeen;
          shared += mark[x];
        }
      }
      ps.overlap = k == 0 ? 1.0 : (ps.surfacesSeen == 0 ? 0.0 : static_cast<double>(shared) / static_cast<double>(ps.surfacesSeen));
      for (std::uint32_t x : v_.seen[order_[k]]) {
        if (mark[x]) continue;
        mark[x] = 1;
        out.firstCover[x] = static_cast<std::int32_t>(k);
        if (t_.isFloor(x)) {
          ++ps.newFloorCells;
          ++floorCovered;
        } else {
          ++ps.newSurfaces;
          ++surfCovered;
        }
      }
      ps.floorCoverage = coverableFloor_ == 0 ? 0.0 : static_cast<double>(floorCovered) / static_cast<double>(coverableFloor_);
      ps.surfaceCoverage = coverableSurf_ == 0 ? 0.0 : static_cast<double>(surfCovered) / static_cast<double>(coverableSurf_);
      out.stations.push_back(ps);
    }
    out.coverableFloor = coverableFloor_;
    out.coverableSurfaces = coverableSurf_;
    out.coveredFloor = floorCovered;
    out.coveredSurfaces = surfCovered;
    out.zones.resize(zones_);
    for (std::size_t z = 0; z < zones_; ++z) {
      ZoneCoverage& zc = out.zones[z];
      zc.cells = t_.zones[z].cells;
      zc.coverable = coverableZone_[z];
      zc.covered = coveredZone_[z];
      zc.met = coveredZone_[z] >= requiredZone_[z];
      if (!zc.met) {
        char buf[160];
        std::snprintf(buf, sizeof buf, "%s: %.3f of its coverable floor, target %.3f", t_.zones[z].name.c_str(), zc.fraction(),
                      o_.floorTarget);
        out.unmet.push_back(buf);
      }
    }
    if (coveredSurf_ < requiredSurf_) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "surfaces: %.3f of the coverable, target %.3f",
                    coverableSurf_ == 0 ? 0.0 : static_cast<double>(coveredSurf_) / static_cast<double>(coverableSurf_),
                    o_.surfaceTarget);
      out.unmet.push_back(buf);
    }
    out.met = out.unmet.empty();
  }
};

void checkOptions(const PlanOptions& o) {
  if (!o.startNear.allFinite() && !o.startNear.hasNaN()) badPlan("start point must be finite or NaN");
  if (!(o.floorTarget > 0.0 && o.floorTarget <= 1.0)) badPlan("floor target must lie in (0, 1]");
  if (!(o.surfaceTarget >= 0.0 && o.surfaceTarget <= 1.0)) badPlan("surface target must lie in [0, 1]");
  if (!(o.overlap >= 0.0 && o.overlap < 1.0)) badPlan("overlap must lie in [0, 1)");
  if (!(o.floorWeight > 0.0) || !std::isfinite(o.floorWeight)) badPlan("floor weight must be > 0");
  if (!(o.surfaceWeight >= 0.0) || !std::isfinite(o.surfaceWeight)) badPlan("surface weight must be >= 0");
}

bool visibilityFits(const PlanTargets& t, const Visibility& v) {
  for (const auto& s : v.seen) {
    for (std::uint32_t x : s) {
      if (x >= t.size()) return false;
    }
  }
  return true;
}

}  // namespace

bool overlapHolds(const PlanTargets& targets, const Visibility& visibility, const std::vector<std::size_t>& order,
                  double overlap) {
  // A per-thread mark per target, cleared after use by the same seen lists: a call costs the set's
  // seen lists, not the targets (the swaps call it for every replacement they consider).
  for (std::size_t c : order) {
    if (c >= visibility.seen.size()) throw std::out_of_range("overlapHolds: candidate " + std::to_string(c) + " has no visibility");
  }
  thread_local std::vector<std::uint8_t> mark;
  if (mark.size() < targets.size()) mark.resize(targets.size(), 0);
  bool holds = true;
  std::size_t marked = 0;  // stations whose targets are marked
  for (std::size_t k = 0; k < order.size() && holds; ++k) {
    const auto& seen = visibility.seen[order[k]];
    if (k > 0) {
      std::size_t surf = 0, shared = 0;
      for (std::uint32_t x : seen) {
        if (targets.isFloor(x)) continue;
        ++surf;
        shared += mark[x];
      }
      holds = overlapMet(shared, surf, overlap);
      if (!holds) break;
    }
    for (std::uint32_t x : seen) mark[x] = 1;
    marked = k + 1;
  }
  for (std::size_t k = 0; k < marked; ++k) {
    for (std::uint32_t x : visibility.seen[order[k]]) mark[x] = 0;
  }
  return holds;
}

// overlapOrder (station_planner.h). Admissibility only grows as stations join, so the earliest
// admissible station is the smallest of those that have become admissible: each member keeps its
// count of shared surfaces, raised when a surface it sees is first marked (through the set's own
// target -> members index). That is O(surface pairs of the set) per first station, where scanning
// every member after every addition was O(n^2) seen lists (it kept the office's full-dome
// selection from finishing).
std::vector<std::size_t> overlapOrder(const PlanTargets& t, const Visibility& v, const std::vector<std::size_t>& set, double overlap) {
  if (overlapHolds(t, v, set, overlap)) return set;
  constexpr std::uint32_t kNoId = 0xffffffffu;
  const std::size_t n = set.size();
  thread_local std::vector<std::uint32_t> localId;  // kNoId but for this call's targets (reset below)
  if (localId.size() < t.size()) localId.resize(t.size(), kNoId);
  // The set's surface targets, numbered locally, and for each the members that see it (CSR).
  std::vector<std::uint32_t> targets, start(1, 0), surf(n, 0);
  for (std::size_t k = 0; k < n; ++k) {
    for (std::uint32_t x : v.seen[set[k]]) {
      if (t.isFloor(x)) continue;
      ++surf[k];
      if (localId[x] == kNoId) {
        localId[x] = static_cast<std::uint32_t>(targets.size());
        targets.push_back(x);
        start.push_back(0);
      }
      ++start[localId[x] + 1];
    }
  }
  const std::size_t L = targets.size();
  for (std::size_t l = 0; l < L; ++l) start[l + 1] += start[l];
  std::vector<std::uint32_t> members(start[L]);
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::size_t k = 0; k < n; ++k) {
      for (std::uint32_t x : v.seen[set[k]]) {
        if (!t.isFloor(x)) members[fill[localId[x]]++] = static_cast<std::uint32_t>(k);
      }
    }
  }
  auto admissibleWith = [&](std::size_t k, std::uint32_t shared) { return overlapMet(shared, surf[k], overlap); };
  // A first station that lies in the set reached from an earlier, failed first cannot succeed
  // either: starting from it marks no more than that run had marked when it joined, so everything
  // it reaches the earlier run reached. Those are skipped; the first that succeeds is the same.
  std::vector<std::uint8_t> reachedByFailure(n, 0);
  std::vector<std::size_t> result;
  for (std::size_t first = 0; first < n && result.size() < n; ++first) {
    if (reachedByFailure[first]) continue;
    result.clear();
    std::vector<std::uint8_t> marked(L, 0), used(n, 0);
    std::vector<std::uint32_t> shared(n, 0);
    std::set<std::size_t> ready;  // admissible and not yet used (a used member is never inserted)
    for (std::size_t k = 0; k < n; ++k) {
      if (k != first && admissibleWith(k, 0)) ready.insert(k);
    }
    auto join = [&](std::size_t k) {
      used[k] = 1;
      result.push_back(set[k]);
      for (std::uint32_t x : v.seen[set[k]]) {
        if (t.isFloor(x)) continue;
        const std::uint32_t l = localId[x];
        if (marked[l]) continue;
        marked[l] = 1;
        for (std::uint32_t i = start[l]; i < start[l + 1]; ++i) {
          const std::uint32_t m = members[i];
          if (!used[m] && admissibleWith(m, ++shared[m])) ready.insert(m);
        }
      }
    };
    join(first);
    while (!ready.empty()) {
      const std::size_t k = *ready.begin();
      ready.erase(ready.begin());
      join(k);
    }
    if (result.size() < n) {
      for (std::size_t k = 0; k < n; ++k) reachedByFailure[k] = reachedByFailure[k] | used[k];
    }
  }
  for (std::uint32_t x : targets) localId[x] = kNoId;
  if (result.size() == n) return result;
  return {};
}

void planStations(const PlanTargets& targets, const Visibility& visibility, const PlanOptions& options, StationPlan& out) {
  checkOptions(options);
  if (!visibilityFits(targets, visibility)) badPlan("the visibility refers to targets that do not exist");
  const auto start = std::chrono::steady_clock::now();
  out = StationPlan{};
  Planner p(targets, visibility, options);
  p.run(out);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void StationPlanner::validate() const {
  if (!targets_) fail("no input targets; call setInputTargets() first");
  if (!visibility_) fail("no input visibility; call setInputVisibility() first");
  const PlanOptions& o = options_;
  if (!(o.floorTarget > 0.0 && o.floorTarget <= 1.0)) badParameter("floorTarget", "must lie in (0, 1], got " + number(o.floorTarget));
  if (!(o.surfaceTarget >= 0.0 && o.surfaceTarget <= 1.0)) {
    badParameter("surfaceTarget", "must lie in [0, 1], got " + number(o.surfaceTarget));
  }
  if (!(o.overlap >= 0.0 && o.overlap < 1.0)) badParameter("overlap", "must lie in [0, 1), got " + number(o.overlap));
  if (!(o.floorWeight > 0.0) || !std::isfinite(o.floorWeight)) badParameter("floorWeight", "must be > 0, got " + number(o.floorWeight));
  if (!(o.surfaceWeight >= 0.0) || !std::isfinite(o.surfaceWeight)) {
    badParameter("surfaceWeight", "must be >= 0, got " + number(o.surfaceWeight));
  }
  if (!o.startNear.allFinite() && !o.startNear.hasNaN()) badParameter("startNear", "must be finite (or NaN: anywhere)");
  if (!visibilityFits(*targets_, *visibility_)) badParameter("visibility", "refers to targets that do not exist");
}

void StationPlanner::compute(StationPlan& out) const {
  validate();
  planStations(*targets_, *visibility_, options_, out);
}

}  // namespace voxnav
