// A role's DDS Security credentials, checked as Fast DDS's PKI-DH and Access-Permissions plugins
// will check them, so that a participant refused its credentials says which one failed and why
// (Fast DDS 2.9.1 says only that the participant could not be created).
#pragma once

#include <ctime>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <string>

#include "motioncue/dds/participant.hpp"

namespace motioncue::bus {

enum class CredentialFault {
  kNone,
  kUnreadable,         // a file is not a certificate, key, list or signed document
  kNotYetValid,        // the certificate (or the permissions' grant) is not valid yet
  kExpired,            // the certificate (or the grant) has expired
  kOtherCa,            // issued by another CA than ca.pem's
  kBadSignature,       // names ca.pem's CA but its signature does not verify: forged or altered
  kRevoked,            // on the revocation list
  kStaleRevocations,   // the revocation list itself has expired, or is not ca.pem's
  kKeyMismatch,        // key.pem is not the key of cert.pem
  kOtherDomain,        // the governance or the grant does not cover the domain
  kOtherSubject,       // the grant is for another certificate's subject
  kTopicNotPermitted,  // the grant does not let the role publish or subscribe a topic
};

struct CredentialCheck {
  CredentialFault fault = CredentialFault::kNone;
  std::string reason;           // names the file and what is wrong with it; empty when kNone
  std::string permissions_xml;  // the verified content of permissions.p7s (for topic checks)
  bool ok() const { return fault == CredentialFault::kNone; }
};

// Every file of `f` for `domain` at time `now`: the certificate against ca.pem and the
// revocation list, the key against the certificate, the governance and the permissions against
// permissions_ca.pem, and the grant's subject, validity and domains.
CredentialCheck check_credentials(const SecurityFiles& f, int domain, std::time_t now);

// Whether the verified permissions let their grant publish (or subscribe) `topic`: kNone, or
// kTopicNotPermitted with the reason. Topic expressions are matched as fnmatch(3) patterns.
CredentialCheck check_topic(const std::string& permissions_xml, const std::string& role,
                            const std::string& topic, bool publish);

// Under security, whether every dds.sec.* property `asked` for is the one a participant was
// created with (`in_force`, its get_qos()): the first of its name, the one Fast DDS uses, and no
// dds.sec.* property beside them. Empty, or the name of the first that is not.
std::string security_not_in_force(const eprosima::fastdds::dds::DomainParticipantQos& asked,
                                  const eprosima::fastdds::dds::DomainParticipantQos& in_force);

}  // namespace motioncue::bus
