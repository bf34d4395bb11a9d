// The credential check names each way a role's credentials fail (against PKIs that
// deploy/security/make-pki.sh makes, altered one way per case), and passes good ones.
#include "motioncue/dds/credentials.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include "run_command.hpp"

namespace motioncue::test {
namespace {

using bus::CredentialFault;

const std::string kMakePki = std::string(MOTIONCUE_SOURCE_DIR) + "/deploy/security/make-pki.sh";

class Credentials : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/motioncue-credentials-XXXXXX";
    ASSERT_NE(::mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override { run_command("rm -rf " + dir_); }
  std::string pki(const std::string& name, const std::string& flags = "") {
    const std::string d = dir_ + "/" + name;
    const CommandResult r = run_command(kMakePki + " " + d + " " + flags);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return d;
  }
  static bus::CredentialCheck check(const std::string& d, const std::string& role, int domain = 7,
                                    std::time_t now = std::time(nullptr)) {
    return bus::check_credentials(bus::security_files(d, role), domain, now);
  }
  std::string dir_;
};

constexpr std::time_t kDay = 24 * 3600;

TEST_F(Credentials, GoodCredentialsPassAndTheirPermissionsAreKept) {
  const std::string d = pki("good");
  const bus::CredentialCheck c = check(d, "instructor");
  EXPECT_TRUE(c.ok()) << c.reason;
  EXPECT_NE(c.permissions_xml.find("motioncue/motion_command"), std::string::npos);
}

TEST_F(Credentials, ACertificateBeforeOrAfterItsValidityIsNamedSo) {
  const std::string d = pki("good", "--role-days 30");
  const bus::CredentialCheck early = check(d, "platform", 7, std::time(nullptr) - 10 * kDay);
  EXPECT_EQ(early.fault, CredentialFault::kNotYetValid) << early.reason;
  EXPECT_NE(early.reason.find("not valid until"), std::string::npos) << early.reason;
  const bus::CredentialCheck late = check(d, "platform", 7, std::time(nullptr) + 40 * kDay);
  EXPECT_EQ(late.fault, CredentialFault::kExpired) << late.reason;
  EXPECT_NE(late.reason.find("expired"), std::string::npos) << late.reason;
  EXPECT_NE(late.reason.find("platform/cert.pem"), std::string::npos) << late.reason;
}

TEST_F(Credentials, ACertificateOfAnotherCaIsNamedSo) {
  const std::string d = pki("good"), rogue = pki("rogue");
  ASSERT_EQ(run_command("cp " + rogue + "/platform/cert.pem " + rogue + "/platform/key.pem " + d +
                        "/platform/")
                .exit_code,
            0);
  const bus::CredentialCheck c = check(d, "platform");
  // make-pki.sh gives every CA the same name: told apart by its key identifier or signature.
  EXPECT_TRUE(c.fault == CredentialFault::kOtherCa || c.fault == CredentialFault::kBadSignature)
      << c.reason;
  EXPECT_NE(c.reason.find("ca.pem"), std::string::npos) << c.reason;
}

TEST_F(Credentials, ARevokedCertificateIsNamedSo) {
  const std::string d = pki("good");
  ASSERT_EQ(run_command(kMakePki + " revoke " + d + " instructor").exit_code, 0);
  const bus::CredentialCheck c = check(d, "instructor");
  EXPECT_EQ(c.fault, CredentialFault::kRevoked) << c.reason;
  EXPECT_NE(c.reason.find("crl.pem"), std::string::npos) << c.reason;
  EXPECT_TRUE(check(d, "platform").ok()) << "only the revoked one is refused";
}

TEST_F(Credentials, AKeyThatIsNotTheCertificatesIsNamedSo) {
  const std::string d = pki("good");
  ASSERT_EQ(run_command("cp " + d + "/washout/key.pem " + d + "/platform/key.pem").exit_code, 0);
  EXPECT_EQ(check(d, "platform").fault, CredentialFault::kKeyMismatch);
}

TEST_F(Credentials, AlteredPermissionsAreABadSignature) {
  const std::string d = pki("good");
  // The recorder's grant, edited to let it publish motion commands, without the CA's signature.
  ASSERT_EQ(run_command("sed -i 's#<topic>motioncue/\\*</topic>#<topic>*</topic>#' " + d +
                        "/recorder/permissions.p7s")
                .exit_code,
            0);
  const bus::CredentialCheck c = check(d, "recorder");
  EXPECT_EQ(c.fault, CredentialFault::kBadSignature) << c.reason;
  EXPECT_NE(c.reason.find("permissions.p7s"), std::string::npos) << c.reason;
}

TEST_F(Credentials, ADomainOutsideTheGovernanceIsNamedSo) {
  const std::string d = pki("narrow", "--domains 5-6");
  EXPECT_TRUE(check(d, "platform", 6).ok());
  const bus::CredentialCheck c = check(d, "platform", 7);
  EXPECT_EQ(c.fault, CredentialFault::kOtherDomain) << c.reason;
  EXPECT_NE(c.reason.find("domain 7"), std::string::npos) << c.reason;
}

TEST_F(Credentials, ATopicOutsideTheGrantIsNamedWithTheRole) {
  const std::string d = pki("good");
  const bus::CredentialCheck rec = check(d, "recorder");
  ASSERT_TRUE(rec.ok()) << rec.reason;
  const bus::CredentialCheck pub =
      bus::check_topic(rec.permissions_xml, "recorder", "motioncue/motion_command", true);
  EXPECT_EQ(pub.fault, CredentialFault::kTopicNotPermitted);
  EXPECT_NE(pub.reason.find("'recorder'"), std::string::npos) << pub.reason;
  EXPECT_TRUE(
      bus::check_topic(rec.permissions_xml, "recorder", "motioncue/motion_command", false).ok())
      << "the recorder subscribes motioncue/*";
  const bus::CredentialCheck ins = check(d, "instructor");
  EXPECT_TRUE(
      bus::check_topic(ins.permissions_xml, "instructor", "motioncue/motion_command", true).ok());
}

// The bench's identity, a measuring tool's, is granted the test domains (90-101) only.
TEST_F(Credentials, TheBenchIsGrantedTheTestDomainsOnly) {
  const std::string d = pki("bench", "--bench");
  EXPECT_TRUE(check(d, "bench", 95).ok()) << check(d, "bench", 95).reason;
  const bus::CredentialCheck c = check(d, "bench", 7);
  EXPECT_EQ(c.fault, CredentialFault::kOtherDomain) << c.reason;
  EXPECT_TRUE(check(d, "platform", 7).ok()) << "the services keep every domain";
  const CommandResult none = run_command(kMakePki + " " + dir_ + "/low --bench --domains 0-20");
  EXPECT_NE(none.exit_code, 0) << none.output;
  EXPECT_NE(none.output.find("no test domain"), std::string::npos) << none.output;
}

// After creation, security asked for must be what is in force: a property named first by
// someone else (dds.sec.auth.plugin=none turned authentication off), one missing, or one beside
// them, is named.
TEST(SecurityInForce, AnyDifferenceFromWhatWasAskedIsNamed) {
  eprosima::fastdds::dds::DomainParticipantQos asked;
  asked.properties().properties().emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
  asked.properties().properties().emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
  EXPECT_EQ(bus::security_not_in_force(asked, asked), "");

  auto first_none = asked;
  auto& props = first_none.properties().properties();
  props.insert(props.begin(), {"dds.sec.auth.plugin", "none"});
  EXPECT_EQ(bus::security_not_in_force(asked, first_none), "dds.sec.auth.plugin");

  eprosima::fastdds::dds::DomainParticipantQos missing;
  missing.properties().properties().emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
  EXPECT_EQ(bus::security_not_in_force(asked, missing), "dds.sec.crypto.plugin");

  auto extra = asked;
  extra.properties().properties().emplace_back("dds.sec.access.plugin", "x");
  EXPECT_EQ(bus::security_not_in_force(asked, extra), "dds.sec.*");
  EXPECT_EQ(bus::security_not_in_force(eprosima::fastdds::dds::DomainParticipantQos{},
                                       eprosima::fastdds::dds::DomainParticipantQos{}),
            "dds.sec.*")
      << "nothing asked for is no security in force";
}

}  // namespace
}  // namespace motioncue::test
