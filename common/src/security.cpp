// DDS-Security: the identity checks (OpenSSL, as Fast DDS's builtin plugins use it) and
// the participant properties. The checks run before a participant is created, so a bad
// file gives one line naming it instead of Fast DDS's "initialization error".
#include "cosim/security.hpp"

#include <fnmatch.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>
#include <tinyxml2.h>

#include <algorithm>
#include <cctype>
#include <ctime>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <utility>

#include "cosim/scenario.hpp"
#include "cosim/topics.hpp"
#include "cosim/topology.hpp"

namespace cosim {
namespace {

namespace fs = std::filesystem;
namespace fdds = eprosima::fastdds::dds;

template <class T, void (*Free)(T*)>
struct Deleter {
  void operator()(T* p) const { Free(p); }
};
using Bio = std::unique_ptr<BIO, Deleter<BIO, BIO_free_all>>;
using Cert = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using Key = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;
using Store = std::unique_ptr<X509_STORE, Deleter<X509_STORE, X509_STORE_free>>;
using StoreContext = std::unique_ptr<X509_STORE_CTX, Deleter<X509_STORE_CTX, X509_STORE_CTX_free>>;
using Pkcs7 = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;

/// The last OpenSSL error as text ("" if none), clearing the queue.
std::string openssl_error() {
  std::string text;
  while (const unsigned long code = ERR_get_error()) {
    char buffer[256];
    ERR_error_string_n(code, buffer, sizeof buffer);
    text = buffer;  // the last one is the most specific
  }
  return text;
}

/// Throws for `file` of `identity`.
class Checker {
 public:
  explicit Checker(std::string identity) : identity_(std::move(identity)) {}
  [[noreturn]] void fail(const std::string& file, const std::string& problem) const {
    throw SecurityError(file, identity_, problem);
  }
  const std::string& identity() const { return identity_; }

  /// The file's bytes in a memory BIO; a missing or unreadable file is an error.
  Bio open(const std::string& file, const std::string& what) const {
    std::error_code ec;
    if (!fs::is_regular_file(file, ec))
      fail(file,
           "missing " + what +
               (ec && ec != std::errc::no_such_file_or_directory ? " (" + ec.message() + ")" : ""));
    Bio bio(BIO_new_file(file.c_str(), "r"));
    if (!bio) fail(file, "cannot read the " + what + " (" + openssl_error() + ")");
    return bio;
  }

  Cert certificate(const std::string& file, const std::string& what) const {
    Bio bio = open(file, what);
    Cert cert(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr));
    if (!cert) fail(file, "the " + what + " is not a PEM certificate (" + openssl_error() + ")");
    return cert;
  }

