#include <gtest/gtest.h>

#include "../common/temp_dir.h"

#include <cmath>
#include <fstream>
#include <string>

#include <voxnav/core/errors.h>
#include <voxnav/io/stations.h>

using namespace voxnav;
using namespace voxnav::io;
using voxnav::test::TempDir;

namespace {

// The message of the InputError that parsing `text` as "stations.csv" throws ("" when none).
std::string errorOf(const std::string& text) {
  try {
    (void)parseStations(text, "stations.csv");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Stations, SevenColumnsGivePositionsAndOrientations) {
  const auto s = parseStations(
      "name,x,y,z,yaw_deg,pitch_deg,roll_deg\n"
      "hall,6.5,5.2,1.6,0,0,0\n"
      "turned,1,2,3,90,0,0\n",
      "stations.csv");
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].name, "hall");
  EXPECT_TRUE(s[0].pose.position.isApprox(Eigen::Vector3d(6.5, 5.2, 1.6)));
  EXPECT_TRUE(s[0].pose.orientation.isApprox(Eigen::Quaterniond::Identity()));
  // Yaw 90: the scanner's forward (+x) looks along world +y.
  const Eigen::Vector3d forward = s[1].pose.orientation * Eigen::Vector3d::UnitX();
  EXPECT_TRUE(forward.isApprox(Eigen::Vector3d::UnitY(), 1e-12)) << forward.transpose();
}

TEST(Stations, FourColumnsCommentsBlankLinesSpacesAndCrlf) {
  const auto s = parseStations(
      "\xEF\xBB\xBF# scanner stations\r\n"
      "\r\n"
      " name , x , y , z \r\n"
      "a, 1.5, -2, 0.25   # first\r\n"
      "\n"
      "b,0,0,1e1\r\n",
      "stations.csv");
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].name, "a");
  EXPECT_EQ(s[0].pose.position, Eigen::Vector3d(1.5, -2, 0.25));
  EXPECT_EQ(s[1].pose.position, Eigen::Vector3d(0, 0, 10));
  EXPECT_TRUE(s[1].pose.orientation.isApprox(Eigen::Quaterniond::Identity()));
}

TEST(Stations, SevenColumnHeaderAcceptsFourFieldLines) {
  const auto s = parseStations("name,x,y,z,yaw_deg,pitch_deg,roll_deg\na,1,2,3\nb,1,2,3,45,0,0\n", "s.csv");
  ASSERT_EQ(s.size(), 2u);
  EXPECT_TRUE(s[0].pose.orientation.isApprox(Eigen::Quaterniond::Identity()));
}

TEST(Stations, HeaderOnlyIsAnEmptyList) {
  EXPECT_TRUE(parseStations("name,x,y,z\n# none yet\n", "s.csv").empty());
}

TEST(Stations, ErrorsNameFileAndLine) {
  const std::string header = "name,x,y,z,yaw_deg,pitch_deg,roll_deg\n";
  EXPECT_EQ(errorOf(header + "a,1,2,3\nb,1,2,3\nc,1,2,3,4\n"), "stations.csv:4: expected 4 or 7 fields, got 5");
  EXPECT_EQ(errorOf(header + "a,1,abc,3\n"), "stations.csv:2: not a number: 'abc'");
  EXPECT_EQ(errorOf(header + "a,1,2,3\n\n# c\na,4,5,6\n"), "stations.csv:5: duplicate station name 'a' (first on line 2)");
  EXPECT_EQ(errorOf(header + "a,1,2,3,90deg,0,0\n"), "stations.csv:2: not a number: '90deg'");
  EXPECT_EQ(errorOf(header + "a,1,,3\n"), "stations.csv:2: empty y field");
  EXPECT_EQ(errorOf(header + "a,1,2,inf\n"), "stations.csv:2: z must be a finite number, got 'inf'");
  EXPECT_EQ(errorOf("name,x,y,z\na,1,2,3,0,0,0\n"),
            "stations.csv:2: expected 4 fields (the header names 4 columns), got 7");
  EXPECT_EQ(errorOf("# stations\nname,x,y\n"),
            "stations.csv:2: expected the header 'name,x,y,z[,yaw_deg,pitch_deg,roll_deg]', got 'name,x,y'");
  EXPECT_EQ(errorOf("a,1,2,3\n"),
            "stations.csv:1: expected the header 'name,x,y,z[,yaw_deg,pitch_deg,roll_deg]', got 'a,1,2,3'");
  EXPECT_EQ(errorOf("# nothing\n\n"),
            "stations.csv: no header line 'name,x,y,z[,yaw_deg,pitch_deg,roll_deg]' (the file is empty)");
  EXPECT_EQ(errorOf(header + "../up,1,2,3\n"),
            "stations.csv:2: bad station name '../up': use 1 to 64 letters, digits, '_', '-' or '.', not starting with '.'");
}

TEST(Stations, ReadStationsNamesTheFile) {
  TempDir dir;
  const std::string path = dir.file("stations.csv");
  std::ofstream(path) << "name,x,y,z\nhall,1,2,3\nhall,1,2,3\n";
  try {
    (void)readStations(path);
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), path + ":3: duplicate station name 'hall' (first on line 2)");
    EXPECT_EQ(e.line(), 3);
  }
  EXPECT_THROW((void)readStations(dir.file("missing.csv")), InputError);
}

TEST(Stations, TheApartmentsSevenStations) {
  const auto s = readStations(std::string(VOXNAV_SOURCE_DIR) + "/datasets/apartment/stations.csv");
  ASSERT_EQ(s.size(), 7u);
  EXPECT_EQ(s[0].name, "ground_hall");
  EXPECT_TRUE(s[0].pose.position.isApprox(Eigen::Vector3d(6.5, 5.2, 1.6)));
  EXPECT_EQ(s[6].name, "upper_hall");
  for (const auto& st : s) EXPECT_TRUE(st.pose.orientation.isApprox(Eigen::Quaterniond::Identity())) << st.name;
}

TEST(Stations, FormatReadsBackToTheSamePoses) {
  const auto in = parseStations(
      "name,x,y,z,yaw_deg,pitch_deg,roll_deg\n"
      "a,1.25,-2,3,30,10,-5\n"
      "b,0,0,0,-170,-45,120\n"
      "c,5,6,7,0,90,0\n",
      "s.csv");
  const auto out = parseStations(formatStations(in), "formatted");
  ASSERT_EQ(out.size(), in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    EXPECT_EQ(out[i].name, in[i].name);
    EXPECT_TRUE(out[i].pose.position.isApprox(in[i].pose.position, 1e-9));
    // The same rotation (q and -q are one rotation).
    EXPECT_NEAR(std::abs(out[i].pose.orientation.dot(in[i].pose.orientation)), 1.0, 1e-9) << in[i].name;
  }
}
