// The deployment files: the systemd units rendered for a prefix are valid and sandboxed
// (systemd-analyze verify, and security at most 5), and every example service file is valid;
// --cpus pins every thread of a service.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <fstream>

#include "config_files.hpp"
#include "run_command.hpp"
#include "suite_fixture.hpp"

namespace motioncue::test {
namespace {

const std::string kSource = MOTIONCUE_SOURCE_DIR;

// "→ Overall exposure level for X.service: 1.9 OK": 1.9; -1 when not found.
double exposure(const std::string& report) {
  const std::string key = "Overall exposure level for ";
  const auto at = report.find(key);
  if (at == std::string::npos) return -1;
  const auto colon = report.find(": ", at);
  return colon == std::string::npos ? -1 : std::atof(report.c_str() + colon + 2);
}

// The "Cpus_allowed_list" of every thread of a process.
std::vector<std::string> thread_cpus(pid_t pid) {
  std::vector<std::string> out;
  const std::string key = "Cpus_allowed_list:\t";
  for (const auto& [tid, status] : thread_files(pid, "status")) {
    const auto at = status.find(key);
    if (at == std::string::npos) continue;
    const auto from = at + key.size();
    out.push_back(status.substr(from, status.find('\n', from) - from));
  }
  return out;
}

// --cpus takes before the participant: every thread of the service, Fast DDS's included, keeps
// to the CPU it names (the last CPU of this computer, so that it is not the default).
TEST(Deploy, CpusPinsEveryThreadOfAService) {
  Suite s(61, "cpus");
  const long last = ::sysconf(_SC_NPROCESSORS_ONLN) - 1;
  Child& w =
      s.start_ready("washout", {"--params", washout_config("CW"), "--cpus", std::to_string(last)});
  ASSERT_TRUE(w.wait_for("on CPUs " + std::to_string(last), std::chrono::seconds(5)));
  const auto cpus = thread_cpus(w.pid());
  EXPECT_GT(cpus.size(), 3u) << "Fast DDS's threads should be there";
  for (const std::string& c : cpus) EXPECT_EQ(c, std::to_string(last));
}

TEST(Deploy, TheUnitsForAPrefixAreValidAndSandboxed) {
  Suite s(0, "units");
  // A prefix whose bin/ holds the built executables, as install.sh would make it.
  const std::string prefix = s.dir() + "/prefix", units = s.dir() + "/units";
  ASSERT_EQ(run_command("mkdir -p " + prefix + "/bin && ln -s " + bin("motioncue-platform") + " " +
                        prefix + "/bin/")
                .exit_code,
            0);
  const CommandResult r =
      run_command(kSource + "/deploy/systemd/render.sh " + prefix + " " + units);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // The template as one of its instances.
  ASSERT_EQ(
      run_command("cp " + units + "/motioncue@.service " + units + "/motioncue@platform.service")
          .exit_code,
      0);
  const std::string text = run_command("cat " + units + "/motioncue@platform.service").output;
  EXPECT_NE(text.find("ExecStart=" + prefix + "/bin/motioncue-%i"), std::string::npos) << text;
  EXPECT_NE(text.find("Environment=MOTIONCUE_REQUIRE_SECURITY=1"), std::string::npos)
      << "a unit's service must refuse to run without security by default:\n"
      << text;
  EXPECT_EQ(text.find("@PREFIX@"), std::string::npos) << text;
  EXPECT_NE(text.find("User=motioncue-%i"), std::string::npos) << "each service its own user";
  EXPECT_NE(text.find("StateDirectory=motioncue/%i"), std::string::npos);

  for (const std::string unit :
       {"motioncue@platform.service", "motioncue-discovery-server.service"}) {
    const CommandResult v = run_command("systemd-analyze verify " + units + "/" + unit);
    EXPECT_EQ(v.exit_code, 0) << unit << ":\n" << v.output;
    const CommandResult sec =
        run_command("systemd-analyze security --offline=yes --no-pager " + units + "/" + unit);
    const double level = exposure(sec.output);
    EXPECT_GE(level, 0) << sec.output;
    EXPECT_LE(level, 5.0) << unit << ":\n" << sec.output;
  }
}

TEST(Deploy, EveryExampleServiceFileIsValid) {
  // Secured as shipped: each with this test's PKI in place of /etc/motioncue/security (the
  // command line wins), under the unit's default that refuses to run without security.
  Suite s(0, "bad_example");
  const std::string pki = s.dir() + "/pki";
  ASSERT_EQ(run_command(kSource + "/deploy/security/make-pki.sh " + pki).exit_code, 0);
  for (const std::string svc : {"flight", "flightgear", "washout", "actuators", "platform",
                                "supervisor", "record", "station"}) {
    const std::string line = "MOTIONCUE_REQUIRE_SECURITY=1 " + bin("motioncue-" + svc) +
                             " --config " + kSource + "/deploy/etc/" + svc + ".yaml";
    const CommandResult r = run_command(line + " --security " + pki + " --check");
    EXPECT_EQ(r.exit_code, 0) << svc << ": " << r.output;
    // And each file asks for security (not in a comment).
    EXPECT_EQ(run_command("grep -qx 'security: /etc/motioncue/security' " + kSource +
                          "/deploy/etc/" + svc + ".yaml")
                  .exit_code,
              0)
        << svc;
  }
  // And --check finds what is wrong in a file, by file, line and key.
  const std::string bad = s.dir() + "/platform.yaml";
  ASSERT_EQ(run_command("printf 'domain: 7\\ntransport: lna\\n' > " + bad).exit_code, 0);
  const CommandResult r = run_command(bin("motioncue-platform") + " --config " + bad + " --check");
  EXPECT_EQ(r.exit_code, 1) << "bad configuration (from the file), not bad usage";
  EXPECT_NE(r.output.find(bad + ":2: transport: transport 'lna' is not udp, shm or lan"),
            std::string::npos)
      << r.output;
  // A key given twice: the second would be ignored silently.
  ASSERT_EQ(run_command("printf 'domain: 7\\nrealtime: true\\ndomain: 8\\n' > " + bad).exit_code,
            0);
  const CommandResult d = run_command(bin("motioncue-platform") + " --config " + bad + " --check");
  EXPECT_EQ(d.exit_code, 1);
  EXPECT_NE(d.output.find(bad + ":3: 'domain': duplicate key (first on line 1)"), std::string::npos)
      << d.output;
}

// One compromised service or account cannot act as another: a computer's bundle installed by
// install-security.sh leaves no CA key anywhere, gives each role's key to its own user alone
// (0400), the instructor's to the operator's account, and everything else to root, read-only. A
// service runs with its own identity, not with another's (unreadable, and not its own), and the
// CA's directory, or root as the operator, is refused.
TEST(Deploy, AnInstalledBundleGivesEachKeyToItsOwnUserAlone) {
  if (::geteuid() != 0) GTEST_SKIP() << "needs root (users and ownership)";
  Suite s(72, "install_security");
  // The users deploy/install.sh makes, and an operator account.
  ASSERT_EQ(
      run_command("getent group motioncue >/dev/null || groupadd --system motioncue").exit_code, 0);
  for (const char* u : {"motioncue-platform", "motioncue-washout", "motioncue-test-operator"})
    ASSERT_EQ(run_command(std::string("getent passwd ") + u + " >/dev/null || useradd --system " +
                          "--gid motioncue --no-create-home --shell /usr/sbin/nologin " + u)
                  .exit_code,
              0);
  const std::string pki = s.dir() + "/offline", bundle = s.dir() + "/bundle",
                    dest = s.dir() + "/etc-security";
  ASSERT_EQ(run_command(kSource + "/deploy/security/make-pki.sh " + pki).exit_code, 0);
  ASSERT_EQ(run_command(kSource + "/deploy/security/make-pki.sh bundle " + pki + " " + bundle +
                        " platform washout instructor")
                .exit_code,
            0);
  const std::string install = kSource + "/deploy/install-security.sh ";
  const CommandResult root = run_command(install + bundle + " --dest " + dest + " --operator root");
  EXPECT_EQ(root.exit_code, 1) << root.output;
  const CommandResult ca = run_command(install + pki + " --dest " + dest + " --operator x");
  EXPECT_EQ(ca.exit_code, 1) << ca.output;
  EXPECT_NE(ca.output.find("holds the CA's key"), std::string::npos) << ca.output;
  const CommandResult ok =
      run_command(install + bundle + " --dest " + dest + " --operator motioncue-test-operator");
  ASSERT_EQ(ok.exit_code, 0) << ok.output;

  EXPECT_EQ(run_command("find " + dest + " -name 'ca.key*' -o -name index.txt").output, "");
  const auto owner_mode = [&](const std::string& f) {
    return run_command("stat -c '%U %a' " + dest + "/" + f).output;
  };
  EXPECT_EQ(owner_mode("platform/key.pem"), "motioncue-platform 400\n");
  EXPECT_EQ(owner_mode("washout/key.pem"), "motioncue-washout 400\n");
  EXPECT_EQ(owner_mode("instructor/key.pem"), "motioncue-test-operator 400\n");
  EXPECT_EQ(owner_mode("platform/cert.pem"), "root 644\n");
  EXPECT_EQ(owner_mode("ca.pem"), "root 644\n");
  EXPECT_EQ(owner_mode("platform"), "root 755\n");
  const auto as = [&](const std::string& user, const std::string& cmd) {
    return run_command("runuser -u " + user + " -- " + cmd);
  };
  EXPECT_EQ(as("motioncue-platform", "cat " + dest + "/platform/key.pem").exit_code, 0);
  EXPECT_NE(as("motioncue-washout", "cat " + dest + "/platform/key.pem").exit_code, 0);
  EXPECT_NE(as("motioncue-platform", "cat " + dest + "/instructor/key.pem").exit_code, 0);
  // Each service with its own identity; never with another's.
  const std::string check =
      bin("motioncue-platform") + " --domain 72 --security " + dest + " --check";
  const CommandResult own = as("motioncue-platform", check);
  EXPECT_EQ(own.exit_code, 0) << own.output;
  const CommandResult other = as("motioncue-washout", check);
  EXPECT_EQ(other.exit_code, 1) << other.output;
  const CommandResult by_root = run_command(check);
  EXPECT_EQ(by_root.exit_code, 1) << "root may read it, but it is not root's: " << by_root.output;
  EXPECT_NE(by_root.output.find("belongs to another user"), std::string::npos) << by_root.output;
}

}  // namespace
}  // namespace motioncue::test