 private:
  std::string identity_;
};

std::string format_time(const ASN1_TIME* time) {
  std::tm tm{};
  if (ASN1_TIME_to_tm(time, &tm) != 1) return "an unreadable time";
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%d %H:%M:%S UTC", &tm);
  return text;
}

/// Refuses a certificate outside its validity window.
void check_validity(const Checker& check, const std::string& file, X509* cert,
                    const std::string& what) {
  if (X509_cmp_current_time(X509_get0_notBefore(cert)) >= 0)
    check.fail(file, "the " + what + " is not valid yet: valid from " +
                         format_time(X509_get0_notBefore(cert)) + " to " +
                         format_time(X509_get0_notAfter(cert)));
  if (X509_cmp_current_time(X509_get0_notAfter(cert)) <= 0)
    check.fail(file, "the " + what + " expired on " + format_time(X509_get0_notAfter(cert)) +
                         " (valid from " + format_time(X509_get0_notBefore(cert)) + ")");
}

std::string one_line_name(const X509_NAME* name) {
  Bio bio(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(bio.get(), name, 0, XN_FLAG_RFC2253 & ~ASN1_STRFLGS_ESC_MSB);
  char* data = nullptr;
  const long size = BIO_get_mem_data(bio.get(), &data);
  return std::string(data, static_cast<std::size_t>(size));
}

/// A subject as (attribute, value) pairs, most specific first (RFC 2253 order, which is
/// the order Fast DDS expects in a permissions document: "CN=motor, O=cosim, C=XX").
using Subject = std::vector<std::pair<std::string, std::string>>;

std::string upper(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
  return text;
}

std::string trim(const std::string& text) {
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return "";
  return text.substr(first, text.find_last_not_of(" \t\r\n") - first + 1);
}

Subject subject_of(X509* cert) {
  const X509_NAME* name = X509_get_subject_name(cert);
  Subject out;
  for (int i = X509_NAME_entry_count(name) - 1; i >= 0; --i) {
    const X509_NAME_ENTRY* entry = X509_NAME_get_entry(name, i);
    const int nid = OBJ_obj2nid(X509_NAME_ENTRY_get_object(entry));
    unsigned char* utf8 = nullptr;
    const int length = ASN1_STRING_to_UTF8(&utf8, X509_NAME_ENTRY_get_data(entry));
    out.emplace_back(upper(OBJ_nid2sn(nid)),
                     length < 0 ? "" : std::string(reinterpret_cast<char*>(utf8), length));
    OPENSSL_free(utf8);
  }
  return out;
}

Subject parse_subject(const std::string& text) {
  Subject out;
  std::size_t at = 0;
  while (at <= text.size()) {
    const std::size_t comma = std::min(text.find(',', at), text.size());
    const std::string item = text.substr(at, comma - at);
    const std::size_t equals = item.find('=');
    if (equals == std::string::npos) return {};
    out.emplace_back(upper(trim(item.substr(0, equals))), trim(item.substr(equals + 1)));
    at = comma + 1;
  }
  return out;
}

/// A store holding only the CA.
Store store_with(X509* ca) {
  Store store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), ca);
  return store;
}

void check_issued_by(const Checker& check, const std::string& file, X509* cert, X509* ca,
                     const std::string& ca_file) {
  Store store = store_with(ca);
  StoreContext context(X509_STORE_CTX_new());
  X509_STORE_CTX_init(context.get(), store.get(), cert, nullptr);
  if (X509_verify_cert(context.get()) != 1)
    check.fail(file, "the certificate does not verify against the CA " + ca_file + " (" +
                         X509_verify_cert_error_string(X509_STORE_CTX_get_error(context.get())) +
                         ")");
}

/// The content of an S/MIME document signed by the CA itself (not merely by a certificate
/// the CA issued, which every participant holds).
std::string signed_content(const Checker& check, const std::string& file, const std::string& what,
                           X509* ca, const std::string& ca_file) {
  Bio bio = check.open(file, what);
  BIO* content_raw = nullptr;
  Pkcs7 p7(SMIME_read_PKCS7(bio.get(), &content_raw));
  Bio content(content_raw);
  if (!p7 || !PKCS7_type_is_signed(p7.get()))
    check.fail(file, "the " + what + " is not an S/MIME signed document (sign it with `openssl " +
                         "smime -sign -text`; " + openssl_error() + ")");
  Store store = store_with(ca);
  Bio out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store.get(), content.get(), out.get(), PKCS7_TEXT) != 1)
    check.fail(file, "the signature of the " + what + " does not verify against the CA " + ca_file +
                         " (" + openssl_error() + ")");
  STACK_OF(X509)* signers = PKCS7_get0_signers(p7.get(), nullptr, 0);
  const bool by_ca = signers != nullptr && sk_X509_num(signers) == 1 &&
                     X509_cmp(sk_X509_value(signers, 0), ca) == 0;
  const std::string signer = signers != nullptr && sk_X509_num(signers) > 0
                                 ? one_line_name(X509_get_subject_name(sk_X509_value(signers, 0)))
                                 : "nobody";
  sk_X509_free(signers);
  if (!by_ca)
    check.fail(file, "the " + what + " is signed by `" + signer + "`, not by the CA " + ca_file);
  char* data = nullptr;
  const long size = BIO_get_mem_data(out.get(), &data);
  return std::string(data, static_cast<std::size_t>(size));
}

