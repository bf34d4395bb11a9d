#include "motioncue/dds/participant.hpp"

#include "fastdds_log.hpp"
#include "motioncue/dds/credentials.hpp"
#include "motioncue/text/quote.hpp"

#include <arpa/inet.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/builtin/data/ParticipantProxyData.h>
#include <fastdds/rtps/common/Token.h>
#include <fastrtps/utils/IPLocator.h>
#include <cstdio>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <set>
#include <sstream>

namespace motioncue::bus {

using eprosima::fastdds::dds::DomainParticipantFactory;

Transport parse_transport(const std::string& s) {
  if (s == "udp") return Transport::kUdpLoopback;
  if (s == "shm") return Transport::kShmLoopback;
  if (s == "lan") return Transport::kLan;
  throw std::runtime_error("transport '" + s + "' is not udp, shm or lan");
}

namespace {

std::vector<std::string> split(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream ss(list);
  for (std::string item; std::getline(ss, item, ',');)
    if (!item.empty()) out.push_back(item);
  if (out.empty()) throw std::runtime_error("an empty list");
  return out;
}

void check_ipv4(const std::string& a) {
  in_addr ignored{};
  if (::inet_pton(AF_INET, a.c_str(), &ignored) != 1)
    throw std::runtime_error("'" + a + "' is not an IPv4 address");
}

eprosima::fastrtps::rtps::Locator_t udp_locator(const std::string& host, int port) {
  eprosima::fastrtps::rtps::Locator_t l;
  l.kind = LOCATOR_KIND_UDPv4;
  eprosima::fastrtps::rtps::IPLocator::setIPv4(l, host);
  l.port = static_cast<uint32_t>(port);
  return l;
}

}  // namespace

std::vector<Endpoint> parse_servers(const std::string& list) {
  std::vector<Endpoint> out;
  for (const std::string& item : split(list)) {
    const auto colon = item.rfind(':');
    if (colon == std::string::npos) throw std::runtime_error("'" + item + "' is not HOST:PORT");
    Endpoint e{item.substr(0, colon), 0};
    check_ipv4(e.host);
    try {
      std::size_t used = 0;
      e.port = std::stoi(item.substr(colon + 1), &used);
      if (used != item.size() - colon - 1) throw std::invalid_argument("trailing");
    } catch (const std::exception&) {
      throw std::runtime_error("'" + item + "': the port is not a number");
    }
    if (e.port < 1 || e.port > 65535)
      throw std::runtime_error("'" + item + "': the port is not in 1..65535");
    out.push_back(e);
  }
  return out;
}

std::vector<std::string> parse_peers(const std::string& list) {
  std::vector<std::string> out = split(list);
  for (const std::string& a : out) check_ipv4(a);
  return out;
}

SecurityFiles security_files(const std::string& dir, const std::string& role) {
  if (role.empty() || role.find('/') != std::string::npos || role[0] == '.')
    throw std::runtime_error("'" + role + "' is not a role name");
  SecurityFiles f{dir + "/ca.pem",
                  dir + "/permissions_ca.pem",
                  dir + "/governance.p7s",
                  dir + "/" + role + "/cert.pem",
                  dir + "/" + role + "/key.pem",
                  dir + "/" + role + "/permissions.p7s",
                  ""};
  if (::access(f.permissions_ca.c_str(), F_OK) != 0) f.permissions_ca = f.ca;  // one CA for both
  for (const std::string* file :
       {&f.ca, &f.permissions_ca, &f.governance, &f.cert, &f.key, &f.permissions})
    if (::access(file->c_str(), R_OK) != 0)
      throw std::runtime_error("security: cannot read " + *file +
                               " (make it with deploy/security/make-pki.sh; is the role '" + role +
                               "' right?)");
  // An identity is taken only by the user it belongs to: a process that can read another user's
  // key (root, or a key left readable) does not act as that role.
  struct stat sb {};
  if (::stat(f.key.c_str(), &sb) != 0 || sb.st_uid != ::geteuid())
    throw std::runtime_error("security: " + f.key + " belongs to another user (uid " +
                             std::to_string(sb.st_uid) + "): the role '" + role +
                             "' is that user's; run as it");
  if ((sb.st_mode & 077) != 0) {
    char mode[8];
    std::snprintf(mode, sizeof mode, "%03o", static_cast<unsigned>(sb.st_mode & 0777));
    throw std::runtime_error("security: " + f.key + " is readable by others (mode " + mode +
                             "): chmod 0400 it");
  }
  // The revocation list, where the site keeps one (make-pki.sh makes DIR/crl.pem).
  if (const std::string crl = dir + "/crl.pem"; ::access(crl.c_str(), R_OK) == 0) f.crl = crl;
  return f;
}

// Who each discovered participant is: the subject of the identity its discovery data carries
// (with security, a participant is discovered only once it has authenticated, and only a
// permitted one's writers match). And who was refused: logged on stderr, each new participant
// (up to kNamed of them) and then at the 2nd, 4th, 8th, ... refusal, so that one retrying its
// handshake, or a flood of them, never floods the log.
struct Participant::Identities : eprosima::fastdds::dds::DomainParticipantListener {
  explicit Identities(std::string n) : name(std::move(n)) {}
  void on_participant_discovery(
      eprosima::fastdds::dds::DomainParticipant*,
      eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    using Status = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;
    const auto& prefix = info.info.m_guid.guidPrefix;
    std::lock_guard<std::mutex> lk(m);
    if (info.status == Status::REMOVED_PARTICIPANT || info.status == Status::DROPPED_PARTICIPANT) {
      by_prefix.erase(prefix);
      return;
    }
    const std::string* sn = eprosima::fastrtps::rtps::DataHolderHelper::find_property_value(
        info.info.identity_token_, "dds.cert.sn");
    by_prefix[prefix] = sn != nullptr ? common_name(*sn) : std::string("unknown");
  }
  void onParticipantAuthentication(
      eprosima::fastdds::dds::DomainParticipant*,
      eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override {
    using Status = eprosima::fastrtps::rtps::ParticipantAuthenticationInfo;
    if (info.status != Status::UNAUTHORIZED_PARTICIPANT) return;
    std::lock_guard<std::mutex> lk(m);
    ++refused;
    const auto& prefix = info.guid.guidPrefix;
    const bool fresh = refused_prefixes.size() < kNamed && refused_prefixes.insert(prefix).second;
    if (!fresh && (refused & (refused - 1)) != 0) return;
    std::ostringstream id;
    id << prefix;
    std::fprintf(stderr,
                 "%s: refused participant %s: it failed authentication or join access control "
                 "(not our CA, expired, revoked, or not permitted on this domain); %llu refused "
                 "so far\n",
                 name.c_str(), id.str().c_str(), static_cast<unsigned long long>(refused));
  }
  // "CN=instructor,O=motioncue" or "/O=motioncue/CN=instructor": "instructor".
  static std::string common_name(const std::string& subject) {
    const auto at = subject.find("CN=");
    if (at == std::string::npos) return subject;
    const auto end = subject.find_first_of(",/", at);
    return subject.substr(at + 3, end == std::string::npos ? std::string::npos : end - at - 3);
  }
  static constexpr std::size_t kNamed = 32;
  const std::string name;
  mutable std::mutex m;
  std::map<eprosima::fastrtps::rtps::GuidPrefix_t, std::string> by_prefix;
  std::set<eprosima::fastrtps::rtps::GuidPrefix_t> refused_prefixes;
  unsigned long long refused = 0;
};

std::string Participant::sender_of(const eprosima::fastdds::dds::SampleInfo& info) const {
  if (!secure_) return "unauthenticated";
  std::lock_guard<std::mutex> lk(ids_->m);
  const auto it = ids_->by_prefix.find(info.sample_identity.writer_guid().guidPrefix);
  return it != ids_->by_prefix.end() ? it->second : "unknown";
}

namespace {

const char* profile_of(Transport t) {
  return t == Transport::kUdpLoopback   ? "loopback_udp"
         : t == Transport::kShmLoopback ? "loopback_shm"
                                        : "lan";
}

// The participant's QoS as `o` asks for it: the profile from the XML file, discovery, and the
// security plugins with the role's files (each checked). Throws std::runtime_error with a reason.
eprosima::fastdds::dds::DomainParticipantQos participant_qos(const ParticipantOptions& o,
                                                             std::string* permissions_xml) {
  if (o.domain < 0 || o.domain > 101)
    throw std::runtime_error("domain " + std::to_string(o.domain) + " is not in 0..101");
  auto* factory = DomainParticipantFactory::get_instance();
  if (factory->load_XML_profiles_file(o.qos_file) != ReturnCode_t::RETCODE_OK)
    throw std::runtime_error(o.qos_file + ": cannot load the QoS profiles");
  const char* profile = profile_of(o.transport);
  eprosima::fastdds::dds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK)
    throw std::runtime_error(std::string("no participant profile ") + profile + " in " +
                             o.qos_file);
  auto& builtin = qos.wire_protocol().builtin;
  if (!o.discovery_servers.empty()) {
    // List position k is the server started with -i k (its well-known GUID prefix).
    std::string list;
    for (const Endpoint& e : o.discovery_servers)
      list += (list.empty() ? "" : ";") + e.host + ":" + std::to_string(e.port);
    eprosima::fastdds::rtps::RemoteServerList_t servers;
    if (!eprosima::fastdds::rtps::load_environment_server_info(list, servers))
      throw std::runtime_error("cannot use the discovery servers " + list);
    builtin.discovery_config.discoveryProtocol =
        eprosima::fastrtps::rtps::DiscoveryProtocol_t::CLIENT;
    builtin.discovery_config.m_DiscoveryServers = servers;
  }
  for (const std::string& peer : o.peers)  // port 0: every participant's well-known ports
    builtin.initialPeersList.push_back(udp_locator(peer, 0));
  if (!o.security_dir.empty()) {
    const SecurityFiles f = security_files(o.security_dir, o.role);
    // Each credential as the plugins will check it, so that a refusal says which and why.
    CredentialCheck c = check_credentials(f, o.domain, std::time(nullptr));
    if (!c.ok()) throw std::runtime_error("security: as '" + o.role + "': " + c.reason);
    if (permissions_xml != nullptr) *permissions_xml = std::move(c.permissions_xml);
    auto& props = qos.properties().properties();
    // A dds.sec.* property of the profile would take precedence over these (one naming no
    // authentication plugin turns security off): under --security the profile may have none.
    for (const auto& prop : props)
      if (prop.name().rfind("dds.sec.", 0) == 0)
        throw std::runtime_error(o.qos_file + ": profile " + profile + " sets " +
                                 text::quoted(prop.name(), 64) +
                                 ": security properties come from --security alone");
    auto set = [&](const std::string& name, const std::string& value) {
      props.emplace_back(name, value);
    };
    const std::string auth = "dds.sec.auth.builtin.PKI-DH.";
    const std::string access = "dds.sec.access.builtin.Access-Permissions.";
    set("dds.sec.auth.plugin", "builtin.PKI-DH");
    if (!f.crl.empty()) set(auth + "identity_crl", "file://" + f.crl);
    set(auth + "identity_ca", "file://" + f.ca);
    set(auth + "identity_certificate", "file://" + f.cert);
    set(auth + "private_key", "file://" + f.key);
    set("dds.sec.access.plugin", "builtin.Access-Permissions");
    set(access + "permissions_ca", "file://" + f.permissions_ca);
    set(access + "governance", "file://" + f.governance);
    set(access + "permissions", "file://" + f.permissions);
    set("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
  }
  return qos;
}

}  // namespace

void check_options(const ParticipantOptions& o) {
  participant_qos(o, nullptr);
}

Participant::Participant(const ParticipantOptions& o)
    : ids_(std::make_unique<Identities>(o.name)), reliable_(o.reliable_streams), role_(o.role) {
  route_fastdds_log(o.name);
  eprosima::fastdds::dds::DomainParticipantQos qos = participant_qos(o, &permissions_xml_);
  const char* profile = profile_of(o.transport);
  auto* factory = DomainParticipantFactory::get_instance();
  secure_ = !o.security_dir.empty();
  qos.name(o.name);
  p_ = factory->create_participant(o.domain, qos, ids_.get(),
                                   eprosima::fastdds::dds::StatusMask::none());
  if (p_ == nullptr && secure_)
    throw std::runtime_error("cannot create a secure participant as '" + o.role + "' from " +
                             o.security_dir +
                             ": Fast DDS refused its credentials, though each checks out here "
                             "(its log above may say more)");
  if (p_ == nullptr)
    throw std::runtime_error(std::string("cannot create a participant with profile ") + profile);
  // Security that is asked for is in force, or nothing runs (a participant of a --security
  // service must never talk unauthenticated).
  if (const std::string prop = secure_ ? security_not_in_force(qos, p_->get_qos()) : "";
      !prop.empty()) {
    factory->delete_participant(p_);
    p_ = nullptr;
    throw std::runtime_error("security is not in force in the participant (" + prop +
                             " is not what --security set): refusing to run");
  }
  publisher_ = p_->create_publisher(eprosima::fastdds::dds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = p_->create_subscriber(eprosima::fastdds::dds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr)
    throw std::runtime_error("cannot create publisher or subscriber");
}

std::string Participant::refusal(const std::string& topic, bool publish) const {
  if (!secure_) return "";
  const CredentialCheck c = check_topic(permissions_xml_, role_, topic, publish);
  return c.ok() ? " (not permitted to this role?)" : ": " + c.reason;
}

Participant::~Participant() {
  if (p_ == nullptr) return;
  p_->delete_contained_entities();
  DomainParticipantFactory::get_instance()->delete_participant(p_);
}

}  // namespace motioncue::bus
