#include "ocslam/io/line_reader.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "ocslam/io/atomic_file.h"
#include "ocslam/io/input_file.h"

namespace ocslam::io {

LineReader::LineReader(const std::string& path, char comment, std::size_t max_line_bytes)
    : path_(path), comment_(comment), max_line_bytes_(max_line_bytes) {
  requireRegularFile(path);
  registerInputPath(path);  // every file a loader reads is an input no output may replace
  in_.open(path, std::ios::binary);
  if (!in_) throw core::InputError(path, 0, "cannot open the file for reading");
}

bool LineReader::readLine() {
  // Reads in chunks and stops as soon as the line exceeds the limit, so a hostile file with a
  // line of gigabytes costs max_line_bytes_ of memory, not the line.
  line_.clear();
  bool got = false;
  char buf[4096];
  while (true) {
    in_.get(buf, sizeof buf, '\n');
    const std::streamsize n = in_.gcount();
    if (n > 0) {
      got = true;
      line_.append(buf, static_cast<std::size_t>(n));
      if (line_.size() > max_line_bytes_) return true;  // next() rejects it
    }
    if (in_.bad()) throw core::InputError(path_, line_no_ + 1, "read error");
    if (in_.eof()) return got;
    if (in_.fail()) in_.clear();  // nothing extracted: the next character is the newline
    if (in_.peek() == '\n') {
      in_.ignore();
      return true;
    }
  }
}

bool LineReader::next() {
  while (true) {
    tokens_.clear();
    if (!readLine()) return false;
    ++line_no_;
    if (line_.size() > max_line_bytes_)
      fail("line is longer than " + std::to_string(max_line_bytes_) +
           " bytes (expected one record per line; is this a text file of this format?)");
    if (!line_.empty() && line_.back() == '\r') line_.pop_back();
    std::size_t end = line_.size();
    if (comment_ != '\0') {
      const std::size_t c = line_.find(comment_);
      if (c != std::string::npos) end = c;
    }
    std::size_t i = 0;
    while (i < end) {
      const unsigned char ch = static_cast<unsigned char>(line_[i]);
      if (ch == ' ' || ch == '\t' || ch == '\v' || ch == '\f') {
        ++i;
        continue;
      }
      if (ch < 0x20 || ch >= 0x7f) failByte(i);
      std::size_t j = i;
      while (j < end && line_[j] != ' ' && line_[j] != '\t' && line_[j] != '\v' &&
             line_[j] != '\f') {
        const unsigned char cj = static_cast<unsigned char>(line_[j]);
        if (cj < 0x20 || cj >= 0x7f) failByte(j);
        ++j;
      }
      tokens_.emplace_back(line_.data() + i, j - i);
      i = j;
    }
    if (!tokens_.empty()) return true;
  }
}

void LineReader::fail(const std::string& what) const {
  throw core::InputError(path_, line_no_, what);
}

void LineReader::failAtEnd(const std::string& what) const {
  throw core::InputError(path_, line_no_ + 1, what);
}

void LineReader::failNoRows(const std::string& rows) const {
  failAtEnd("expected " + rows + ", found end of file");
}

bool LineReader::checkTimeOrder(double t, TimeOrder order) {
  const bool first = !has_previous_time_;
  const double previous = previous_time_;
  has_previous_time_ = true;
  previous_time_ = t;
  if (first) return false;
  if (order == TimeOrder::kIncreasing) {
    if (!(t > previous))
      fail("time " + std::to_string(t) +
           " does not increase (previous row: " + std::to_string(previous) + ")");
    return false;
  }
  if (t < previous)
    fail("time " + std::to_string(t) + " is earlier than the previous row's " +
         std::to_string(previous) + " (rows must be in time order)");
  return t == previous;
}

void LineReader::failByte(std::size_t column) const {
  const unsigned char c = static_cast<unsigned char>(line_[column]);
  if (c == '\r')
    fail("carriage return inside a line, column " + std::to_string(column + 1) +
         " (expected LF or CRLF line ends)");
  char hex[8];
  std::snprintf(hex, sizeof hex, "0x%02x", static_cast<unsigned>(c));
  fail(std::string("unexpected byte ") + hex + " in column " + std::to_string(column + 1) +
       " (expected printable ASCII text; non-ASCII is allowed only in comments)");
}

void LineReader::expectFields(std::size_t n, const std::string& what) const {
  if (tokens_.size() != n)
    fail(what + " expects " + std::to_string(n) + " fields, found " +
         std::to_string(tokens_.size()));
}

void LineReader::expectAtLeast(std::size_t n, const std::string& what) const {
  if (tokens_.size() < n)
    fail(what + " expects at least " + std::to_string(n) + " fields, found " +
         std::to_string(tokens_.size()));
}

bool parseDouble(std::string_view s, double* out) {
  if (s.empty() || s.size() > 64) return false;
  char buf[72];
  s.copy(buf, s.size());
  buf[s.size()] = '\0';
  // strtod accepts "nan", "inf", hex floats and leading spaces: reject all of them explicitly.
  for (char c : s)
    if (!((c >= '0' && c <= '9') || c == '.' || c == '-' || c == '+' || c == 'e' || c == 'E'))
      return false;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(buf, &end);
  if (end != buf + s.size() || errno == ERANGE || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

bool parseInt(std::string_view s, std::int64_t* out) {
  if (s.empty()) return false;
  const char* b = s.data();
  if (*b == '+') ++b;
  std::int64_t v = 0;
  const auto [p, ec] = std::from_chars(b, s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size()) return false;
  *out = v;
  return true;
}

double LineReader::number(std::size_t i, const char* name) const {
  double v = 0;
  if (i >= tokens_.size()) fail(std::string("missing field ") + name);
  if (!parseDouble(tokens_[i], &v))
    fail(std::string("field ") + std::to_string(i + 1) + " (" + name +
         ") must be a finite number, found '" + std::string(tokens_[i].substr(0, 40)) + "'");
  return v;
}

double LineReader::positive(std::size_t i, const char* name) const {
  const double v = number(i, name);
  if (!(v > 0)) fail(std::string(name) + " must be positive, found " + std::string(tokens_[i]));
  return v;
}

double LineReader::nonNegative(std::size_t i, const char* name) const {
  const double v = number(i, name);
  if (v < 0) fail(std::string(name) + " must be non-negative, found " + std::string(tokens_[i]));
  return v;
}

double LineReader::bounded(std::size_t i, const char* name, double lo, double hi,
                           const char* unit) const {
  return checkRange(number(i, name), i, name, lo, hi, unit);
}

double LineReader::checkRange(double v, std::size_t i, const char* name, double lo, double hi,
                              const char* unit) const {
  if (!(v >= lo && v <= hi)) {
    char range[96];
    std::snprintf(range, sizeof range, "%g %s and %g %s", lo, unit, hi, unit);
    fail(std::string(name) + " is out of range (expected between " + range + ", found " +
         std::string(tokens_[i].substr(0, 40)) + "; docs/reliability.md, value ranges)");
  }
  return v;
}

double LineReader::coordinate(std::size_t i, const char* name) const {
  return bounded(i, name, -kMaxCoordinate, kMaxCoordinate, "m");
}

double LineReader::time(std::size_t i, const char* name) const {
  return bounded(i, name, -kMaxTime, kMaxTime, "s");
}

double LineReader::range(std::size_t i, const char* name) const {
  // "must be positive" for zero and negative ranges, as before; the token is parsed once.
  return checkRange(positive(i, name), i, name, kMinRange, kMaxCoordinate, "m");
}

double LineReader::rate(std::size_t i, const char* name) const {
  return bounded(i, name, -kMaxRate, kMaxRate, "per s");
}

std::int64_t LineReader::integer(std::size_t i, const char* name, std::int64_t lo,
                                 std::int64_t hi) const {
  std::int64_t v = 0;
  if (i >= tokens_.size()) fail(std::string("missing field ") + name);
  if (!parseInt(tokens_[i], &v))
    fail(std::string("field ") + std::to_string(i + 1) + " (" + name +
         ") must be an integer, found '" + std::string(tokens_[i].substr(0, 40)) + "'");
  if (v < lo || v > hi)
    fail(std::string(name) + " must be in [" + std::to_string(lo) + ", " + std::to_string(hi) +
         "], found " + std::to_string(v));
  return v;
}

}  // namespace ocslam::io
