// --cpus: the CPU list a service is pinned to, and its errors.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "motioncue/service/service.hpp"

namespace motioncue::service {
namespace {

std::string error_of(const std::string& text, int count) {
  try {
    parse_cpu_list(text, count);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(CpuList, NumbersRangesAndListsSortedWithoutRepeats) {
  EXPECT_EQ(parse_cpu_list("0", 2), std::vector<int>({0}));
  EXPECT_EQ(parse_cpu_list("0-1", 2), std::vector<int>({0, 1}));
  EXPECT_EQ(parse_cpu_list("5,1-3,2", 8), std::vector<int>({1, 2, 3, 5}));
  EXPECT_EQ(parse_cpu_list("3-3", 4), std::vector<int>({3}));
}

TEST(CpuList, RefusesWhatNamesNoCpuOfThisComputer) {
  EXPECT_EQ(error_of("2", 2), "CPU 2 does not exist (this computer has 2: 0-1)");
  EXPECT_EQ(error_of("0-7", 2), "CPU 7 does not exist (this computer has 2: 0-1)");
  EXPECT_EQ(error_of("1-0", 2), "'1-0' is an empty range");
  for (const char* bad : {"", "a", "-1", "0,", ",0", "1-", "0x1", "1 ", "99999"})
    EXPECT_NE(error_of(bad, 2), "") << "'" << bad << "'";
  EXPECT_EQ(error_of("0,x", 2), "'x' is not a CPU number or range N-M");
}

}  // namespace
}  // namespace motioncue::service
