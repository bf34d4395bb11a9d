#pragma once

#include <string>
#include <vector>

namespace motioncue::test {

inline std::string washout_config(const std::string& name) {
  return std::string(MOTIONCUE_CONFIG_DIR) + "/washout/" + name + ".yaml";
}

inline const std::vector<std::string>& all_configurations() {
  static const std::vector<std::string> names{"CW",    "AW2G",  "AW2F",  "AW2GF", "AW4G",
                                              "AW4F",  "AW4GF", "AW6G",  "AW6F",  "AW6GF",
                                              "AWPLG", "AWPLF", "AWPLGF"};
  return names;
}

inline std::vector<std::string> adaptive_configurations() {
  const auto& all = all_configurations();
  return {all.begin() + 1, all.end()};
}

}  // namespace motioncue::test
