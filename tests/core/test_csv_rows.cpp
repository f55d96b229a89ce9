// CsvRows (core/include/derail/csv_rows.hpp): rows formatted and written
// by a thread of their own, or by a writer's thread that streams share,
// give the bytes of formatting them in order here.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>

#include "derail/csv_rows.hpp"
#include "derail/record.hpp"

namespace derail {
namespace {

TEST(CsvRows, GiveTheBytesOfFormattingInOrder) {
  // 5000 rows of 37 values: several of the thread's blocks, and a last
  // block that finish() sends; values that need their shortest form.
  std::ostringstream threaded;
  std::string expected;
  {
    CsvRows rows(&threaded);
    for (int r = 0; r < 5000; ++r) {
      for (int c = 0; c < 37; ++c) {
        const double v = std::sin(r * 0.37 + c) * std::pow(10.0, c % 9 - 4);
        rows.put(v);
        if (c > 0) expected += ',';
        append_number(expected, v);
      }
      rows.end_row();
      expected += '\n';
    }
    rows.finish();
    rows.put(1.0);  // after finish(): dropped
    rows.end_row();
  }
  EXPECT_EQ(threaded.str().size(), expected.size());
  EXPECT_TRUE(threaded.str() == expected);
}

// Two streams sharing one writer's thread, their blocks interleaved, and
// orientations written as their angles: each stream has the bytes of
// formatting its own rows in order, the angles those of roll_pitch_yaw.
TEST(CsvRows, StreamsSharingAWriterKeepTheirOwnBytes) {
  std::ostringstream a_out, b_out;
  std::string a_expected, b_expected;
  {
    OutputThread writer;
    CsvRows a(&a_out, &writer), b(&b_out, &writer);
    b.orientations_at({1});
    // a's 92 000 values are three of the writer's blocks, given while b's first fills.
    for (int r = 0; r < 4000; ++r) {
      for (int c = 0; c < 23; ++c) {  // a: plain rows
        const double v = std::cos(r * 0.11 + c) * std::pow(10.0, c % 7 - 3);
        a.put(v);
        if (c > 0) a_expected += ',';
        append_number(a_expected, v);
      }
      a.end_row();
      a_expected += '\n';
      // b: a time, an orientation, a value
      const Eigen::Quaterniond q =
          Eigen::Quaterniond(Eigen::AngleAxisd(0.001 * r, Vec3(1, 2, 3).normalized())) *
          Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Vec3::UnitY()));
      b.put(r * 1e-3);
      b.put_orientation(q);
      b.put(-r * 0.5);
      b.end_row();
      const Vec3 angles = roll_pitch_yaw(q);
      const char* separator = "";
      for (const double v : {r * 1e-3, angles.x(), angles.y(), angles.z(), -r * 0.5}) {
        b_expected += separator;
        append_number(b_expected, v);
        separator = ",";
      }
      b_expected += '\n';
    }
    a.finish();
    b.finish();
  }
  EXPECT_TRUE(a_out.str() == a_expected);
  EXPECT_TRUE(b_out.str() == b_expected);
}

}  // namespace
}  // namespace derail
