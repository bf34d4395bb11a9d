// CSV input (aircraft motion) and output (one row per step) for the offline runner and the
// recorder. Errors are std::runtime_error "FILE:LINE: what is wrong".
#pragma once

#include <cstdio>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "motioncue/offline/track.hpp"

namespace motioncue::offline {

// Header `t,fx,fy,fz,p,q,r`, then optionally any of `on_ground,touchdown,turbulence`; every
// value finite; time strictly increasing with a uniform step.
Track read_track_csv(const std::string& path);
Track parse_track_csv(std::string_view text, const std::string& source);

// Buffered writer of numeric rows; numbers are written so that they read back exactly.
class CsvWriter {
 public:
  explicit CsvWriter(const std::string& path);  // throws on failure to open
  ~CsvWriter();
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;

  void header(const std::vector<std::string>& columns);
  void value(double v);
  void value(unsigned v);
  void end_row();
  void close();  // flushes; throws on a write error

 private:
  void flush_buffer();
  std::FILE* file_ = nullptr;
  std::string path_;
  static constexpr std::size_t kBufferSize = 1 << 20;
  std::unique_ptr<char[]> buf_;
  std::size_t used_ = 0;
  bool first_in_row_ = true;
};

}  // namespace motioncue::offline