// --- The documents' XML (OMG DDS-Security 1.1, section 9.4.1).

using tinyxml2::XMLElement;

std::string text_of(const XMLElement* element) {
  return element != nullptr && element->GetText() != nullptr ? trim(element->GetText()) : "";
}

/// Children named `name` of `parent`, in document order.
template <class F>
void each_child(const XMLElement* parent, const char* name, F&& f) {
  if (parent == nullptr) return;
  for (const XMLElement* e = parent->FirstChildElement(name); e != nullptr;
       e = e->NextSiblingElement(name))
    f(e);
}

std::optional<long> number_in(const XMLElement* element) {
  const std::string text = text_of(element);
  if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos) return {};
  return std::stol(text);
}

/// Whether a <domains> element names `domain_id` (an <id>, or an <id_range> with optional
/// <min> and <max>).
bool covers(const XMLElement* domains, int domain_id) {
  bool found = false;
  each_child(domains, "id", [&](const XMLElement* id) { found |= number_in(id) == domain_id; });
  each_child(domains, "id_range", [&](const XMLElement* range) {
    const auto min = number_in(range->FirstChildElement("min"));
    const auto max = number_in(range->FirstChildElement("max"));
    found |= (!min || *min <= domain_id) && (!max || domain_id <= *max);
  });
  return found;
}

const XMLElement* parse_root(const Checker& check, tinyxml2::XMLDocument& document,
                             const std::string& xml, const std::string& file,
                             const std::string& what) {
  if (document.Parse(xml.data(), xml.size()) != tinyxml2::XML_SUCCESS)
    check.fail(file, "the signed " + what + " is not XML (" + document.ErrorStr() + ")");
  const XMLElement* root = document.FirstChildElement("dds");
  if (root == nullptr) check.fail(file, "the signed " + what + " has no <dds> element");
  return root;
}

void check_governance(const Checker& check, const std::string& file, const std::string& xml,
                      int domain_id) {
  tinyxml2::XMLDocument document;
  const XMLElement* root = parse_root(check, document, xml, file, "governance");
  bool found = false;
  each_child(root->FirstChildElement("domain_access_rules"), "domain_rule",
             [&](const XMLElement* rule) {
               found |= covers(rule->FirstChildElement("domains"), domain_id);
             });
  if (!found)
    check.fail(file, "the governance has no domain_rule for domain " + std::to_string(domain_id));
}

/// Seconds since the epoch of "YYYY-MM-DDTHH:MM:SS" (UTC), or nothing.
std::optional<std::time_t> parse_iso_time(const std::string& text) {
  std::tm tm{};
  const char* end = strptime(text.c_str(), "%Y-%m-%dT%H:%M:%S", &tm);
  if (end == nullptr) return {};
  return timegm(&tm);
}

enum class Decision { allow, deny, unknown };

/// How a grant's rules decide an action on a topic (OMG DDS-Security 9.4.1.3: the first
/// rule that matches decides, else <default>). A matching rule that also names partitions
/// or data tags depends on the entity's QoS: left for Fast DDS to decide.
Decision decide(const XMLElement* grant, const std::string& action, const std::string& topic,
                int domain_id) {
  for (const XMLElement* rule = grant->FirstChildElement(); rule != nullptr;
       rule = rule->NextSiblingElement()) {
    const std::string kind = rule->Name();
    if (kind != "allow_rule" && kind != "deny_rule") continue;
    if (!covers(rule->FirstChildElement("domains"), domain_id)) continue;
    std::optional<Decision> decision;
    each_child(rule, action.c_str(), [&](const XMLElement* criteria) {
      bool matches = false;
      each_child(criteria->FirstChildElement("topics"), "topic", [&](const XMLElement* t) {
        matches |= fnmatch(text_of(t).c_str(), topic.c_str(), 0) == 0;
      });
      if (!matches || decision) return;
      const bool conditional = criteria->FirstChildElement("partitions") != nullptr ||
                               criteria->FirstChildElement("data_tags") != nullptr;
      decision = conditional            ? Decision::unknown
                 : kind == "allow_rule" ? Decision::allow
                                        : Decision::deny;
    });
    if (decision) return *decision;
  }
  return upper(text_of(grant->FirstChildElement("default"))) == "ALLOW" ? Decision::allow
                                                                        : Decision::deny;
}

