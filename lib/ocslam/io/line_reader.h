#pragma once
// LineReader: reads a text file line by line, splits each line into whitespace-separated tokens
// (comments from `comment` to the end of the line removed, CR of CRLF line ends dropped) and
// parses numbers strictly: a field that is not entirely a finite number in range is an
// core::InputError naming the file, the line and the field. Every loader reads through it.

#include <cstdint>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include "ocslam/core/input_error.h"

namespace ocslam::io {

// Value ranges every loader enforces (docs/reliability.md, "Value ranges"). They are far beyond
// any real recording and keep every product, square and inverse the estimators, the MAP solver
// and the metrics form finite.
inline constexpr double kMaxCoordinate = 1e6;  ///< m: positions, offsets, ranges
inline constexpr double kMaxTime = 1e10;       ///< s: time stamps (Unix time fits)
inline constexpr double kMinRange = 1e-6;      ///< m: smallest measured range
inline constexpr double kMaxRate = 1e4;        ///< m/s or rad/s: odometry speeds and turn rates

class LineReader {
 public:
  /// Opens `path`; throws core::InputError(path, 0, ...) if it cannot be read or is a directory.
  /// `comment` is the comment character ('\0' for none).
  explicit LineReader(const std::string& path, char comment = '#',
                      std::size_t max_line_bytes = 1 << 20);

  /// Advances to the next line that has at least one token. False at end of file.
  bool next();

  int lineNumber() const { return line_no_; }
  const std::string& path() const { return path_; }
  const std::vector<std::string_view>& tokens() const { return tokens_; }
  std::size_t size() const { return tokens_.size(); }
  std::string_view token(std::size_t i) const { return tokens_.at(i); }

  /// Throws unless the line has exactly n tokens ("`what` expects n fields, found m").
  void expectFields(std::size_t n, const std::string& what) const;
  /// Throws unless the line has at least n tokens.
  void expectAtLeast(std::size_t n, const std::string& what) const;

  /// Token i as a finite double; `name` is used in the message.
  double number(std::size_t i, const char* name) const;
  /// Token i as a finite, strictly positive double.
  double positive(std::size_t i, const char* name) const;
  /// Token i as a finite, non-negative double.
  double nonNegative(std::size_t i, const char* name) const;
  /// Token i as a finite double within [lo, hi] (`unit` names the unit in the message).
  double bounded(std::size_t i, const char* name, double lo, double hi, const char* unit) const;
  /// Returns v, the value already parsed from token i, if lo <= v <= hi; otherwise fails with
  /// "name is out of range (expected between lo and hi, found token i)".
  double checkRange(double v, std::size_t i, const char* name, double lo, double hi,
                    const char* unit) const;
  /// A position coordinate or offset: |v| <= kMaxCoordinate.
  double coordinate(std::size_t i, const char* name) const;
  /// A time stamp: |t| <= kMaxTime.
  double time(std::size_t i, const char* name) const;
  /// A measured range: kMinRange <= r <= kMaxCoordinate ("must be positive" below zero).
  double range(std::size_t i, const char* name) const;
  /// A speed or turn rate (m/s, rad/s): |v| <= kMaxRate.
  double rate(std::size_t i, const char* name) const;
  /// Token i as an integer within [lo, hi].
  std::int64_t integer(std::size_t i, const char* name, std::int64_t lo, std::int64_t hi) const;

  /// How a row's time must follow the previous row's (checkTimeOrder).
  enum class TimeOrder {
    kIncreasing,     ///< later than the previous row's
    kNonDecreasing,  ///< not earlier: a row may repeat the previous row's time
  };
  /// Checks the time `t` of the current row against the time of the row it was last called for
  /// (the first call checks nothing) and remembers t. Fails "time T does not increase (previous
  /// row: P)" (kIncreasing) or "time T is earlier than the previous row's P (rows must be in
  /// time order)" (kNonDecreasing). True when t repeats the previous row's time (kNonDecreasing).
  bool checkTimeOrder(double t, TimeOrder order);

  /// Throws core::InputError at the current line.
  [[noreturn]] void fail(const std::string& what) const;
  /// Throws core::InputError at the line after the last one read: where a record the file
  /// lacks was due, once next() has returned false.
  [[noreturn]] void failAtEnd(const std::string& what) const;
  /// failAtEnd("expected `rows`, found end of file"): a file without any of its data rows.
  [[noreturn]] void failNoRows(const std::string& rows) const;

 private:
  /// Reads the next raw line into line_ (at most max_line_bytes_ + a chunk); false at the end.
  bool readLine();
  /// Throws for the byte at `column` of the current line, which is not printable ASCII.
  [[noreturn]] void failByte(std::size_t column) const;

  std::string path_;
  std::ifstream in_;
  char comment_;
  std::size_t max_line_bytes_;
  int line_no_ = 0;
  std::string line_;
  std::vector<std::string_view> tokens_;
  bool has_previous_time_ = false;  ///< checkTimeOrder has seen a row
  double previous_time_ = 0.0;
};

/// Parses a whole string_view as a finite double; false if it is not one.
bool parseDouble(std::string_view s, double* out);
/// Parses a whole string_view as a base-10 integer; false if it is not one or overflows.
bool parseInt(std::string_view s, std::int64_t* out);

}  // namespace ocslam::io
