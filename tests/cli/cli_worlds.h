#pragma once
/// \file cli_worlds.h
/// \brief Box scripts shared by the end-to-end tests (tests/cli).

namespace voxnav::test {

/// Two rooms of 3 x 3 m joined by a 1 m door in a wall at x = 3 m; 5 cm voxels, 2.4 m high, the
/// floor's top at z = 0.1 m.
inline constexpr const char* kTwoRooms =
    "grid(size = (6.2, 3.2, 2.6), voxel = 5cm)\n"
    "add box((0, 0, 0), (6.2, 3.2, 0.1))\n"
    "add box((3.0, 0, 0.1), (3.1, 3.2, 2.6))\n"
    "sub box((3.0, 1.1, 0.1), (3.1, 2.1, 2.2))\n";

}  // namespace voxnav::test