std::string show(const Subject& subject) {
  std::string text;
  for (const auto& [attribute, value] : subject)
    text += (text.empty() ? "" : ", ") + attribute + "=" + value;
  return text;
}

/// `needed` (when given) must be allowed; `role` names it in messages.
void check_permissions(const Checker& check, const std::string& file, const std::string& xml,
                       X509* cert, const std::string& role, int domain_id,
                       const TopicAccess* needed_or_none) {
  tinyxml2::XMLDocument document;
  const XMLElement* root = parse_root(check, document, xml, file, "permissions");
  const Subject subject = subject_of(cert);
  Subject reversed = subject;
  std::reverse(reversed.begin(), reversed.end());
  const XMLElement* grant = nullptr;
  bool in_wrong_order = false;
  each_child(root->FirstChildElement("permissions"), "grant", [&](const XMLElement* g) {
    const Subject granted = parse_subject(text_of(g->FirstChildElement("subject_name")));
    if (granted == subject && grant == nullptr) grant = g;
    in_wrong_order |= granted == reversed && subject.size() > 1;
  });
  if (grant == nullptr && in_wrong_order)
    check.fail(file, "the permissions name the certificate's subject least-specific-first; " +
                         std::string("Fast DDS needs `") + show(subject) + "`");
  if (grant == nullptr)
    check.fail(file, "the permissions have no grant for the certificate's subject `" +
                         show(subject) + "`");
  const XMLElement* validity = grant->FirstChildElement("validity");
  const auto not_before =
      parse_iso_time(text_of(validity ? validity->FirstChildElement("not_before") : nullptr));
  const auto not_after =
      parse_iso_time(text_of(validity ? validity->FirstChildElement("not_after") : nullptr));
  if (!not_before || !not_after)
    check.fail(file, "the grant has no <validity> with <not_before> and <not_after>");
  const std::time_t now = std::time(nullptr);
  const std::string window = text_of(validity->FirstChildElement("not_before")) + " to " +
                             text_of(validity->FirstChildElement("not_after")) + " UTC";
  if (now < *not_before) check.fail(file, "the grant is not valid yet: valid " + window);
  if (now > *not_after) check.fail(file, "the grant has expired: valid " + window);
  if (needed_or_none == nullptr) return;
  const TopicAccess& needed = *needed_or_none;
  for (const auto& [action, topics] :
       {std::pair{"publish", &needed.publish}, std::pair{"subscribe", &needed.subscribe}}) {
    for (const std::string& topic : *topics) {
      if (decide(grant, action, topic, domain_id) == Decision::deny)
        check.fail(file, "the permissions do not allow " + std::string(action) + "ing " + topic +
                             " in domain " + std::to_string(domain_id) + ", which role " + role +
                             " " + action + "es");
    }
  }
}

std::string file_uri(const std::string& path) { return "file://" + path; }

}  // namespace

SecurityError::SecurityError(const std::string& file, const std::string& identity,
                             const std::string& problem)
    : std::invalid_argument(file + ": " + identity + ": " + problem) {}

SecurityFiles security_files(const SecurityConfig& config, const std::string& identity) {
  const fs::path dir = fs::absolute(config.dir);
  return {(dir / "ca.pem").string(), (dir / "governance.p7s").string(),
          (dir / identity / "cert.pem").string(), (dir / identity / "key.pem").string(),
          (dir / identity / "permissions.p7s").string()};
}

