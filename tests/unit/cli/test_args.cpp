// The options' ranges, checked in one place: a value outside is refused naming the option and
// its bounds (an open lower bound too), from the command line (bad usage) and from --config's
// file (bad configuration, by file and line); the help shows the bounds.
#include "motioncue/cli/args.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

namespace motioncue::cli {
namespace {

Args declared() {
  Args a("prog", "a test");
  a.option("--rate", "HZ", "loop rate", "500").range("--rate", 10, 5000, "Hz");
  a.option("--fade", "S", "fade", "1").range("--fade", 0, 30, "s", /*lo_open=*/true);
  return a;
}

bool parse(Args& a, std::vector<std::string> words) {
  std::vector<char*> argv;
  words.insert(words.begin(), "prog");
  for (auto& w : words) argv.push_back(w.data());
  return a.parse(static_cast<int>(argv.size()), argv.data());
}

std::string refusal(Args& a, const std::string& name) {
  try {
    a.get_double(name);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(Args, ARangedOptionRefusesAValueOutsideItsBoundsByName) {
  Args a = declared();
  ASSERT_TRUE(parse(a, {"--rate", "5001", "--fade", "0"}));
  EXPECT_EQ(refusal(a, "--rate"), "--rate: must be in [10, 5000] Hz");
  EXPECT_EQ(refusal(a, "--fade"), "--fade: must be in (0, 30] s");
  Args ok = declared();
  ASSERT_TRUE(parse(ok, {"--rate", "10", "--fade", "30"}));
  EXPECT_EQ(ok.get_double("--rate"), 10);
  EXPECT_EQ(ok.get_double("--fade"), 30);
  EXPECT_NE(ok.help().find("loop rate, in [10, 5000] Hz (default 500)"), std::string::npos)
      << ok.help();
  EXPECT_THROW(ok.range("--nothing", 0, 1), std::logic_error);
}

TEST(Args, AValueFromTheConfigFileOutsideItsBoundsIsNamedByFileAndLine) {
  char path[] = "/tmp/motioncue-args-XXXXXX";
  const int fd = ::mkstemp(path);
  ASSERT_GE(fd, 0);
  ::close(fd);
  std::ofstream(path) << "fade: 1\nrate: 2\n";
  Args a = declared();
  ASSERT_TRUE(parse(a, {}));
  a.apply_config_file(path);
  EXPECT_THROW(a.get_double("--rate"), FileError);
  EXPECT_EQ(refusal(a, "--rate"), std::string(path) + ":2: rate: must be in [10, 5000] Hz");
  ::unlink(path);
}

}  // namespace
}  // namespace motioncue::cli
