// Profile reading: SIMPACK point lists -> single-valued tables
// (core/src/profile.cpp), on the shipped S1002 / 60E1 1:40 files and on
// small files written here.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "test_support.hpp"

#include "derail/wheel_rail.hpp"

namespace {

using derail::ProfileTable;

std::string asset(const std::string& name) { return std::string(DERAIL_SOURCE_DIR) + "/assets/profiles/" + name; }

std::filesystem::path temp_file(const std::string& name, const std::string& text) {
  static const derail::test::TempDir dir;  // per process: ctest runs tests in parallel
  const auto p = dir.path() / name;
  std::ofstream(p) << text;
  return p;
}

// Extreme value of a table and where it is (scan on a fine grid).
struct Extreme {
  double y, v;
};
Extreme table_max(const ProfileTable& t) {
  Extreme e{t.min_y(), -std::numeric_limits<double>::infinity()};
  for (double y = t.min_y(); y <= t.max_y(); y += 1e-5)
    if (t.value(y) > e.v) e = {y, t.value(y)};
  return e;
}

// Lateral extent of the part of a rail head at least `depth` below its top.
double head_width_at(const ProfileTable& rail, double depth) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double y = rail.min_y(); y <= rail.max_y(); y += 1e-6)
    if (rail.value(y) >= -depth) {
      lo = std::min(lo, y);
      hi = std::max(hi, y);
    }
  return hi - lo;
}

TEST(ProfileRead, WheelS1002) {
  const ProfileTable w = derail::read_wheel_profile(asset("S1002.prw"));
  // The file's points span the field side (-60 mm) to the flange back
  // corner (+69.6 mm; the point on the back face at +70 is commented out).
  EXPECT_NEAR(w.min_y(), -0.060, 0.2e-3);
  EXPECT_NEAR(w.max_y(), 0.069612628, 1e-12);
  EXPECT_NEAR(w.step(), 0.1e-3, 1e-15);
  // Tape circle: no radius increase there.
  EXPECT_NEAR(w.value(0.0), 0.0, 0.01e-3);
  // Flange height 28 mm above the tape circle, tip near +55 mm.
  const Extreme tip = table_max(w);
  EXPECT_NEAR(tip.v, 0.028, 0.1e-3);
  EXPECT_NEAR(tip.y, 0.055, 1.0e-3);
  // Coning: the radius grows towards the flange.
  EXPECT_LT(w.value(-0.040), w.value(-0.010));
  EXPECT_LT(w.value(-0.010), w.value(0.010));
  // The flange flank is ~70 degrees.
  EXPECT_NEAR(std::atan(w.slope(0.0392)) * 180 / M_PI, 70.0, 1.5);
}

TEST(ProfileRead, Rail60E1Inclined) {
  const ProfileTable r = derail::read_rail_profile(asset("60E1_1in40.prr"));
  // Rail top exactly at 0, nothing above it.
  const Extreme top = table_max(r);
  EXPECT_NEAR(top.v, 0.0, 1e-12);
  // Table y is positive towards the gauge side (file's first column
  // negated): the gauge face (the file's -43.7 mm) is at the positive end.
  EXPECT_NEAR(r.max_y(), 0.0437049, 1e-6);
  EXPECT_NEAR(r.min_y(), -0.0305959, 0.1e-3);
  // Inclined 1:40 towards the track centre, the highest point lies on the
  // field side of the head centre.
  EXPECT_LT(top.y, 0.5 * (r.min_y() + r.max_y()) - 5e-3);
  // 60E1 head width 72 mm at the gauge-point depth (14 mm).
  EXPECT_NEAR(head_width_at(r, 0.014), 0.072, 0.6e-3);
  // Towards the gauge side the head falls off: the table describes height.
  EXPECT_LT(r.value(0.030), r.value(0.010));
  EXPECT_LT(r.value(0.0436), -0.030);
}

