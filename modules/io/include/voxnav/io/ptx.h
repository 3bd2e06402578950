#pragma once
/// \file ptx.h
/// \brief Leica PTX scans (ASCII, one or more organised scans per file) as ScanClouds, and a
///        writer for tests and simulated scans.
///
/// A PTX file is a sequence of scans, each a 10-line header followed by columns x rows point lines:
/// \code
///   720                        number of columns (azimuth steps)
///   301                        number of rows (points per column)
///   6.5 5.2 1.6                scanner registered position            (ignored, see below)
///   1 0 0                      scanner registered axis X              (ignored)
///   0 1 0                      scanner registered axis Y              (ignored)
///   0 0 1                      scanner registered axis Z              (ignored)
///   r11 r12 r13 0              the 4x4 transformation matrix, in row-vector form:
///   r21 r22 r23 0                p_world = [x y z 1] * M, i.e. p_world = R * p + t with
///   r31 r32 r33 0                R(i, j) = r_ji (the rows are the images of the scanner's axes)
///   tx  ty  tz  1                and t = (tx, ty, tz)
///   x y z intensity [r g b]    columns * rows points, column after column
/// \endcode
/// Points are in the scanner's own frame (metres) and the matrix maps them into the world
/// (Leica's convention, as Cyclone, CloudCompare and LAStools apply it). The matrix is therefore
/// the scan's pose: its translation is where the scanner stood. The "registered position/axes"
/// lines repeat a registration in some exports and are ignored.
/// The points of a scan are listed column by column (each column one vertical profile of `rows`
/// points); `0 0 0` (whatever the intensity) is a beam without a return. Their directions are
/// inferred from the returns of the same column and row (scanCloudFromOrganised, in the
/// transposed layout). Intensity and colour are ignored.

#include <string>
#include <vector>

#include <voxnav/sensor/scan_cloud.h>
#include <voxnav/sensor/scan_result.h>

namespace voxnav::io {

/// Reads every scan of a PTX file. The scans are named `<stem>` (one scan) or `<stem>_<i>`.
/// \param[in] path the .ptx file.
/// \return one ScanCloud per scan: world returns, the pose from the matrix, miss directions.
///         Throws InputError naming the file and line: a truncated or non-numeric header, a
///         matrix that is not a rotation (orthonormal within 1e-3, determinant +1) with last column
///         (0 0 0 1), a point line without 3, 4, 6 or 7 numbers (x y z [intensity] [r g b]), fewer point lines than the
///         header says, or no scan at all.
[[nodiscard]] std::vector<ScanCloud> readPtx(const std::string& path);

/// Writes simulated scans as one PTX file (atomically): each scan with columns = image columns,
/// rows = image rows, the points transformed into the scanner frame (R^T (p - t)) and listed
/// column after column from the top row down, `0 0 0 0` for a beam without a return, intensity
/// 0.5 otherwise; the station pose as the matrix and as the registered position/axes.
/// Throws std::invalid_argument when a scan's points are not rows x columns, or the list is empty.
/// \param[in] path  the output file.
/// \param[in] scans the scans (ScanResult::points in the world frame, row-major).
void writePtx(const std::string& path, const std::vector<ScanResult>& scans);

}  // namespace voxnav::io
