#pragma once
// DDS-Security for the participants of a run (docs/security.md): which files make up an
// identity, the checks that turn what Fast DDS would report as "initialization error" (or
// a silent failure to match) into one line naming the file and the participant, and the
// participant properties that switch on the builtin plugins (PKI-DH authentication,
// Access-Permissions, AES-GCM-GMAC encryption).
#include <stdexcept>
#include <string>
#include <vector>

#include "cosim/network.hpp"

namespace eprosima::fastdds::dds {
class DomainParticipantQos;
}  // namespace eprosima::fastdds::dds

namespace cosim {

/// The security material of a run: one folder, as deploy/security/make-pki.sh writes it
/// (scenario key `security.dir`, or `cosim run --secure DIR`).
struct SecurityConfig {
  std::string dir;  ///< "" : security off
  bool enabled() const { return !dir.empty(); }
};

/// The files of one identity (a participant name) in the security folder.
struct SecurityFiles {
  std::string ca;           ///< DIR/ca.pem: identity CA and permissions CA
  std::string governance;   ///< DIR/governance.p7s: the domain's rules, signed by the CA
  std::string certificate;  ///< DIR/IDENTITY/cert.pem, issued by the CA
  std::string private_key;  ///< DIR/IDENTITY/key.pem
  std::string permissions;  ///< DIR/IDENTITY/permissions.p7s, signed by the CA
};
SecurityFiles security_files(const SecurityConfig& config, const std::string& identity);

/// What a role must be allowed to do: the topics it publishes and subscribes.
struct TopicAccess {
  std::vector<std::string> publish;
  std::vector<std::string> subscribe;
};
/// The topics each role of the project uses: orchestrator, logger, motor, vehicle,
/// terrain, launcher (the `cosim run` watcher), cli (`cosim topics/participants/echo`) and
/// replay (`cosim replay`), with the step topics under the names `samples` gives them
/// (`<topic>_batch` when batched). Throws std::invalid_argument for another role.
TopicAccess role_topics(const std::string& role, SampleLayout samples = SampleLayout::per_vehicle);

/// A security file that cannot be used. what() is one line: "FILE: IDENTITY: problem".
class SecurityError : public std::invalid_argument {
 public:
  SecurityError(const std::string& file, const std::string& identity, const std::string& problem);
};

/// Checks `identity` before any participant is created: every file present and readable;
/// the CA, the certificate valid now; the certificate issued by the CA and matching its
/// key; governance and permissions signed by the CA itself and verifying; the governance
/// covering `domain_id`; a grant for the certificate's subject that is valid now and, when
/// `role` is not empty, allows the role's topics (role_topics, as `samples` names them) in
/// `domain_id`. Throws SecurityError.
void validate_identity(const SecurityConfig& config, const std::string& identity,
                       const std::string& role, int domain_id,
                       SampleLayout samples = SampleLayout::per_vehicle);

/// Adds the properties that make a participant join with `identity` under DDS-Security.
void add_security_properties(eprosima::fastdds::dds::DomainParticipantQos& qos,
                             const SecurityConfig& config, const std::string& identity);

/// Puts those properties into the factory's default participant QoS, which every
/// participant of this process is created from (DdsParticipant, the discovery observer):
/// from now on they all join as `identity`, or without security if `config` is disabled.
void use_security_for_process(const SecurityConfig& config, const std::string& identity);

}  // namespace cosim
