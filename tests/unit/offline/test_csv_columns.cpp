// CSV columns declared with their values: the header and every row come from one table.
#include <gtest/gtest.h>

#include <array>
#include <fstream>
#include <sstream>
#include <string>

#include "motioncue/offline/csv_columns.hpp"
#include "motioncue/offline/runner.hpp"
#include "run_command.hpp"

namespace motioncue::offline {
namespace {

struct Sample {
  double t;
  std::array<double, 3> v;
  unsigned mode;
};

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(CsvColumns, TheHeaderAndEveryRowComeFromOneTable) {
  CsvColumns<Sample> c;
  c.add("t", [](const Sample& s, std::size_t) { return s.t; })
      .add_each("v", 3, [](const Sample& s, std::size_t i) { return s.v[i]; })
      .add_each({"a", "b"}, [](const Sample& s, std::size_t i) { return s.v[2 - i]; })
      .add(
          "mode", [](const Sample& s, std::size_t) { return static_cast<double>(s.mode); },
          CsvKind::kWhole);
  EXPECT_EQ(c.size(), 7u);
  const std::string path = test::temp_path("csv_columns") + ".csv";
  {
    CsvWriter w(path);
    c.header(w);
    c.write(w, {0.5, {1.25, -2, 3e-9}, 4});
    c.write(w, {1, {0, 0, 0}, 0});
    w.close();
  }
  EXPECT_EQ(read(path), "t,v1,v2,v3,a,b,mode\n0.5,1.25,-2,3e-09,3e-09,-2,4\n1,0,0,0,0,0,0\n");
}

// The offline runner's columns: the washout's always, the actuators' and the base's when they run.
TEST(CsvColumns, TheOfflineRunnersColumnsFollowItsStages) {
  EXPECT_EQ(output_columns(false).size(), 31u);
  EXPECT_EQ(output_columns(true).size(), 31u + 7u);
  const auto all = output_columns(true, true);
  ASSERT_EQ(all.size(), 31u + 7u + 7u);
  EXPECT_EQ(all.front(), "t");
  EXPECT_EQ(all[30], "P_z4");
  EXPECT_EQ(all[37], "limited");
  EXPECT_EQ(all.back(), "mode");
}

}  // namespace
}  // namespace motioncue::offline