TopicAccess role_topics(const std::string& role, SampleLayout samples) {
  const bool batched = samples == SampleLayout::batched;
  const std::string kinematics = wire_topic<VehicleKinematics>(batched);
  const std::string motor = wire_topic<MotorState>(batched);
  const std::string terrain = wire_topic<TerrainState>(batched);
  const std::string vehicle = wire_topic<VehicleState>(batched);
  const std::string status = kParticipantStatusTopic;
  const std::string control = kRunControlTopic;
  if (role == "orchestrator") return {{control}, {status}};
  if (role == "logger") return {{status}, {kinematics, motor, terrain, vehicle, control}};
  if (role == "motor") return {{motor, status}, {kinematics, control}};
  if (role == "terrain") return {{terrain, status}, {kinematics, control}};
  if (role == "vehicle") return {{kinematics, vehicle, status}, {motor, terrain, control}};
  if (role == "launcher") return {{}, {status}};
  if (role == "cli") return {{}, {kinematics, motor, terrain, vehicle, status, control}};
  if (role == "replay") return {{kinematics, motor, terrain, vehicle}, {}};
  throw std::invalid_argument("no DDS-Security role `" + role + "`");
}

void validate_identity(const SecurityConfig& config, const std::string& identity,
                       const std::string& role, int domain_id, SampleLayout samples) {
  if (role.empty()) {
    validate_identity(config, identity, "", nullptr, domain_id);
    return;
  }
  const TopicAccess needed = role_topics(role, samples);
  validate_identity(config, identity, role, &needed, domain_id);
}

void validate_identity(const SecurityConfig& config, const std::string& identity,
                       const ParticipantAccess& access, int domain_id) {
  validate_identity(config, identity, access.role, &access.topics, domain_id);
}

std::vector<ParticipantAccess> scenario_access(const Scenario& s) {
  const bool batched = s.network.batched();
  const std::string status = kParticipantStatusTopic;
  const std::string control = kRunControlTopic;
  // Wire names: the paper's IDL types travel batched under `<topic>_batch`.
  std::vector<std::string> all;
  std::vector<ParticipantAccess> out;
  std::map<std::string, TopicAccess> of_participant;
  std::map<std::string, std::string> role_of;
  std::vector<std::string> order;
  const auto participant = [&](const std::string& component) {
    const ComponentDecl* c = s.structure.find(component);
    const std::string name = c->participant_name();
    if (role_of.emplace(name, c->kind).second) order.push_back(name);
    return name;
  };
  for (const ComponentDecl& c : s.structure.components) participant(c.name);
  for (const TopicPlan& plan : s.structure.topics()) {
    const std::string wire =
        batched && !plan.type_name.empty() ? batch_topic_name(plan.topic) : plan.topic;
    all.push_back(wire);
    of_participant[participant(plan.writer)].publish.push_back(wire);
    // The logger's copy in blocks, from a participant of ours (recorded_in_blocks).
    if (recorded_in_blocks(s, plan)) {
      const std::string blocks = record_topic_name(plan.topic);
      all.push_back(blocks);
      of_participant[participant(plan.writer)].publish.push_back(blocks);
    }
    for (const std::string& reader : plan.readers) {
      auto& subscribed = of_participant[participant(reader)].subscribe;
      if (std::find(subscribed.begin(), subscribed.end(), wire) == subscribed.end())
        subscribed.push_back(wire);
    }
  }
  out.push_back({"orchestrator", "orchestrator", {{control}, {status}}});
  if (s.logger.enabled) {
    TopicAccess logger{{status}, all};
    logger.subscribe.push_back(control);
    out.push_back({s.logger.name, "logger", logger});
  }
  for (const std::string& name : order) {
    TopicAccess access = of_participant[name];
    access.publish.push_back(status);
    access.subscribe.push_back(control);
    out.push_back({name, role_of[name], access});
  }
  out.push_back({"cosim-launcher", "launcher", {{}, {status}}});
  TopicAccess cli{{}, all};
  cli.subscribe.insert(cli.subscribe.end(), {status, control});
  out.push_back({"cosim-cli", "cli", cli});
  out.push_back({"cosim-replay", "replay", {all, {}}});
  return out;
}

