// Colour maps, the categorical palette, and resolving a VoxelColouring to per-voxel colours.

#include <voxnav/render/colouring.h>

#include <algorithm>
#include <array>
#include <limits>
#include <stdexcept>
#include <string>

#include "canvas.h"
#include "colour_resolver.h"

namespace voxnav {

Rgb mapColour(ColourMap map, double t) {
  if (std::isnan(t)) return {128, 128, 128};
  const double c = std::clamp(t, 0.0, 1.0);
  return detail::colourMapTable(map)[static_cast<std::size_t>(std::lround(c * 255.0))];
}

Rgb paletteColour(std::uint32_t label) {
  // Tableau 10 (Tableau's default categorical palette, also matplotlib's "tab10").
  static constexpr std::array<Rgb, 10> kTab10 = {{{31, 119, 180},
                                                  {255, 127, 14},
                                                  {44, 160, 44},
                                                  {214, 39, 40},
                                                  {148, 103, 189},
                                                  {140, 86, 75},
                                                  {227, 119, 194},
                                                  {127, 127, 127},
                                                  {188, 189, 34},
                                                  {23, 190, 207}}};
  if (label == 0) return {128, 128, 128};
  return kTab10[(label - 1) % kTab10.size()];
}

namespace detail {

ColourResolver::ColourResolver(const VoxelColouring& c, const GridGeometry& g, const char* who) : colouring_(c) {
  auto fail = [who](const std::string& m) { throw std::invalid_argument(std::string(who) + ": " + m); };
  if (c.labels != nullptr) {
    if (c.labels->dims() != g.dims) fail("the label grid's dims differ from the model's");
    labels_ = c.labels->data();
    lut_.resize(4096);
    for (std::uint32_t l = 0; l < lut_.size(); ++l) {
      const auto it = c.labelColours.find(l);
      lut_[l] = it != c.labelColours.end() ? it->second : paletteColour(l);
    }
  }
  if (c.field != nullptr) {
    if (c.field->dims() != g.dims) fail("the field grid's dims differ from the model's");
    field_ = c.field->data();
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    if (std::isnan(c.fieldMin) || std::isnan(c.fieldMax)) {
      for (float v : c.field->values()) {
        if (std::isfinite(v)) {
          lo = std::min(lo, static_cast<double>(v));
          hi = std::max(hi, static_cast<double>(v));
        }
      }
      if (!(lo <= hi)) lo = 0, hi = 1;  // no finite value at all
    }
    lo_ = std::isnan(c.fieldMin) ? lo : c.fieldMin;
    hi_ = std::isnan(c.fieldMax) ? hi : c.fieldMax;
    if (!std::isfinite(lo_) || !std::isfinite(hi_) || lo_ > hi_) {
      fail("field range [" + std::to_string(lo_) + ", " + std::to_string(hi_) + "] is not a finite, ordered range");
    }
    table_ = &colourMapTable(c.colourMap);
  }
}

Rgb ColourResolver::labelColour(std::uint32_t label) const {
  if (label < lut_.size()) return lut_[label];
  const auto it = colouring_.labelColours.find(label);
  return it != colouring_.labelColours.end() ? it->second : paletteColour(label);
}

Rgb ColourResolver::fieldColour(float value) const {
  const double t = hi_ > lo_ ? (value - lo_) / (hi_ - lo_) : 0.5;
  return (*table_)[static_cast<std::size_t>(std::lround(std::clamp(t, 0.0, 1.0) * 255.0))];
}

void ColourResolver::addLegend(Legend& legend) const {
  if (field_ != nullptr) legend.bars.push_back({colouring_.colourMap, lo_, hi_, colouring_.fieldName});
  if (labels_ != nullptr) {
    for (const auto& [label, name] : colouring_.labelNames) legend.swatches.push_back({labelColour(label), name});
  }
}

}  // namespace detail
Overlay overlayBetweenHeights(const Overlay& all, double zMin, double zMax) {
  const auto inBand = [&](double z) { return z <= zMax && z > zMin; };
  Overlay ov = all;
  ov.markers.clear();
  ov.markerLabels.clear();
  ov.polylines.clear();
  for (std::size_t m = 0; m < all.markers.size(); ++m) {
    if (inBand(all.markers[m].z())) {
      ov.markers.push_back(all.markers[m]);
      if (m < all.markerLabels.size()) ov.markerLabels.push_back(all.markerLabels[m]);
    }
  }
  for (const auto& line : all.polylines) {
    std::vector<Eigen::Vector3d> piece;
    for (const auto& p : line) {
      if (inBand(p.z())) {
        piece.push_back(p);
        continue;
      }
      if (piece.size() > 1) ov.polylines.push_back(piece);
      piece.clear();
    }
    if (piece.size() > 1) ov.polylines.push_back(piece);
  }
  return ov;
}

}  // namespace voxnav
