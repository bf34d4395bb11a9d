// Reads a numeric CSV with a header row into columns, for checking what the tools wrote.
#pragma once

#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace motioncue::test {

struct Table {
  std::vector<std::string> header;
  std::map<std::string, std::vector<double>> col;
  std::size_t rows = 0;
  const std::vector<double>& operator[](const std::string& name) const {
    const auto it = col.find(name);
    if (it == col.end()) throw std::out_of_range("no column " + name);
    return it->second;
  }
};

inline Table read_table(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  Table t;
  std::string line;
  std::getline(in, line);
  std::stringstream hs(line);
  for (std::string c; std::getline(hs, c, ',');) t.header.push_back(c);
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::stringstream ls(line);
    std::size_t i = 0;
    for (std::string v; std::getline(ls, v, ',') && i < t.header.size(); ++i)
      t.col[t.header[i]].push_back(std::stod(v));
    ++t.rows;
  }
  return t;
}

}  // namespace motioncue::test
