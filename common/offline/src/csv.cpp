#include "motioncue/offline/csv.hpp"

#include "motioncue/files/read_file.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include "motioncue/text/quote.hpp"

namespace motioncue::offline {

namespace {

[[noreturn]] void fail(const std::string& source, std::size_t line, const std::string& what) {
  throw std::runtime_error(source + ":" + std::to_string(line) + ": " + what);
}

// The fields of a line, trimmed, into `out` (its capacity kept from line to line).
void split(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    std::string_view field =
        line.substr(start, comma == std::string_view::npos ? comma : comma - start);
    while (!field.empty() && (field.front() == ' ' || field.front() == '\t'))
      field.remove_prefix(1);
    while (!field.empty() && (field.back() == ' ' || field.back() == '\t')) field.remove_suffix(1);
    out.push_back(field);
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
}

enum Column { kT, kFx, kFy, kFz, kP, kQ, kR, kOnGround, kTouchdown, kTurbulence };
constexpr const char* kRequired[] = {"t", "fx", "fy", "fz", "p", "q", "r"};
constexpr const char* kOptional[] = {"on_ground", "touchdown", "turbulence"};

}  // namespace

Track parse_track_csv(std::string_view text, const std::string& source) {
  Track track;
  std::vector<int> columns;  // Column of each field
  std::size_t line_no = 0, pos = 0;
  double first_dt = 0;
  std::vector<std::string_view> fields;
  track.samples.reserve(static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')));
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.empty()) continue;

    split(line, fields);
    if (columns.empty()) {
      for (std::size_t i = 0; i < 7; ++i)
        if (i >= fields.size() || fields[i] != kRequired[i])
          fail(source, line_no,
               "header must start with t,fx,fy,fz,p,q,r (column " + std::to_string(i + 1) + " is " +
                   text::quoted(i < fields.size() ? fields[i] : std::string_view()) + ")");
      for (std::size_t i = 0; i < 7; ++i) columns.push_back(static_cast<int>(i));
      for (std::size_t i = 7; i < fields.size(); ++i) {
        int col = -1;
        for (int k = 0; k < 3; ++k)
          if (fields[i] == kOptional[k]) col = kOnGround + k;
        if (col < 0)
          fail(source, line_no,
               "unknown column " + text::quoted(fields[i]) +
                   " (optional columns: on_ground, touchdown, turbulence)");
        for (int c : columns)
          if (c == col) fail(source, line_no, "column " + text::quoted(fields[i]) + " repeated");
        columns.push_back(col);
      }
      track.has_flags = columns.size() > 7;
      continue;
    }

    if (fields.size() != columns.size())
      fail(source, line_no,
           "expected " + std::to_string(columns.size()) + " fields, found " +
               std::to_string(fields.size()));
    AircraftSample s;
    for (std::size_t i = 0; i < fields.size(); ++i) {
      double v = 0;
      const auto f = fields[i];
      const auto res = std::from_chars(f.data(), f.data() + f.size(), v);
      if (res.ec != std::errc() || res.ptr != f.data() + f.size() || !std::isfinite(v))
        fail(source, line_no,
             "column '" + std::string(i < 7 ? kRequired[i] : kOptional[columns[i] - kOnGround]) +
                 "': " + text::quoted(f) + " is not a finite number");
      switch (columns[i]) {
        case kT:
          s.t = v;
          break;
        case kFx:
        case kFy:
        case kFz:
          s.f[columns[i] - kFx] = v;
          break;
        case kP:
        case kQ:
        case kR:
          s.w[columns[i] - kP] = v;
          break;
        case kOnGround:
        case kTouchdown:
          if (v != 0 && v != 1)
            fail(source, line_no,
                 std::string(kOptional[columns[i] - kOnGround]) + " must be 0 or 1");
          (columns[i] == kOnGround ? s.on_ground : s.touchdown) = v != 0;
          break;
        case kTurbulence:
          if (v < 0) fail(source, line_no, "turbulence must be >= 0");
          s.turbulence = v;
          break;
      }
    }
    if (!track.samples.empty()) {
      const double dt = s.t - track.samples.back().t;
      if (!(dt > 0)) fail(source, line_no, "time does not increase");
      if (track.samples.size() == 1) {
        first_dt = dt;
      } else if (std::abs(dt - first_dt) > 1e-6 * first_dt + 1e-9) {
        fail(source, line_no,
             "time step " + std::to_string(dt) + " s differs from the first, " +
                 std::to_string(first_dt) + " s: the input must be uniformly sampled");
      }
    }
    track.samples.push_back(s);
  }
  if (columns.empty()) fail(source, 1, "empty file: expected a header row");
  if (track.samples.size() < 2) fail(source, line_no, "at least two samples are needed");
  // The step from the whole span, not the first pair, so rounding in printed times averages out.
  track.dt = (track.samples.back().t - track.samples.front().t) /
             static_cast<double>(track.samples.size() - 1);
  return track;
}

