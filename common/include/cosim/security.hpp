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

/// Who one DDS participant joins as: an identity (participant name) of the security folder
/// `config`, or without security when `config` is disabled. Given to each participant
/// explicitly; nothing changes the process's default QoS.
struct JoinSecurity {
  SecurityConfig config;
  std::string identity;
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

struct Scenario;

/// One participant of a scenario and what it must be allowed to publish and subscribe.
struct ParticipantAccess {
  std::string name;  ///< participant name: its identity in the security folder
  std::string role;  ///< orchestrator, logger, a component's kind, launcher, cli, replay
  TopicAccess topics;
};
/// What every participant of `scenario` needs, from its system structure: the orchestrator,
/// the logger (every step topic), each component's participant (its own topics, and those
/// it reads), `cosim-launcher`, `cosim-cli` (every topic read) and `cosim-replay` (every
/// step topic written), step topics under the scenario's wire names (`<topic>_batch` for
/// the paper's types with `network.samples: batched`). For the paper's system this is
/// role_topics of each role.
std::vector<ParticipantAccess> scenario_access(const Scenario& scenario);
/// The entry named `name`, or nullptr.
const ParticipantAccess* find_access(const std::vector<ParticipantAccess>& access,
                                     const std::string& name);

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
/// The same, the permissions checked against `access` (scenario_access).
void validate_identity(const SecurityConfig& config, const std::string& identity,
                       const ParticipantAccess& access, int domain_id);
/// The same against `needed` (nullptr: any topics); `role` names it in messages.
void validate_identity(const SecurityConfig& config, const std::string& identity,
                       const std::string& role, const TopicAccess* needed, int domain_id);

/// Adds the properties that make a participant join with `identity` under DDS-Security.
void add_security_properties(eprosima::fastdds::dds::DomainParticipantQos& qos,
                             const SecurityConfig& config, const std::string& identity);

/// Adds them when `security` is enabled (nothing otherwise).
void add_security_properties(eprosima::fastdds::dds::DomainParticipantQos& qos,
                             const JoinSecurity& security);

/// The network a participant joins with: `network`, or secured_network's under DDS-Security.
NetworkConfig joined_network(const NetworkConfig& network, const JoinSecurity& security);

/// The QoS of a participant named `name` that joins with `joined` (joined_network's):
/// Fast DDS's default participant QoS with its lease, transports and discovery, and its
/// DDS-Security properties when `security` is enabled.
eprosima::fastdds::dds::DomainParticipantQos participant_qos(const std::string& name,
                                                             const NetworkConfig& joined,
                                                             const JoinSecurity& security);

}  // namespace cosim
