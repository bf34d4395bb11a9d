// Reading a whole input file, bounded: what every loader of configuration, scenarios and tracks
// uses, so that no file can make a process allocate without end (/dev/zero) or block for ever
// (a FIFO nobody writes).
#pragma once

#include <cstddef>
#include <string>

namespace motioncue::files {

inline constexpr std::size_t kMaxConfigBytes = std::size_t{4} << 20;   // YAML: 4 MiB
inline constexpr std::size_t kMaxTrackBytes = std::size_t{512} << 20;  // CSV tracks: 512 MiB

// The whole of a regular file of at most max_bytes. Throws std::runtime_error "PATH: ..." when
// it cannot be opened, is not a regular file (a FIFO, a device, a directory: refused without
// waiting on it), or is larger.
std::string read_regular_file(const std::string& path, std::size_t max_bytes);

}  // namespace motioncue::files
