// io::LineReader's checks shared by the loaders (io/line_reader.h): a file without data rows,
// and the time order of rows (strictly increasing, or allowed to repeat a time). The expected
// messages are written out by hand, "file:line: ...".

#include "ocslam/io/line_reader.h"

#include <gtest/gtest.h>

#include <string>
#include <utility>

#include "ocslam/core/input_error.h"
#include "test_support.h"

namespace ocslam {
namespace {

using testing::TempDir;
using TimeOrder = io::LineReader::TimeOrder;

/// The message of the core::InputError `f` throws ("" if it throws none).
template <class F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "";
}

/// Reads every row of `path`, checking column 0 as a time in `order`; the repeats seen.
int readTimes(const std::string& path, TimeOrder order) {
  io::LineReader in(path);
  int repeats = 0;
  while (in.next()) repeats += in.checkTimeOrder(in.time(0, "time"), order) ? 1 : 0;
  return repeats;
}

TEST(LineReader, NoRowsNamesTheLineAfterTheLastOne) {
  TempDir dir;
  testing::writeFile(dir / "empty.txt", "");
  testing::writeFile(dir / "comments.txt", "# a header\n\n   # indented\n");
  for (const auto& [name, line] :
       {std::pair<std::string, int>{"empty.txt", 1}, {"comments.txt", 4}}) {
    const std::string path = dir / name;
    const std::string e = errorOf([&] {
      io::LineReader in(path);
      while (in.next()) {
      }
      in.failNoRows("odometry rows (time v w)");
    });
    EXPECT_EQ(e, path + ":" + std::to_string(line) +
                     ": expected odometry rows (time v w), found end of file");
  }
}

TEST(LineReader, FailAtEndNamesTheLineAfterTheLastOne) {
  TempDir dir;
  const std::string path = dir / "two.txt";
  testing::writeFile(path, "1 2\n3 4\n");
  EXPECT_EQ(errorOf([&] {
              io::LineReader in(path);
              while (in.next()) {
              }
              in.failAtEnd("expected a third record");
            }),
            path + ":3: expected a third record");
}

TEST(LineReader, IncreasingTimesRefuseAnEqualOrEarlierTime) {
  TempDir dir;
  testing::writeFile(dir / "ok.txt", "1\n# comment\n1.5\n2\n");
  EXPECT_EQ(readTimes(dir / "ok.txt", TimeOrder::kIncreasing), 0);
  testing::writeFile(dir / "equal.txt", "1\n2\n2\n");
  EXPECT_EQ(errorOf([&] { readTimes(dir / "equal.txt", TimeOrder::kIncreasing); }),
            (dir / "equal.txt") + ":3: time 2.000000 does not increase (previous row: 2.000000)");
  testing::writeFile(dir / "earlier.txt", "5\n\n4.5\n");
  EXPECT_EQ(errorOf([&] { readTimes(dir / "earlier.txt", TimeOrder::kIncreasing); }),
            (dir / "earlier.txt") + ":3: time 4.500000 does not increase (previous row: 5.000000)");
}

TEST(LineReader, NonDecreasingTimesAllowARepeatAndRefuseAnEarlierTime) {
  TempDir dir;
  testing::writeFile(dir / "repeats.txt", "1\n1\n2\n2\n2\n3\n");
  EXPECT_EQ(readTimes(dir / "repeats.txt", TimeOrder::kNonDecreasing), 3);
  testing::writeFile(dir / "earlier.txt", "1\n1\n0.5\n");
  EXPECT_EQ(errorOf([&] { readTimes(dir / "earlier.txt", TimeOrder::kNonDecreasing); }),
            (dir / "earlier.txt") +
                ":3: time 0.500000 is earlier than the previous row's 1.000000 (rows must be in "
                "time order)");
}

TEST(LineReader, TheFirstTimeIsCheckedAgainstNothing) {
  TempDir dir;
  testing::writeFile(dir / "one.txt", "-7\n");  // below the 0 a previous time starts at
  EXPECT_EQ(readTimes(dir / "one.txt", TimeOrder::kIncreasing), 0);
  EXPECT_EQ(readTimes(dir / "one.txt", TimeOrder::kNonDecreasing), 0);
}

}  // namespace
}  // namespace ocslam
