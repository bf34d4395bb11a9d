// A CSV's columns declared with their values: each column's name beside the function that gives
// its value from the row's source, so that a header and its rows cannot drift apart. The
// recorder and the offline runner declare their files with it.
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "motioncue/offline/csv.hpp"

namespace motioncue::offline {

// How a column's value is written: a real number, or a whole one (a flag, a mode, a mask).
enum class CsvKind { kReal, kWhole };

template <typename Row>
class CsvColumns {
 public:
  // The value of a column: element `index` of what it reads (0 for a scalar).
  using Get = double (*)(const Row&, std::size_t index);
  using Kind = CsvKind;

  CsvColumns& add(std::string name, Get get, Kind kind = Kind::kReal) {
    columns_.push_back({std::move(name), get, 0, kind});
    return *this;
  }
  // n columns, stem + first .. stem + (first + n - 1), reading elements 0 .. n - 1.
  CsvColumns& add_each(const std::string& stem, std::size_t n, Get get, int first = 1,
                       Kind kind = Kind::kReal) {
    for (std::size_t i = 0; i < n; ++i)
      columns_.push_back({stem + std::to_string(first + static_cast<int>(i)), get, i, kind});
    return *this;
  }
  // One column per name, reading elements 0 .. names.size() - 1.
  CsvColumns& add_each(const std::vector<std::string>& names, Get get, Kind kind = Kind::kReal) {
    for (std::size_t i = 0; i < names.size(); ++i) columns_.push_back({names[i], get, i, kind});
    return *this;
  }

  std::vector<std::string> names() const {
    std::vector<std::string> out;
    out.reserve(columns_.size());
    for (const auto& c : columns_) out.push_back(c.name);
    return out;
  }
  std::size_t size() const { return columns_.size(); }

  void header(CsvWriter& w) const { w.header(names()); }
  // One row: every column's value, then the end of the row.
  void write(CsvWriter& w, const Row& row) const {
    for (const auto& c : columns_) {
      const double v = c.get(row, c.index);
      if (c.kind == Kind::kWhole)
        w.value(static_cast<unsigned>(v));
      else
        w.value(v);
    }
    w.end_row();
  }

 private:
  struct Column {
    std::string name;
    Get get;
    std::size_t index;
    Kind kind;
  };
  std::vector<Column> columns_;
};

}  // namespace motioncue::offline
