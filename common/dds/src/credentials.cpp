#include "motioncue/dds/credentials.hpp"

#include <fnmatch.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>
#include <tinyxml2.h>

#include <memory>

namespace motioncue::bus {

namespace {

template <class T, void (*F)(T*)>
struct Free {
  void operator()(T* p) const { F(p); }
};
using Bio = std::unique_ptr<BIO, Free<BIO, BIO_free_all>>;
using Cert = std::unique_ptr<X509, Free<X509, X509_free>>;
using Crl = std::unique_ptr<X509_CRL, Free<X509_CRL, X509_CRL_free>>;
using Key = std::unique_ptr<EVP_PKEY, Free<EVP_PKEY, EVP_PKEY_free>>;
using Store = std::unique_ptr<X509_STORE, Free<X509_STORE, X509_STORE_free>>;
using StoreCtx = std::unique_ptr<X509_STORE_CTX, Free<X509_STORE_CTX, X509_STORE_CTX_free>>;
using Pkcs7 = std::unique_ptr<PKCS7, Free<PKCS7, PKCS7_free>>;
void free_certs(STACK_OF(X509) * s) {
  sk_X509_free(s);
}
using Certs = std::unique_ptr<STACK_OF(X509), Free<STACK_OF(X509), free_certs>>;

CredentialCheck fault(CredentialFault f, std::string reason) {
  ERR_clear_error();
  return {f, std::move(reason), {}};
}

Cert read_cert(const std::string& file) {
  Bio b(BIO_new_file(file.c_str(), "r"));
  return Cert(b ? PEM_read_bio_X509(b.get(), nullptr, nullptr, nullptr) : nullptr);
}

std::string name_of(X509_NAME* n) {
  char buf[256];
  X509_NAME_oneline(n, buf, sizeof buf);
  return buf;
}

std::string time_text(const ASN1_TIME* t) {
  Bio b(BIO_new(BIO_s_mem()));
  ASN1_TIME_print(b.get(), t);
  char* data = nullptr;
  const long n = BIO_get_mem_data(b.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

// The certificate's verification error against the CA, with the revocation list or without.
int verify_error(X509* ca, X509* cert, X509_CRL* crl, std::time_t now) {
  Store store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), ca);
  if (crl != nullptr) {
    X509_STORE_add_crl(store.get(), crl);
    X509_STORE_set_flags(store.get(), X509_V_FLAG_CRL_CHECK);
  }
  StoreCtx ctx(X509_STORE_CTX_new());
  X509_STORE_CTX_init(ctx.get(), store.get(), cert, nullptr);
  X509_VERIFY_PARAM_set_time(X509_STORE_CTX_get0_param(ctx.get()), now);
  return X509_verify_cert(ctx.get()) == 1 ? X509_V_OK : X509_STORE_CTX_get_error(ctx.get());
}

// The certificate against the CA, then (when there is one) against the revocation list: a
// certificate's own fault is named before the list's.
CredentialCheck check_certificate(const SecurityFiles& f, X509* ca, X509* cert, std::time_t now) {
  int err = verify_error(ca, cert, nullptr, now);
  if (err == X509_V_OK && !f.crl.empty()) {
    Bio b(BIO_new_file(f.crl.c_str(), "r"));
    Crl crl(b ? PEM_read_bio_X509_CRL(b.get(), nullptr, nullptr, nullptr) : nullptr);
    if (!crl) return fault(CredentialFault::kUnreadable, f.crl + " is not a revocation list");
    err = verify_error(ca, cert, crl.get(), now);
  }
  if (err == X509_V_OK) return {};
  const std::string what = f.cert + " (" + name_of(X509_get_subject_name(cert)) + ") ";
  switch (err) {
    case X509_V_ERR_CERT_NOT_YET_VALID:
      return fault(CredentialFault::kNotYetValid,
                   what + "is not valid until " + time_text(X509_get0_notBefore(cert)));
    case X509_V_ERR_CERT_HAS_EXPIRED:
      return fault(
          CredentialFault::kExpired,
          what + "expired on " + time_text(X509_get0_notAfter(cert)) + " (make-pki.sh renew)");
    case X509_V_ERR_CERT_REVOKED:
      return fault(CredentialFault::kRevoked, what + "is revoked by " + f.crl);
    case X509_V_ERR_CERT_SIGNATURE_FAILURE:
      return fault(CredentialFault::kBadSignature,
                   what + "names " + f.ca +
                       "'s CA as its issuer but is not signed by it (another CA of that name, "
                       "or the certificate was altered)");
    case X509_V_ERR_UNABLE_TO_GET_ISSUER_CERT_LOCALLY:
    case X509_V_ERR_UNABLE_TO_GET_ISSUER_CERT:
    case X509_V_ERR_DEPTH_ZERO_SELF_SIGNED_CERT:
      return fault(CredentialFault::kOtherCa,
                   what + "is issued by " + name_of(X509_get_issuer_name(cert)) +
                       ", not by the CA of " + f.ca + " (" + name_of(X509_get_subject_name(ca)) +
                       "): a bundle from another PKI?");
    case X509_V_ERR_CRL_HAS_EXPIRED:
    case X509_V_ERR_CRL_NOT_YET_VALID:
    case X509_V_ERR_UNABLE_TO_GET_CRL:
    case X509_V_ERR_CRL_SIGNATURE_FAILURE:
      return fault(CredentialFault::kStaleRevocations,
                   f.crl + " cannot be used (" + X509_verify_cert_error_string(err) +
                       "): copy a new one from the CA (make-pki.sh makes it anew on every run)");
    default:
      return fault(CredentialFault::kBadSignature, what + "does not verify against " + f.ca + ": " +
                                                       X509_verify_cert_error_string(err));
  }
}

// A signed document (S/MIME, as make-pki.sh signs it) verified against the CA alone: its text.
CredentialCheck signed_text(const std::string& file, X509* ca, std::string* text) {
  Bio in(BIO_new_file(file.c_str(), "r"));
  BIO* content = nullptr;
  Pkcs7 p7(in ? SMIME_read_PKCS7(in.get(), &content) : nullptr);
  Bio content_owner(content);
  if (!p7) return fault(CredentialFault::kUnreadable, file + " is not a signed (S/MIME) document");
  Certs signers(sk_X509_new_null());
  sk_X509_push(signers.get(), ca);
  Bio out(BIO_new(BIO_s_mem()));
  // The signer must be the CA's own certificate (not one the document carries); it is the
  // trust anchor, so its own chain is not verified.
  if (PKCS7_verify(p7.get(), signers.get(), nullptr, content, out.get(),
                   PKCS7_TEXT | PKCS7_NOINTERN | PKCS7_NOVERIFY) != 1)
    return fault(CredentialFault::kBadSignature,
                 file + " is not signed by the CA of its permissions_ca.pem (" +
                     name_of(X509_get_subject_name(ca)) + "), or was altered after signing");
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  text->assign(data, static_cast<std::size_t>(n));
  ERR_clear_error();
  return {};
}

// "2026-12-19T19:50:51" (UTC) as a time; -1 if it is not one.
std::time_t xml_time(const char* s) {
  std::tm tm{};
  if (s == nullptr || ::strptime(s, "%Y-%m-%dT%H:%M:%S", &tm) == nullptr) return -1;
  return ::timegm(&tm);
}

// Whether a <domains> element covers `domain` (ids and id ranges).
bool covers(const tinyxml2::XMLElement* domains, int domain) {
  if (domains == nullptr) return true;  // nothing to say: Fast DDS decides
  for (auto* e = domains->FirstChildElement(); e != nullptr; e = e->NextSiblingElement()) {
    if (std::string(e->Name()) == "id" && e->IntText(-1) == domain) return true;
    if (std::string(e->Name()) == "id_range") {
      const auto* lo = e->FirstChildElement("min");
      const auto* hi = e->FirstChildElement("max");
      if ((lo == nullptr || lo->IntText(0) <= domain) &&
          (hi == nullptr || domain <= hi->IntText(1 << 30)))
        return true;
    }
  }
  return false;
}

CredentialCheck check_governance(const SecurityFiles& f, X509* perm_ca, int domain) {
  std::string text;
  if (CredentialCheck c = signed_text(f.governance, perm_ca, &text); !c.ok()) return c;
  tinyxml2::XMLDocument doc;
  if (doc.Parse(text.c_str(), text.size()) != tinyxml2::XML_SUCCESS)
    return fault(CredentialFault::kUnreadable, f.governance + ": its signed text is not XML");
  const auto* rules =
      doc.RootElement() ? doc.RootElement()->FirstChildElement("domain_access_rules") : nullptr;
  if (rules == nullptr) return {};
  for (auto* r = rules->FirstChildElement("domain_rule"); r != nullptr;
       r = r->NextSiblingElement("domain_rule"))
    if (covers(r->FirstChildElement("domains"), domain)) return {};
  return fault(CredentialFault::kOtherDomain, f.governance + " has no rule for domain " +
                                                  std::to_string(domain) +
                                                  " (make-pki.sh --domains)");
}

// The grant of the permissions: for the certificate's subject, valid now, on the domain.
CredentialCheck check_grant(const SecurityFiles& f, const std::string& text, X509* cert, int domain,
                            std::time_t now) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(text.c_str(), text.size()) != tinyxml2::XML_SUCCESS)
    return fault(CredentialFault::kUnreadable, f.permissions + ": its signed text is not XML");
  const auto* perms =
      doc.RootElement() ? doc.RootElement()->FirstChildElement("permissions") : nullptr;
  const auto* grant = perms ? perms->FirstChildElement("grant") : nullptr;
  if (grant == nullptr)
    return fault(CredentialFault::kUnreadable, f.permissions + " grants nothing");
  const auto* subject = grant->FirstChildElement("subject_name");
  const std::string cn =
      "CN=" + std::string([&] {
        char buf[128] = "";
        X509_NAME_get_text_by_NID(X509_get_subject_name(cert), NID_commonName, buf, sizeof buf);
        return std::string(buf);
      }());
  if (subject != nullptr && subject->GetText() != nullptr &&
      std::string(subject->GetText()).find(cn) == std::string::npos)
    return fault(CredentialFault::kOtherSubject, f.permissions + " grants '" + subject->GetText() +
                                                     "', not the certificate's " +
                                                     name_of(X509_get_subject_name(cert)));
  const auto* validity = grant->FirstChildElement("validity");
  if (validity != nullptr) {
    const auto* nb = validity->FirstChildElement("not_before");
    const auto* na = validity->FirstChildElement("not_after");
    const std::time_t from = xml_time(nb ? nb->GetText() : nullptr);
    const std::time_t to = xml_time(na ? na->GetText() : nullptr);
    if (from != -1 && now < from)
      return fault(CredentialFault::kNotYetValid,
                   f.permissions + ": the grant is not valid until " + nb->GetText() + " UTC");
    if (to != -1 && now > to)
      return fault(CredentialFault::kExpired, f.permissions + ": the grant expired on " +
                                                  na->GetText() + " UTC (make-pki.sh renew)");
  }
  bool any_rule = false, on_domain = false;
  for (auto* r = grant->FirstChildElement(); r != nullptr; r = r->NextSiblingElement()) {
    const std::string n = r->Name();
    if (n != "allow_rule" && n != "deny_rule") continue;
    any_rule = true;
    on_domain = on_domain || (n == "allow_rule" && covers(r->FirstChildElement("domains"), domain));
  }
  if (any_rule && !on_domain)
    return fault(CredentialFault::kOtherDomain, f.permissions + " allows nothing on domain " +
                                                    std::to_string(domain) +
                                                    " (make-pki.sh --domains)");
  return {};
}

}  // namespace

