// Route files: the GeoJSON holds two LineStrings per route and one Point per exit with the
// coordinates given; the CSV one line per point; the GeoJSON reads back.

#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <voxnav/core/errors.h>
#include <voxnav/io/routes_file.h>
#include <voxnav/io/text_file.h>

#include "../common/temp_dir.h"

namespace voxnav::io {
namespace {

/// Two routes to two exits: route 0 a straight 3-point descent, route 2 (route 1 was not reached)
/// an L with a border-unknown count.
RoutesData twoRoutes() {
  RoutesData d;
  RouteRecord a;
  a.index = 0;
  a.exit = 1;
  a.exitName = "east";
  a.descent = {{0, 0, 0.1}, {1, 0, 0.1}, {2, 0, 0.1}};
  a.smoothed = {{0, 0, 0.1}, {2, 0, 0.1}};
  a.descentLength = a.smoothedLength = 2.0;
  a.fieldDistance = 2.1;
  a.from = {0, 0, 0.1};
  RouteRecord b;
  b.index = 2;
  b.exit = 0;
  b.exitName = "west";
  b.descent = {{5, 5, 0.1}, {5, 4, 0.1}, {4, 4, 0.1}, {3, 4, 0.1}};
  b.smoothed = {{5, 5, 0.1}, {3, 4, 0.1}};
  b.descentLength = 3.0;
  b.smoothedLength = 2.236;
  b.fieldDistance = 3.2;
  b.from = {5, 5, 0.1};
  b.borderUnknown = RouteBorderUnknown{3, 0.75};
  d.routes = {a, b};
  d.exits = {{"west", {3, 4, 0.1}, {3.02, 4.01, 0.0}}, {"east", {2, 0, 0.1}, {2.0, 0.0, 0.0}}};
  return d;
}

}  // namespace

TEST(RoutesGeoJson, TwoLineStringsPerRouteThenOnePointPerExit) {
  const nlohmann::json doc = nlohmann::json::parse(routesGeoJson(twoRoutes()));
  EXPECT_EQ(doc["type"], "FeatureCollection");
  const auto& f = doc["features"];
  ASSERT_EQ(f.size(), 2u * 2u + 2u);
  EXPECT_EQ(f[0]["geometry"]["type"], "LineString");
  EXPECT_EQ(f[0]["properties"]["kind"], "descent");
  EXPECT_EQ(f[1]["properties"]["kind"], "smoothed");
  EXPECT_EQ(f[0]["geometry"]["coordinates"].size(), 3u);
  EXPECT_EQ(f[0]["geometry"]["coordinates"][2], nlohmann::json({2.0, 0.0, 0.1}));
  EXPECT_EQ(f[2]["properties"]["route"], 2);
  EXPECT_EQ(f[2]["properties"]["exit_name"], "west");
  EXPECT_EQ(f[2]["geometry"]["coordinates"].size(), 4u);
  EXPECT_DOUBLE_EQ(f[3]["properties"]["length_m"].get<double>(), 2.236);
  EXPECT_EQ(f[2]["properties"]["border_unknown_voxels"], 3);
  EXPECT_FALSE(f[0]["properties"].contains("border_unknown_voxels"));
  EXPECT_EQ(f[4]["geometry"]["type"], "Point");
  EXPECT_EQ(f[4]["geometry"]["coordinates"], nlohmann::json({3.0, 4.0, 0.1}));
  EXPECT_EQ(f[5]["properties"]["name"], "east");
  EXPECT_EQ(f[5]["properties"]["exit"], 1);
}

TEST(RoutesCsv, OneLinePerPointDescentFirstWithFourDecimals) {
  std::istringstream csv(routesCsv(twoRoutes()));
  std::vector<std::string> lines;
  for (std::string l; std::getline(csv, l);) lines.push_back(l);
  ASSERT_EQ(lines.size(), 1u + (3 + 2) + (4 + 2));
  EXPECT_EQ(lines[0], "route,kind,exit,point,x,y,z");
  EXPECT_EQ(lines[1], "0,descent,1,0,0.0000,0.0000,0.1000");
  EXPECT_EQ(lines[4], "0,smoothed,1,0,0.0000,0.0000,0.1000");
  EXPECT_EQ(lines[9], "2,descent,0,3,3.0000,4.0000,0.1000");
  EXPECT_EQ(lines[11], "2,smoothed,0,1,3.0000,4.0000,0.1000");
}

TEST(RoutesFiles, WrittenAtomicallyAndTheGeoJsonReadsBack) {
  test::TempDir dir;
  writeRoutesGeoJson(dir.file("routes.geojson"), twoRoutes());
  writeRoutesCsv(dir.file("routes.csv"), twoRoutes());
  EXPECT_EQ(dir.entries(), 2u);
  EXPECT_EQ(readTextFile(dir.file("routes.csv")), routesCsv(twoRoutes()));
  const RoutesGeometry smoothed = readRoutesGeoJson(dir.file("routes.geojson"), "smoothed");
  ASSERT_EQ(smoothed.lines.size(), 2u);
  EXPECT_EQ(smoothed.lines[1].size(), 2u);
  ASSERT_EQ(smoothed.points.size(), 2u);
  EXPECT_EQ(smoothed.pointNames, (std::vector<std::string>{"west", "east"}));
  EXPECT_EQ(readRoutesGeoJson(dir.file("routes.geojson"), "descent").lines[1].size(), 4u);
  EXPECT_THROW(writeRoutesCsv(dir.file("none/routes.csv"), twoRoutes()), std::runtime_error);
  writeTextFile(dir.file("bad.geojson"), "{\"type\": \"Feature\"}");
  try {
    (void)readRoutesGeoJson(dir.file("bad.geojson"), "smoothed");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), dir.file("bad.geojson") + ": not a GeoJSON FeatureCollection");
  }
}

}  // namespace voxnav::io
