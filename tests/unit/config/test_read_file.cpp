#include "motioncue/files/read_file.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fstream>

#include "motioncue/config/config_error.hpp"
#include "motioncue/config/washout_yaml.hpp"
#include "motioncue/config/yaml_util.hpp"

namespace motioncue::files {
namespace {

std::string temp(const std::string& name) {
  return ::testing::TempDir() + "/read_file_" + name + "_" + std::to_string(::getpid());
}

std::string error_of(const std::string& path, std::size_t max = kMaxConfigBytes) {
  try {
    read_regular_file(path, max);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

// What no loader may read: a device that never ends, a FIFO nobody writes (refused at once, not
// waited on), a directory, a file over the bound; a missing file says so.
TEST(ReadRegularFile, RefusesWhatIsNotABoundedRegularFile) {
  EXPECT_EQ(error_of("/dev/zero"), "/dev/zero: not a regular file");
  const std::string fifo = temp("fifo");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(error_of(fifo), fifo + ": not a regular file");
  ::unlink(fifo.c_str());
  EXPECT_EQ(error_of("/"), "/: not a regular file");
  const std::string big = temp("big");
  std::ofstream(big) << std::string(3000, 'x');
  EXPECT_EQ(error_of(big, 2 << 10), big + ": larger than 0 MiB");
  EXPECT_EQ(read_regular_file(big, 4 << 10).size(), 3000u);
  ::unlink(big.c_str());
  EXPECT_NE(error_of("/nonexistent/x.yaml").find("/nonexistent/x.yaml: cannot open file"),
            std::string::npos);
}

// The loaders use it: a set "file" that is a device is refused with the path.
TEST(ReadRegularFile, TheLoadersUseIt) {
  try {
    config::load_param_set("/dev/zero");
    FAIL() << "loaded /dev/zero";
  } catch (const config::ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "/dev/zero: not a regular file");
  }
}

// A key given twice in one mapping (yaml-cpp would take the first and ignore the second) is an
// error naming the file, the line of the repeat, and the first.
TEST(YamlDuplicates, ARepeatedKeyIsAnErrorByLine) {
  try {
    config::YamlDoc::parse("name: a\nlimits:\n  x: 1\n  y: 2\n  x: 3\n", "set.yaml");
    FAIL() << "accepted a duplicate key";
  } catch (const config::ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "set.yaml:5: x: duplicate key (first on line 3)");
  }
  EXPECT_NO_THROW(config::YamlDoc::parse("a:\n  x: 1\nb:\n  x: 2\n", "ok.yaml"));
}

}  // namespace
}  // namespace motioncue::files