Track read_track_csv(const std::string& path) {
  return parse_track_csv(files::read_regular_file(path, files::kMaxTrackBytes), path);
}

CsvWriter::CsvWriter(const std::string& path)
    : path_(path), buf_(new char[kBufferSize]) {  // not zeroed: only written bytes are read
  file_ = std::fopen(path.c_str(), "wb");
  if (file_ == nullptr)
    throw std::runtime_error(path + ": cannot open for writing: " + std::strerror(errno));
}

CsvWriter::~CsvWriter() {
  if (file_ == nullptr) return;
  try {
    flush_buffer();
  } catch (const std::runtime_error&) {
    // Destructors must not throw; close() is the call that reports write errors.
  }
  std::fclose(file_);
}

void CsvWriter::header(const std::vector<std::string>& columns) {
  for (const auto& c : columns) {
    if (used_ + c.size() + 2 > kBufferSize) flush_buffer();  // room for the comma too
    if (!first_in_row_) buf_[used_++] = ',';
    first_in_row_ = false;
    std::memcpy(buf_.get() + used_, c.data(), c.size());
    used_ += c.size();
  }
  end_row();
}

void CsvWriter::value(double v) {
  if (used_ + 40 > kBufferSize) flush_buffer();
  if (!first_in_row_) buf_[used_++] = ',';
  first_in_row_ = false;
  char* const at = buf_.get() + used_;
  // Whole numbers below 1000 (the zeros and reference parameters of most rows) as integers:
  // the very text the shortest form gives them, at a fraction of its cost. -0 is no integer.
  if (std::abs(v) < 1000) {  // false for NaN; the cast below is then defined
    const auto n = static_cast<int>(v);
    if (static_cast<double>(n) == v && !(v == 0 && std::signbit(v))) {
      used_ = static_cast<std::size_t>(std::to_chars(at, at + 8, n).ptr - buf_.get());
      return;
    }
  }
  const auto res = std::to_chars(at, buf_.get() + kBufferSize, v);
  used_ = static_cast<std::size_t>(res.ptr - buf_.get());
}

void CsvWriter::value(unsigned v) {
  if (used_ + 16 > kBufferSize) flush_buffer();
  if (!first_in_row_) buf_[used_++] = ',';
  first_in_row_ = false;
  const auto res = std::to_chars(buf_.get() + used_, buf_.get() + kBufferSize, v);
  used_ = static_cast<std::size_t>(res.ptr - buf_.get());
}

void CsvWriter::end_row() {
  if (used_ + 1 > kBufferSize) flush_buffer();
  buf_[used_++] = '\n';
  first_in_row_ = true;
}

void CsvWriter::flush_buffer() {
  if (used_ > 0 && file_ != nullptr) {
    if (std::fwrite(buf_.get(), 1, used_, file_) != used_)
      throw std::runtime_error(path_ + ": write failed");
  }
  used_ = 0;
}

void CsvWriter::close() {
  if (file_ == nullptr) return;
  flush_buffer();
  const bool bad = std::fclose(file_) != 0;
  file_ = nullptr;
  if (bad) throw std::runtime_error(path_ + ": write failed");
}

}  // namespace motioncue::offline