const ParticipantAccess* find_access(const std::vector<ParticipantAccess>& access,
                                     const std::string& name) {
  for (const ParticipantAccess& a : access)
    if (a.name == name) return &a;
  return nullptr;
}

void validate_identity(const SecurityConfig& config, const std::string& identity,
                       const std::string& role, const TopicAccess* needed, int domain_id) {
  const SecurityFiles files = security_files(config, identity);
  const Checker check(identity);
  std::error_code ec;
  if (!fs::is_directory(config.dir, ec))
    check.fail(config.dir, "no such security folder (make one with deploy/security/make-pki.sh)");
  if (!fs::is_directory(fs::path(config.dir) / identity, ec))
    check.fail((fs::absolute(config.dir) / identity).string(),
               "no identity for this participant (make it with deploy/security/make-pki.sh " +
                   config.dir + " " + identity + ")");
  const Cert ca = check.certificate(files.ca, "CA certificate");
  check_validity(check, files.ca, ca.get(), "CA certificate");
  const Cert cert = check.certificate(files.certificate, "certificate");
  check_validity(check, files.certificate, cert.get(), "certificate");
  check_issued_by(check, files.certificate, cert.get(), ca.get(), files.ca);
  {
    Bio bio = check.open(files.private_key, "private key");
    const Key key(PEM_read_bio_PrivateKey(bio.get(), nullptr, nullptr, nullptr));
    if (!key)
      check.fail(files.private_key,
                 "the private key is not an unencrypted PEM key (" + openssl_error() + ")");
    if (X509_check_private_key(cert.get(), key.get()) != 1)
      check.fail(files.private_key, "the private key does not belong to " + files.certificate);
  }
  check_governance(check, files.governance,
                   signed_content(check, files.governance, "governance", ca.get(), files.ca),
                   domain_id);
  check_permissions(check, files.permissions,
                    signed_content(check, files.permissions, "permissions", ca.get(), files.ca),
                    cert.get(), role, domain_id, needed);
}

void add_security_properties(fdds::DomainParticipantQos& qos, const SecurityConfig& config,
                             const std::string& identity) {
  const SecurityFiles files = security_files(config, identity);
  auto& properties = qos.properties().properties();
  const std::pair<const char*, std::string> entries[] = {
      {"dds.sec.auth.plugin", "builtin.PKI-DH"},
      {"dds.sec.auth.builtin.PKI-DH.identity_ca", file_uri(files.ca)},
      {"dds.sec.auth.builtin.PKI-DH.identity_certificate", file_uri(files.certificate)},
      {"dds.sec.auth.builtin.PKI-DH.private_key", file_uri(files.private_key)},
      {"dds.sec.access.plugin", "builtin.Access-Permissions"},
      {"dds.sec.access.builtin.Access-Permissions.permissions_ca", file_uri(files.ca)},
      {"dds.sec.access.builtin.Access-Permissions.governance", file_uri(files.governance)},
      {"dds.sec.access.builtin.Access-Permissions.permissions", file_uri(files.permissions)},
      {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"},
  };
  for (const auto& [name, value] : entries) properties.emplace_back(name, value);
}

void add_security_properties(fdds::DomainParticipantQos& qos, const JoinSecurity& security) {
  if (security.config.enabled()) add_security_properties(qos, security.config, security.identity);
}

NetworkConfig joined_network(const NetworkConfig& network, const JoinSecurity& security) {
  return security.config.enabled() ? secured_network(network) : network;
}

fdds::DomainParticipantQos participant_qos(const std::string& name, const NetworkConfig& joined,
                                           const JoinSecurity& security) {
  fdds::DomainParticipantQos qos =
      fdds::DomainParticipantFactory::get_instance()->get_default_participant_qos();
  qos.name(name);
  apply_network(joined, qos);
  add_security_properties(qos, security);
  return qos;
}

}  // namespace cosim