CredentialCheck check_credentials(const SecurityFiles& f, int domain, std::time_t now) {
  const Cert ca = read_cert(f.ca);
  if (!ca) return fault(CredentialFault::kUnreadable, f.ca + " is not a PEM certificate");
  const Cert perm_ca = f.permissions_ca == f.ca ? read_cert(f.ca) : read_cert(f.permissions_ca);
  if (!perm_ca)
    return fault(CredentialFault::kUnreadable, f.permissions_ca + " is not a PEM certificate");
  const Cert cert = read_cert(f.cert);
  if (!cert) return fault(CredentialFault::kUnreadable, f.cert + " is not a PEM certificate");
  if (CredentialCheck c = check_certificate(f, ca.get(), cert.get(), now); !c.ok()) return c;
  Bio kb(BIO_new_file(f.key.c_str(), "r"));
  const Key key(kb ? PEM_read_bio_PrivateKey(kb.get(), nullptr, nullptr, nullptr) : nullptr);
  if (!key) return fault(CredentialFault::kUnreadable, f.key + " is not a PEM private key");
  if (X509_check_private_key(cert.get(), key.get()) != 1)
    return fault(CredentialFault::kKeyMismatch, f.key + " is not the key of " + f.cert +
                                                    " (a key rotated without its "
                                                    "certificate, or the other way round?)");
  if (CredentialCheck c = check_governance(f, perm_ca.get(), domain); !c.ok()) return c;
  std::string text;
  if (CredentialCheck c = signed_text(f.permissions, perm_ca.get(), &text); !c.ok()) return c;
  CredentialCheck c = check_grant(f, text, cert.get(), domain, now);
  c.permissions_xml = std::move(text);
  return c;
}

