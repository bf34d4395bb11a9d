#include "motioncue/service/stored_set.hpp"

#include <pwd.h>
#include <unistd.h>

#include <chrono>
#include <ctime>
#include <vector>

#include "motioncue/service/convert.hpp"
#include "motioncue/text/quote.hpp"

namespace motioncue::service {

std::string whoami() {
  char host[256] = "?";
  ::gethostname(host, sizeof host - 1);
  const passwd* pw = ::getpwuid(::getuid());
  std::string user = pw ? pw->pw_name : std::to_string(::getuid());
  std::string out = user + "@" + host;
  return out.size() > 40 ? out.substr(0, 40) : out;
}

std::string clock_text(std::int64_t wall_ns, const char* format) {
  const std::time_t t = static_cast<std::time_t>(wall_ns / 1'000'000'000);
  std::tm tm{};
  ::localtime_r(&t, &tm);
  char buf[40];
  std::strftime(buf, sizeof buf, format, &tm);
  return buf;
}

std::int64_t wall_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

config::ParamSetFile set_to_store(const InstructorView& v, const std::string& who,
                                  std::int64_t wall_ns) {
  washout::WashoutParams p;
  std::string why;
  params_from(v.targets.params(), v.targets.cost_order(), p, &why);
  config::ParamSetFile f{v.targets.set_name(), p, {}};
  f.notes.push_back("stored by " + who + " at " + clock_text(wall_ns, "%Y-%m-%d %H:%M:%S %Z") +
                    ", revision " + std::to_string(v.targets.revision()));
  f.notes.push_back(
      "base set " + v.targets.set_name() +
      (v.supervisor.modified() ? ", modified since (changes below)" : ", unmodified"));
  if (!v.supervisor.modified()) return f;
  std::vector<std::string> since;  // the changes since the set was last taken whole
  for (const auto& c : v.supervisor.history()) {
    if (c.what().rfind("set ", 0) == 0)
      since.clear();
    else
      since.push_back("  " + text::escaped(c.what(), 200) + " by " + text::escaped(c.who(), 64) +
                      " (says " + text::escaped(c.source(), 64) + ") at " +
                      clock_text(c.wall_time_ns()));
  }
  f.notes.insert(f.notes.end(), since.begin(), since.end());
  return f;
}

}  // namespace motioncue::service
