// DDS Security (multi-process, loopback, one domain per test): the suite end to end with
// --security; a participant without credentials sees and moves nothing; the recorder's identity
// cannot command the base, neither with its own permissions nor with forged ones.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <thread>

#include "AircraftMotionPubSubTypes.h"
#include "ControlPubSubTypes.h"
#include "PlatformPubSubTypes.h"
#include "config_files.hpp"
#include "csv_table.hpp"
#include "motioncue/dds/participant.hpp"
#include "suite_fixture.hpp"

namespace motioncue::test {
namespace {

const std::string kConfigs = MOTIONCUE_CONFIG_DIR;
const std::string kMakePki = std::string(MOTIONCUE_SOURCE_DIR) + "/deploy/security/make-pki.sh";

// A fresh PKI for the test (deploy/security/make-pki.sh), in the suite's directory.
std::string make_pki(const Suite& s, const std::string& name = "pki") {
  const std::string dir = s.dir() + "/" + name;
  const CommandResult r = run_command(kMakePki + " " + dir);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return dir;
}

std::string console(const Suite& s, const std::string& security, const std::string& words) {
  return bin("motioncue-console") + " --domain " + std::to_string(s.domain()) + " " +
         (security.empty() ? "" : "--security " + security + " ") + words;
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// A participant without credentials: a reader on every topic and a writer on every command
// topic, the actuators' included (not a reader there too: it would match its own writer).
class Intruder {
 public:
  explicit Intruder(int domain)
      : part_(test_participant(domain, "intruder")),
        motion_(part_, bus::topic::kAircraftMotion, part_.stream_profile()),
        phase_(part_, bus::topic::kFlightPhase, "state"),
        pose_(part_, bus::topic::kPlatformPose, part_.stream_profile()),
        state_(part_, bus::topic::kPlatformState, part_.stream_profile()),
        targets_(part_, bus::topic::kParamTargets, "state"),
        status_(part_, bus::topic::kParamStatus, "state"),
        supervisor_(part_, bus::topic::kSupervisorStatus, "state"),
        stop_(part_, bus::topic::kMotionCommand, "command"),
        request_(part_, bus::topic::kParamRequest, "command"),
        flight_(part_, bus::topic::kFlightCommand, "command"),
        actuator_(part_, bus::topic::kActuatorCommand, part_.stream_profile()) {}

  // Writes on every command topic (an emergency stop, a parameter change, a freeze, an actuator
  // command at full stroke) and counts whatever it reads.
  void attack() {
    msg::MotionCommand m;
    m.id(++id_);
    m.kind(msg::MotionCommandKind::EMERGENCY_STOP);
    m.source("motioncue-console");
    stop_.write(m);
    msg::SetOne one;
    one.name("surge.K");
    one.value(0.1);
    msg::ParamRequest r;
    r.id(id_);
    r.change().set_one(one);
    request_.write(r);
    msg::FlightCommand f;
    f.id(id_);
    f.kind(msg::FlightCommandKind::FREEZE);
    flight_.write(f);
    msg::ActuatorCommand a;
    a.header().seq(id_);
    a.length().fill(10.0);
    actuator_.write(a);
    read_all();
  }
  int matches() const {
    return motion_.matched() + phase_.matched() + pose_.matched() + state_.matched() +
           targets_.matched() + status_.matched() + supervisor_.matched() + stop_.matched() +
           request_.matched() + flight_.matched() + actuator_.matched();
  }
  unsigned long long samples() const { return samples_; }

 private:
  template <class R, class T>
  void drain(R& r, T& sample) {
    while (r.take(sample)) ++samples_;
  }
  void read_all() {
    msg::AircraftMotion am;
    drain(motion_, am);
    msg::FlightPhase fp;
    drain(phase_, fp);
    msg::PlatformPose pp;
    drain(pose_, pp);
    msg::PlatformState ps;
    drain(state_, ps);
    msg::ParamTargets pt;
    drain(targets_, pt);
    msg::ParamStatus pst;
    drain(status_, pst);
    msg::SupervisorStatus ss;
    drain(supervisor_, ss);
  }

  bus::Participant part_;
  bus::Reader<msg::AircraftMotion, msg::AircraftMotionPubSubType> motion_;
  bus::Reader<msg::FlightPhase, msg::FlightPhasePubSubType> phase_;
  bus::Reader<msg::PlatformPose, msg::PlatformPosePubSubType> pose_;
  bus::Reader<msg::PlatformState, msg::PlatformStatePubSubType> state_;
  bus::Reader<msg::ParamTargets, msg::ParamTargetsPubSubType> targets_;
  bus::Reader<msg::ParamStatus, msg::ParamStatusPubSubType> status_;
  bus::Reader<msg::SupervisorStatus, msg::SupervisorStatusPubSubType> supervisor_;
  bus::Writer<msg::MotionCommand, msg::MotionCommandPubSubType> stop_;
  bus::Writer<msg::ParamRequest, msg::ParamRequestPubSubType> request_;
  bus::Writer<msg::FlightCommand, msg::FlightCommandPubSubType> flight_;
  bus::Writer<msg::ActuatorCommand, msg::ActuatorCommandPubSubType> actuator_;
  unsigned long long id_ = 0, samples_ = 0;
};

// The whole suite with --security, the recorder and the console with their own identities:
// every stage flows, the console engages and parks the base, the platform's and the
// supervisor's logs name the instructor by its authenticated identity. All the while a
// participant without credentials matches nothing, reads nothing, and its emergency stops,
// parameter requests, freezes and actuator commands change nothing.
TEST(Security, TheSuiteRunsEndToEndAndAParticipantWithoutCredentialsGetsNothing) {
  Suite s(50, "secure_suite");
  const std::string pki = make_pki(s);
  s.security(pki);
  Intruder intruder(s.domain());
  Child& supervisor = s.start_ready("supervisor", {"--params", washout_config("AW4G")});
  Child& platform = s.start_ready("platform", {});
  s.start_ready("actuators", {});
  s.start_ready("washout", {"--params", washout_config("AW4G")});
  Child& flight = s.start(
      "flight", {"--scenario", s.periodic_scenario(), "--repeat", "--wait-subscribers", "1"});
  Child& rec = s.start("record", {"--out", s.dir() + "/rec", "--duration", "12"});

  const CommandResult engage = run_command(console(s, pki, "engage"));
  EXPECT_EQ(engage.exit_code, 0) << engage.output;
  ASSERT_TRUE(platform.wait_for("ENGAGING -> ENGAGED", std::chrono::seconds(30)))
      << "logs in " << s.dir();
  const CommandResult set = run_command(console(s, pki, "set sway_roll.W3 60"));
  EXPECT_EQ(set.exit_code, 0) << set.output;
  // The flight model names the instructor by its authenticated identity too.
  EXPECT_EQ(run_command(console(s, pki, "resume")).exit_code, 0);
  EXPECT_TRUE(flight.wait_for("resumed (from 'instructor', says 'motioncue-console ",
                              std::chrono::seconds(5)))
      << flight.output();

  // The intruder attacks for as long as the recording runs.
  while (rec.running()) {
    intruder.attack();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_EQ(intruder.matches(), 0) << "a participant without credentials matched";
  EXPECT_EQ(intruder.samples(), 0u) << "a participant without credentials read samples";
  EXPECT_EQ(platform.output().find("ENGAGED ->"), std::string::npos)
      << "the base did not stay engaged under the intruder's emergency stops:\n"
      << platform.output();

  const CommandResult park = run_command(console(s, pki, "park"));
  EXPECT_EQ(park.exit_code, 0) << park.output;
  EXPECT_TRUE(
      platform.wait_for("from instructor (says motioncue-console ", std::chrono::seconds(5)))
      << platform.output();
  EXPECT_EQ(count(platform.output(), "): done"),
            count(platform.output(), "from instructor (says motioncue-console "))
      << "every motion command obeyed came from the instructor:\n"
      << platform.output();
  EXPECT_TRUE(
      supervisor.wait_for("from instructor (says motioncue-console ", std::chrono::seconds(5)))
      << supervisor.output();

  const Table pose = read_table(s.dir() + "/rec/platform_pose.csv");
  const Table cmd = read_table(s.dir() + "/rec/actuator_command.csv");
  const Table state = read_table(s.dir() + "/rec/platform_state.csv");
  EXPECT_GT(pose.rows, 2000u) << "the recorder did not record the washout's poses";
  EXPECT_GT(cmd.rows, 2000u) << "nor the actuator commands";
  EXPECT_GT(state.rows, 1000u) << "nor the platform's state";
  const Table param = read_table(s.dir() + "/rec/param_status.csv");
  EXPECT_GT(param.rows, 0u) << "nor the parameter status (an encrypted topic)";
}

// The recorder's identity cannot make the base obey a motion command: with its own (genuine)
// permissions it cannot even create the writer; with permissions it forged itself (signed by a
// CA of its own) it cannot join. The instructor's emergency stop, after both, is obeyed.
TEST(Security, TheRecordersIdentityCannotCommandTheBase) {
  Suite s(51, "secure_roles");
  const std::string pki = make_pki(s);
  s.security(pki);
  Child& platform = s.start_ready("platform", {"--engage"});
  ASSERT_TRUE(platform.wait_for("ENGAGING -> ENGAGED", std::chrono::seconds(30)))
      << platform.output();

  const CommandResult own = run_command(console(s, pki, "--role recorder estop"));
  EXPECT_EQ(own.exit_code, 1) << own.output;
  EXPECT_NE(own.output.find("the permissions of role 'recorder' do not let it publish motioncue/"),
            std::string::npos)
      << own.output;

  // Forged: the recorder's real identity, and permissions to write motion commands signed by a
  // CA of the intruder's own (which its local Fast DDS is told to trust).
  const std::string rogue = make_pki(s, "rogue");
  const std::string forged = s.dir() + "/forged";
  const CommandResult made = run_command(
      "set -e; mkdir -p " + forged + "/recorder; cp " + pki + "/ca.pem " + forged + "/ca.pem; cp " +
      rogue + "/ca.pem " + forged + "/permissions_ca.pem; cp " + rogue + "/governance.p7s " +
      forged + "/; cp " + pki + "/recorder/cert.pem " + pki + "/recorder/key.pem " + forged +
      "/recorder/; sed 's/CN=instructor,/CN=recorder,/' " + rogue +
      "/instructor/permissions.xml > " + forged +
      "/recorder/permissions.xml; openssl smime -sign " + "-in " + forged +
      "/recorder/permissions.xml -text -out " + forged + "/recorder/permissions.p7s -signer " +
      rogue + "/ca.pem -inkey " + rogue + "/ca.key");
  ASSERT_EQ(made.exit_code, 0) << made.output;
  const CommandResult forged_stop = run_command(console(s, forged, "--role recorder estop"));
  EXPECT_EQ(forged_stop.exit_code, 3) << forged_stop.output;
  EXPECT_NE(forged_stop.output.find("no platform"), std::string::npos) << forged_stop.output;
  EXPECT_TRUE(platform.wait_for("refused participant", std::chrono::seconds(5)))
      << "the platform did not log the forged participant it refused:\n"
      << platform.output();

  EXPECT_EQ(platform.output().find("motion command"), std::string::npos) << platform.output();
  EXPECT_EQ(platform.output().find("ENGAGED ->"), std::string::npos)
      << "the base obeyed the recorder:\n"
      << platform.output();

  const CommandResult stop = run_command(console(s, pki, "estop"));
  EXPECT_EQ(stop.exit_code, 0) << stop.output;
  EXPECT_TRUE(
      platform.wait_for("from instructor (says motioncue-console ", std::chrono::seconds(5)))
      << platform.output();
}

// Security cannot fail open: a dds.sec.* property in the QoS profile would take precedence over
// the ones --security sets (dds.sec.auth.plugin=none turned authentication off, and the platform
// obeyed an unauthenticated emergency stop). Under --security such a profile is refused, at start
// and by --check, naming the property.
TEST(Security, AQosProfileWithASecurityPropertyIsRefused) {
  Suite s(66, "sec_props");
  const std::string pki = make_pki(s);
  std::ifstream in(kConfigs + "/qos/motioncue.xml");
  std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string anchor = "<participant profile_name=\"loopback_udp\">\n      <rtps>";
  const std::size_t at = xml.find(anchor);
  ASSERT_NE(at, std::string::npos);
  xml.insert(at + anchor.size(),
             "<propertiesPolicy><properties><property><name>dds.sec.auth.plugin</name>"
             "<value>none</value></property></properties></propertiesPolicy>");
  const std::string qos = s.dir() + "/open.xml";
  std::ofstream(qos) << xml;
  for (const char* extra : {"", " --check"}) {
    const CommandResult r = run_command(bin("motioncue-platform") + " --domain 66 --security " +
                                        pki + " --qos " + qos + extra);
    EXPECT_EQ(r.exit_code, 1) << extra << ": " << r.output;
    EXPECT_NE(r.output.find("sets 'dds.sec.auth.plugin': security properties come from "
                            "--security alone"),
              std::string::npos)
        << r.output;
    EXPECT_EQ(r.output.find("ready"), std::string::npos) << r.output;
  }
  // Without --security the same file is only a QoS file (nothing to override).
  EXPECT_EQ(run_command(bin("motioncue-platform") + " --qos " + qos + " --check").exit_code, 0);
}

// Revocation and renewal against make-pki.sh's CA database: the instructor's certificate revoked,
// a platform started with the new revocation list refuses it (the console cannot engage, and the
// platform carries out nothing); renewed (a new certificate for the same key), it engages again.
TEST(Security, ARevokedInstructorCannotEngageAndARenewedCertificateCan) {
  Suite s(70, "revoked");
  const std::string pki = make_pki(s);
  s.security(pki);
  {
    Child& platform = s.start_ready("platform", {});
    const CommandResult before = run_command(console(s, pki, "engage"));
    EXPECT_EQ(before.exit_code, 0) << before.output;
    EXPECT_EQ(run_command(console(s, pki, "park")).exit_code, 0);
    platform.stop();
  }
  // The instructor's computer has its bundle from before the revocation (and its old list).
  const std::string stale = s.dir() + "/instructor-bundle";
  ASSERT_EQ(run_command(kMakePki + " bundle " + pki + " " + stale + " instructor").exit_code, 0);
  const CommandResult revoke = run_command(kMakePki + " revoke " + pki + " instructor");
  ASSERT_EQ(revoke.exit_code, 0) << revoke.output;
  // With the new list the console refuses its own identity; with the old one, the platform does.
  const CommandResult self = run_command(console(s, pki, "status"));
  EXPECT_EQ(self.exit_code, 1) << self.output;
  EXPECT_NE(self.output.find("instructor/cert.pem (/O=motioncue/CN=instructor) is revoked by"),
            std::string::npos)
      << self.output;
  Child& platform = s.start_ready("platform", {});
  const CommandResult refused = run_command(console(s, stale, "engage"));
  EXPECT_EQ(refused.exit_code, 3) << refused.output;
  EXPECT_NE(refused.output.find("no platform to be seen"), std::string::npos) << refused.output;
  EXPECT_TRUE(platform.wait_for("refused participant", std::chrono::seconds(5)))
      << "the platform did not log the revoked participant it refused:\n"
      << platform.output();
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  EXPECT_EQ(platform.output().find("motion command"), std::string::npos)
      << "a revoked instructor's command reached the platform: " << platform.output();
  platform.stop();

  const CommandResult renew = run_command(kMakePki + " renew " + pki + " instructor");
  ASSERT_EQ(renew.exit_code, 0) << renew.output;
  Child& again = s.start_ready("platform", {});
  const CommandResult engaged = run_command(console(s, pki, "engage"));
  EXPECT_EQ(engaged.exit_code, 0) << engaged.output;
  EXPECT_TRUE(again.wait_for("from instructor", std::chrono::seconds(5))) << again.output();
}

// The PKI's own safety: a re-run that would change its flags (downgrade the streams' protection)
// refuses without --force; a directory holding ca.pem but not the CA's key is not made a new CA;
// a bundle holds the roles asked for and never the CA's key; a key is taken only by the user it
// belongs to, and not when others can read it.
TEST(Security, ThePkiRefusesADowngradeAndABundleHoldsNoCaKey) {
  Suite s(71, "pki_rules");
  const std::string pki = s.dir() + "/offline";
  ASSERT_EQ(run_command(kMakePki + " " + pki + " --streams encrypt").exit_code, 0);
  const auto encrypts = [&] {
    return count(run_command("cat " + pki + "/governance.xml").output, "ENCRYPT");
  };
  EXPECT_EQ(encrypts(), 5u);
  EXPECT_EQ(run_command(kMakePki + " " + pki).exit_code, 0) << "a plain re-run keeps the flags";
  EXPECT_EQ(encrypts(), 5u);
  const CommandResult down = run_command(kMakePki + " " + pki + " --streams sign");
  EXPECT_EQ(down.exit_code, 1) << down.output;
  EXPECT_NE(down.output.find("refusing --streams sign without --force"), std::string::npos)
      << down.output;
  EXPECT_EQ(encrypts(), 5u) << "refused, yet changed";
  // Origin authentication: on the command and status topics by default; weaker refused, all more.
  const auto origin = [&] {
    return count(run_command("cat " + pki + "/governance.xml").output,
                 "<metadata_protection_kind>SIGN_WITH_ORIGIN_AUTHENTICATION");
  };
  EXPECT_EQ(origin(), 1u);
  const CommandResult weaker = run_command(kMakePki + " " + pki + " --origin-auth none");
  EXPECT_EQ(weaker.exit_code, 1) << weaker.output;
  EXPECT_NE(weaker.output.find("refusing the weaker --origin-auth none"), std::string::npos)
      << weaker.output;
  EXPECT_EQ(origin(), 1u) << "refused, yet changed";
  EXPECT_EQ(run_command(kMakePki + " " + pki + " --origin-auth all").exit_code, 0);
  EXPECT_EQ(origin(), 5u) << "every topic rule";
  EXPECT_EQ(run_command(kMakePki + " " + pki).exit_code, 0);
  EXPECT_EQ(origin(), 5u) << "a plain re-run keeps it";

  const std::string bundle = s.dir() + "/motion-computer";
  const CommandResult b =
      run_command(kMakePki + " bundle " + pki + " " + bundle + " platform actuators washout");
  ASSERT_EQ(b.exit_code, 0) << b.output;
  EXPECT_EQ(run_command("find " + bundle + " -name ca.key -o -name instructor").output, "");
  EXPECT_EQ(run_command("stat -c %a " + bundle + "/platform/key.pem").output, "600\n");
  const CommandResult again = run_command(kMakePki + " " + bundle);
  EXPECT_EQ(again.exit_code, 1) << again.output;
  EXPECT_NE(again.output.find("has ca.pem but no ca.key"), std::string::npos) << again.output;
  EXPECT_NE(run_command(kMakePki + " revoke " + bundle + " platform").exit_code, 0);
  const CommandResult ok =
      run_command(bin("motioncue-platform") + " --domain 71 --security " + bundle + " --check");
  EXPECT_EQ(ok.exit_code, 0) << ok.output;

  run_command("chmod 0644 " + bundle + "/platform/key.pem");
  const CommandResult open =
      run_command(bin("motioncue-platform") + " --domain 71 --security " + bundle + " --check");
  EXPECT_EQ(open.exit_code, 1) << open.output;
  EXPECT_NE(open.output.find("is readable by others (mode 644)"), std::string::npos) << open.output;
  run_command("chmod 0400 " + bundle + "/platform/key.pem && chown 54321 " + bundle +
              "/platform/key.pem");
  const CommandResult other =
      run_command(bin("motioncue-platform") + " --domain 71 --security " + bundle + " --check");
  EXPECT_EQ(other.exit_code, 1) << other.output;
  EXPECT_NE(other.output.find("belongs to another user (uid 54321)"), std::string::npos)
      << other.output;
}

// Who changed the washout, and from where: a second participant holding the supervisor's key
// (a second supervisor, with another set) is refused while the first writes, and logged by the
// washout with its authenticated identity and its writer; once the first is gone its set is
// taken, logged so too. The console's history shows both, refusal and taking, with the identity.
TEST(Security, TargetsFromASecondSupervisorAreLoggedWithItsIdentityAndShownInTheHistory) {
  Suite s(73, "second_supervisor");
  const std::string pki = make_pki(s);
  s.security(pki);
  Child& first = s.start_ready("supervisor", {"--params", washout_config("AW4G")});
  Child& washout = s.start_ready("washout", {"--params", washout_config("AW4G")});
  ASSERT_TRUE(washout.wait_for("(set AW4G) taken from 'supervisor'", std::chrono::seconds(10)))
      << washout.output();
  s.start_ready("supervisor", {"--params", washout_config("CW")});
  ASSERT_TRUE(washout.wait_for("refused: the targets are the supervisor's writer's",
                               std::chrono::seconds(10)))
      << washout.output();
  EXPECT_NE(washout.output().find("from 'supervisor' (writer "), std::string::npos)
      << washout.output();
  const CommandResult refused = run_command(console(s, pki, "history"));
  EXPECT_EQ(refused.exit_code, 0) << refused.output;
  EXPECT_NE(refused.output.find("took revision 1 (set AW4G) from supervisor (writer "),
            std::string::npos)
      << refused.output;
  EXPECT_NE(refused.output.find("REFUSED revision 1 (set CW) from supervisor (writer "),
            std::string::npos)
      << refused.output;

  first.stop();  // the first supervisor leaves: the second's set is taken, and said so
  ASSERT_TRUE(washout.wait_for("(set CW) taken from 'supervisor'", std::chrono::seconds(10)))
      << washout.output();
  ASSERT_TRUE(eventually([&] {
    return run_command(console(s, pki, "history"))
               .output.find("took revision 1 (set CW) from supervisor (writer ") !=
           std::string::npos;
  })) << run_command(console(s, pki, "history")).output;
}

}  // namespace
}  // namespace motioncue::test