// Under security, whether every dds.sec.* property asked for is the one the participant was
// created with: the first of its name (the one Fast DDS uses), and no other. Empty, or the first
// that is not.
std::string security_not_in_force(const eprosima::fastdds::dds::DomainParticipantQos& asked,
                                  const eprosima::fastdds::dds::DomainParticipantQos& in_force) {
  std::map<std::string, std::string> first;
  for (const auto& prop : in_force.properties().properties())
    if (prop.name().rfind("dds.sec.", 0) == 0) first.emplace(prop.name(), prop.value());
  std::size_t ours = 0;
  for (const auto& prop : asked.properties().properties()) {
    if (prop.name().rfind("dds.sec.", 0) != 0) continue;
    ++ours;
    const auto it = first.find(prop.name());
    if (it == first.end() || it->second != prop.value()) return prop.name();
  }
  if (ours == 0 || first.size() != ours) return "dds.sec.*";
  return {};
}

CredentialCheck check_topic(const std::string& permissions_xml, const std::string& role,
                            const std::string& topic, bool publish) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(permissions_xml.c_str(), permissions_xml.size()) != tinyxml2::XML_SUCCESS)
    return {};
  const auto* perms =
      doc.RootElement() ? doc.RootElement()->FirstChildElement("permissions") : nullptr;
  const auto* grant = perms ? perms->FirstChildElement("grant") : nullptr;
  if (grant == nullptr) return {};
  const char* kind = publish ? "publish" : "subscribe";
  for (auto* r = grant->FirstChildElement("allow_rule"); r != nullptr;
       r = r->NextSiblingElement("allow_rule"))
    for (auto* k = r->FirstChildElement(kind); k != nullptr; k = k->NextSiblingElement(kind))
      for (auto* ts = k->FirstChildElement("topics"); ts != nullptr;
           ts = ts->NextSiblingElement("topics"))
        for (auto* t = ts->FirstChildElement("topic"); t != nullptr;
             t = t->NextSiblingElement("topic"))
          if (t->GetText() != nullptr && ::fnmatch(t->GetText(), topic.c_str(), 0) == 0) return {};
  return {CredentialFault::kTopicNotPermitted,
          "the permissions of role '" + role + "' do not let it " + kind + " " + topic +
              " (see its permissions.xml; make-pki.sh gives each role only what it needs)",
          {}};
}

}  // namespace motioncue::bus
