#pragma once
/// \file stations.h
/// \brief Laser scanner stations (a name and a pose each) from a CSV file.
///
/// \code
///   # the apartment's stations (metres, degrees)
///   name,x,y,z,yaw_deg,pitch_deg,roll_deg
///   ground_hall,6.50,5.20,1.60,0,0,0
///   upper_hall,6.00,5.20,4.00,90,0,0
/// \endcode
///
/// - The first line that is not blank or a comment is the header: `name,x,y,z` or
///   `name,x,y,z,yaw_deg,pitch_deg,roll_deg` (column names exactly so; spaces around them allowed).
/// - Each further line is a station: its name and position (m, world frame, z up), optionally
///   followed by yaw, pitch and roll (degrees; 0 when absent; Pose::fromYawPitchRoll: yaw about
///   world z counter-clockwise from +x, then pitch, then roll). A line has 4 or 7 fields; under a
///   4-column header, 4.
/// - `#` starts a comment (a whole line, or the rest of one); blank lines are skipped; fields may
///   be surrounded by spaces; CRLF line ends and a UTF-8 byte-order mark are accepted.
/// - Names become file names (`<name>.pcd`): 1 to 64 characters from letters, digits, `_`, `-`
///   and `.`, not starting with `.`; they are unique.
///
/// Errors throw voxnav::InputError as `FILE:LINE: MESSAGE`, for example
/// `stations.csv:4: expected 4 or 7 fields, got 5`, `stations.csv:3: not a number: 'abc'`,
/// `stations.csv:6: duplicate station name 'hall' (first on line 2)`.
/// A file with a header and no station gives an empty list.

#include <string>
#include <vector>

#include <voxnav/sensor/scan_result.h>

namespace voxnav::io {

/// Reads a stations CSV file.
/// \param[in] path the file.
/// \return the stations in file order. Throws InputError naming the file (and line).
[[nodiscard]] std::vector<Station> readStations(const std::string& path);

/// Parses the text of a stations CSV file (for embedded data).
/// \param[in] text the file's content.
/// \param[in] name the file name used in error messages.
/// \return the stations in order. Throws InputError(name, message, line).
[[nodiscard]] std::vector<Station> parseStations(const std::string& text, const std::string& name);

/// The CSV text of `stations` in the 7-column form (positions in metres, yaw/pitch/roll in degrees,
/// 6 decimals each), which parseStations reads back to the same names and poses (to 1e-6 m and
/// 1e-6 degree; at pitch +-90 degrees yaw and roll are not unique, and roll is written as 0).
[[nodiscard]] std::string formatStations(const std::vector<Station>& stations);

}  // namespace voxnav::io
