#pragma once
// DirectionBins (internal to carving): which cell of a regular elevation x azimuth grid of the
// scanner frame a beam's direction falls in, decided by sign tests against the cells' boundaries,
// starting from a guess, instead of by two arctangents per beam.
//
// The cells are centred on the lattice angles: row r on elevation -pi/2 + r * elStep (rows
// 0 .. rows - 1, the first open below and the last open above), column c on azimuth
// -pi + c * azStep (columns 0 .. columns - 1, wrapping). A direction is in row r when its elevation
// is in [-pi/2 + (r - 1/2) elStep, -pi/2 + (r + 1/2) elStep), clamped to the rows: the row of
// floor((el + pi/2) / elStep + 1/2), which is what both the projection carver's bins and the
// evidence's beam map (lround of the same ratio) say. Columns likewise, modulo the columns; where
// the columns do not divide the full turn, the boundary between the last column and column 0 is at
// min(-pi + (columns - 1/2) azStep, pi), where rounding and the modulo put it.
//
// Why: at a terrestrial scanner's density, binning the 6.5 M beams of a scan with two fastAtan2
// calls each (a division and a dependent polynomial) was two fifths of `voxnav carve` (perf, seven
// 0.1-degree scans). Successive beams of a scan in lattice order fall in the same cell or the next
// one, so a guess from the last two beams, checked with four products per axis, finds almost every
// cell.
//
// Exactness: a test decides only when the direction lies more than kAmbiguous (the sine of the
// angle) from the boundary; nearer than that, or when the guess is more than a few cells off,
// find() returns false and the caller bins the beam with its own rule. So a caller's cells are
// exactly those of its own rule (each rule agrees with exact geometry away from the boundaries, and
// the boundary cases are left to it).

#include <algorithm>
#include <cmath>
#include <vector>

#include <voxnav/core/fast_math.h>

namespace voxnav::detail {

class DirectionBins {
 public:
  /// Directions decided only farther than this from a boundary (sine of the angle): far above the
  /// rounding of the products (1e-16), far below any angular step (1e-4 rad and more).
  static constexpr double kAmbiguous = 1e-9;

  DirectionBins(double elStepRad, int rows, double azStepRad, int columns)
      : rows_(rows), columns_(columns), elCos_(rows + 1), elSin_(rows + 1), azCos_(columns + 1), azSin_(columns + 1) {
    for (int k = 1; k < rows; ++k) {  // boundary k: between rows k - 1 and k
      // A boundary past the zenith (a last row that only rounding could reach) is the zenith:
      // nothing is above it, and the sign test holds only for boundaries within [-pi/2, pi/2].
      const double e = std::min(-kPi / 2 + (k - 0.5) * elStepRad, kPi / 2);
      elCos_[k] = std::cos(e);
      elSin_[k] = std::sin(e);
    }
    for (int j = 0; j <= columns; ++j) {  // boundary j: between columns j - 1 and j (0 and `columns`: the wrap)
      const double a = (j == 0 || j == columns) ? std::min(-kPi + (columns - 0.5) * azStepRad, kPi)
                                                : -kPi + (j - 0.5) * azStepRad;
      azCos_[j] = std::cos(a);
      azSin_[j] = std::sin(a);
    }
  }

  /// Whether direction s (scanner frame, any length n > 0; h = its horizontal length) is decided
  /// to lie in a cell reached from (row, col) in at most kMoves steps per axis; then (row, col) is
  /// that cell. On false, (row, col) are meaningless.
  __attribute__((always_inline)) bool find(const double s[3], double h, double n, int& row, int& col) const {
    constexpr int kMoves = 3;
    if (row < 0 || row >= rows_ || col < 0 || col >= columns_ || columns_ < 3) return false;
    const double elTol = kAmbiguous * n, azTol = kAmbiguous * h;
    for (int moves = 0;; ++moves) {
      // sin(el - boundary) * n: >= 0 at or above the boundary.
      int step = 0;
      if (row > 0) {
        const double c = s[2] * elCos_[row] - h * elSin_[row];
        if (std::abs(c) <= elTol) return false;
        if (c < 0) step = -1;
      }
      if (step == 0 && row + 1 < rows_) {
        const double c = s[2] * elCos_[row + 1] - h * elSin_[row + 1];
        if (std::abs(c) <= elTol) return false;
        if (c >= 0) step = 1;
      }
      if (step == 0) break;
      if (moves == kMoves) return false;
      row += step;
    }
    for (int moves = 0;; ++moves) {
      // sin(az - boundary) * h: > 0 past the boundary (within half a turn of it).
      const double lo = s[1] * azCos_[col] - s[0] * azSin_[col];
      const double hi = s[1] * azCos_[col + 1] - s[0] * azSin_[col + 1];
      if (std::abs(lo) <= azTol || std::abs(hi) <= azTol) return false;
      int step = 0;
      if (lo < 0) step = -1;
      else if (hi > 0) step = 1;
      if (step == 0) return true;
      if (moves == kMoves) return false;
      col += step;
      if (col < 0) col += columns_;
      if (col >= columns_) col -= columns_;
    }
  }

 private:
  int rows_, columns_;
  std::vector<double> elCos_, elSin_, azCos_, azSin_;
};

/// The last two cells a thread's beams fell in: the next guess continues their step.
struct BinGuess {
  int row = -1, col = -1, dRow = 0, dCol = 0;
  /// The guess for the next beam (row -1 before the first).
  void next(int columns, int& r, int& c) const {
    if (row < 0) {
      r = c = -1;
      return;
    }
    r = row + dRow;
    c = col + dCol;  // |dCol| <= columns / 2: one wrap at most (no division)
    if (c < 0) c += columns;
    else if (c >= columns) c -= columns;
  }
  void took(int r, int c, int columns) {
    if (row >= 0) {
      dRow = r - row;
      dCol = c - col;
      if (dCol > columns / 2) dCol -= columns;
      if (dCol < -columns / 2) dCol += columns;
    }
    row = r;
    col = c;
  }
};

}  // namespace voxnav::detail