TEST(ProfileRead, MissingFileNamesIt) {
  const std::string path = "/nonexistent/dir/no_such_profile.prw";
  try {
    derail::read_wheel_profile(path);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  EXPECT_THROW(derail::read_rail_profile(path), std::runtime_error);
}

TEST(ProfileRead, MalformedFilesNameTheFile) {
  const auto no_block = temp_file("noblock.prr", "! only comments\n  header.begin\n  header.end\n");
  const auto bad_number = temp_file("badnum.prr", "point.begin\n1.0 2.0\n3.0 abc\n4.0 5.0\npoint.end\n");
  const auto unterminated = temp_file("unterminated.prr", "point.begin\n1.0 2.0\n3.0 4.0\n");
  const auto one_point = temp_file("onepoint.prr", "point.begin\n1.0 2.0\npoint.end\n");
  for (const auto& p : {no_block, bad_number, unterminated, one_point}) {
    try {
      derail::read_rail_profile(p.string());
      ADD_FAILURE() << "no exception for " << p;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
    }
    std::filesystem::remove(p);
  }
}

// The numbers as an istream reads them: a leading '+', exponents, a bare
// point, tabs, no space before a minus sign; an overflow, a doubled sign
// or a comma is an error naming the line.
TEST(ProfileRead, NumbersAreReadAsAnIstreamReadsThem) {
  const auto plain = temp_file("plain.prr", "point.begin\n-10 5\n-8 0\n0.5 0\n4 -2.5\npoint.end\n");
  const auto spelled =
      temp_file("spelled.prr", "point.begin\n\t-1e1\t+5.0 7\n-8.0-0\n.5 0.\n+4E0   -25e-1\npoint.end\n");
  const ProfileTable a = derail::read_rail_profile(plain.string());
  const ProfileTable b = derail::read_rail_profile(spelled.string());
  ASSERT_EQ(a.min_y(), b.min_y());
  ASSERT_EQ(a.max_y(), b.max_y());
  for (double y = a.min_y(); y <= a.max_y(); y += 1e-4) EXPECT_EQ(a.value(y), b.value(y)) << y;
  for (const char* line : {"1e999 2", "+-1 2", "1,2", "3"}) {
    const auto bad = temp_file("bad.prr", std::string("point.begin\n0 0\n") + line + "\n5 5\npoint.end\n");
    try {
      derail::read_rail_profile(bad.string());
      ADD_FAILURE() << "no exception for '" << line << "'";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("line 3"), std::string::npos) << e.what();
    }
  }
  std::filesystem::remove(plain);
  std::filesystem::remove(spelled);
}

TEST(ProfileRead, CommentsAndUpperEnvelope) {
  // A rail head (file convention: y towards the field, depth down) whose
  // polyline folds back under itself (an undercut gauge face) and carries
  // comments, a commented-out point and a weight column.
  const auto p = temp_file("fold.prr",
                           "! header\n"
                           "  point.begin\n"
                           "  ! y z weight\n"
                           "-10.0  5.0  1.0\n"
                           "!-9.0 -50.0\n"
                           " -8.0  0.0   ! trailing comment\n"
                           "  0.0  0.0\n"
                           " -6.0  3.0\n"  // folds back below the top
                           " -4.0  8.0\n"
                           "  point.end\n");
  const ProfileTable r = derail::read_rail_profile(p.string());
  std::filesystem::remove(p);
  // Table y = -file y: spans [0, 10] mm, top (depth 0) between 0 and 8 mm.
  EXPECT_NEAR(r.min_y(), 0.0, 1e-12);
  EXPECT_NEAR(r.max_y(), 0.010, 1e-12);
  // The upper envelope: the top surface hides the folded-back segments,
  // and the commented-out point (which would stick 50 mm up) is ignored.
  EXPECT_NEAR(r.value(0.004), 0.0, 1e-12);
  EXPECT_NEAR(r.value(0.006), 0.0, 1e-12);
  EXPECT_NEAR(r.value(0.009), -0.0025, 1e-9);  // between (8, 0) and (10, -5) in mm
  EXPECT_NEAR(r.slope(0.009), -2.5, 1e-6);
  // No material outside the profile.
  EXPECT_EQ(r.value(-0.0001), -std::numeric_limits<double>::infinity());
  EXPECT_EQ(r.value(0.0101), -std::numeric_limits<double>::infinity());
}

TEST(ProfileTable, InterpolatesLinearly) {
  const ProfileTable t({0.0, 1.0, 4.0}, -1.0, 0.5);  // y = -1, -0.5, 0
  EXPECT_DOUBLE_EQ(t.max_y(), 0.0);
  EXPECT_DOUBLE_EQ(t.value(-1.0), 0.0);
  EXPECT_DOUBLE_EQ(t.value(-0.75), 0.5);
  EXPECT_DOUBLE_EQ(t.value(-0.25), 2.5);
  EXPECT_DOUBLE_EQ(t.value(0.0), 4.0);
  EXPECT_DOUBLE_EQ(t.slope(-0.5), 4.0);  // central difference (4 - 0) / 1
  EXPECT_TRUE(std::isinf(t.value(0.01)));
  EXPECT_THROW(ProfileTable({1.0}, 0.0, 1.0), std::invalid_argument);
}

}  // namespace
