// DDS-Security end to end (docs/security.md). Each test makes its own PKI at test time with
// deploy/security/make-pki.sh (no key is committed) and uses its own DDS domain (180-199).
#include "cosim/security.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <thread>

#include "cosim/dds.hpp"
#include "cosim/discovery.hpp"
#include "process.hpp"

namespace cosim::testing {
namespace {

namespace fs = std::filesystem;

/// Runs a program to completion; its exit code and stderr.
ProcessResult run_program(const std::string& binary, const std::vector<std::string>& args) {
  return start_process(binary, args).wait();
}

/// deploy/security/make-pki.sh DIR ARGS...
void make_pki(const std::string& dir, std::vector<std::string> args = {}) {
  args.insert(args.begin(), {source_path("deploy/security/make-pki.sh"), dir});
  const ProcessResult r = run_program("/bin/bash", args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
}

/// A copy in `dir` of the scenario `source` (in the source tree) with a `security:` section
/// naming `pki_dir`.
std::string secured_copy(const std::string& dir, const std::string& source,
                         const std::string& pki_dir) {
  const std::string path = dir + "/" + fs::path(source).stem().string() + "-secure.yaml";
  std::ofstream(path) << read_text(source_path(source))
                      << "\nsecurity: {dir: " << fs::relative(pki_dir, dir).string() << "}\n";
  return path;
}

/// The paper's flat floor with a `security:` section naming `pki_dir`.
std::string secure_flat_scenario(const std::string& dir, const std::string& pki_dir) {
  return secured_copy(dir, "configs/paper/flat.yaml", pki_dir);
}

TEST(SecureRun, FlatFloorUnderDdsSecurityIsBitIdenticalToThePlainRun) {
  const std::string dir = fresh_dir("secure-flat");
  make_pki(dir + "/pki");
  const std::string flat = source_path("configs/paper/flat.yaml");
  const ProcessResult secure = run_cosim(
      {"run", flat, "--out", dir + "/secure", "--domain", "180", "--secure", dir + "/pki"});
  ASSERT_EQ(secure.exit_code, 0) << secure.err;
  const ProcessResult plain = run_cosim({"run", flat, "--out", dir + "/plain", "--domain", "181"});
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  expect_tables_identical(dir + "/secure/run.db", dir + "/plain/run.db");
}

TEST(SecureRun, AParticipantWithoutACertificateSeesNoTopicsAndItsSamplesNeverArrive) {
  const std::string dir = fresh_dir("secure-intruder");
  make_pki(dir + "/pki");
  const std::string reference = dir + "/reference";
  ASSERT_EQ(run_cosim({"run", source_path("configs/paper/flat.yaml"), "--out", reference, "--mode",
                       "in-process"})
                .exit_code,
            0);
  // Plain participants in the run's domain, there before the run and all through it: one
  // watching discovery, one reading the run's topics and flooding terrain_state, in the
  // run's partition (else the partition alone would keep them apart).
  const DomainObserver plain_observer(182, "no-certificate-observer");
  DdsParticipant intruder(182, "intruder", {}, {}, {"secure-intruder"});
  auto forged = intruder.writer<TerrainState>(QosKind::step_data);
  auto vehicle_states = intruder.reader<VehicleState>(QosKind::step_data);
  auto statuses = intruder.reader<ParticipantStatus>(QosKind::status, kParticipantStatusTopic);

  // The scenario's own security section turns security on (paced so the run lasts ~3.6 s).
  const std::string out = dir + "/secure";
  const std::string scenario = secure_flat_scenario(dir, dir + "/pki");
  BackgroundProcess run =
      start_process(COSIM_BINARY, {"run", scenario, "--out", out, "--domain", "182",
                                   "--realtime-factor", "3", "--run-id", "secure-intruder"});
  ASSERT_GT(wait_until_under_way(run, scenario, "cosim-vehicle", out + "/run.db", 1), 0);

  // The control: an authenticated participant (cosim-cli) does see the run's endpoints.
  const DomainObserver secure_observer(182, "cosim-cli", {},
                                       JoinSecurity{{dir + "/pki"}, "cosim-cli"});

  std::size_t plain_endpoints = 0;
  std::size_t own_endpoints = 0;  // the plain observer does work: it sees the intruder's
  std::size_t secure_endpoints = 0;
  long long samples_received = 0;
  int matches = 0;
  Step forged_steps = 0;
  while (run.running()) {
    secure_observer.wait_for_change(std::chrono::milliseconds(20));
    const auto seen = plain_observer.endpoints();  // the intruder's own endpoints aside
    own_endpoints = std::max(
        own_endpoints,
        static_cast<std::size_t>(std::count_if(seen.begin(), seen.end(), [&](const auto& e) {
          return e.participant_guid_prefix == intruder.guid_prefix();
        })));
    plain_endpoints = std::max(
        plain_endpoints,
        static_cast<std::size_t>(std::count_if(seen.begin(), seen.end(), [&](const auto& e) {
          return e.participant_guid_prefix != intruder.guid_prefix();
        })));
    secure_endpoints = std::max(secure_endpoints, secure_observer.endpoints().size());
    if (forged_steps < 100) {  // plausible samples a reader would take if it could
      TerrainState sample;
      sample.vehicle_id("ev1");
      sample.step(static_cast<std::uint64_t>(forged_steps));
      sample.sim_time_ns(forged_steps * 200'000'000);
      sample.slope_rad(0.3);
      sample.rolling_coefficient(0.5);
      forged->write(sample);
      ++forged_steps;
    }
    vehicle_states->take_all([&](const VehicleState&, const SampleOrigin&) { ++samples_received; });
    statuses->take_all([&](const ParticipantStatus&, const SampleOrigin&) { ++samples_received; });
    matches = std::max({matches, forged->matched_readers(), vehicle_states->matched_writers(),
                        statuses->matched_writers()});
  }
  const ProcessResult r = run.wait();
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_GE(secure_endpoints, 12u) << "the authenticated observer saw too few endpoints";
  EXPECT_EQ(own_endpoints, 3u);
  EXPECT_EQ(plain_endpoints, 0u) << "a participant without a certificate saw the run's endpoints";
  EXPECT_EQ(matches, 0) << "an endpoint without a certificate matched one of the run";
  EXPECT_EQ(samples_received, 0);
  EXPECT_GT(forged_steps, 0);
  // Unlike a plain run (BadSample.AWriterThatWasNotAdmitted...), no participant of the run
  // ever received a forged sample to reject.
  EXPECT_EQ(r.err.find("not an admitted participant"), std::string::npos) << r.err;
  expect_tables_identical(out + "/run.db", reference + "/run.db");
}

TEST(SecureRun, AnAuthenticatedCliEchoesTheRunsSamples) {
  const std::string dir = fresh_dir("secure-echo");
  make_pki(dir + "/pki");
  const std::string out = dir + "/secure";
  // In real time (10.8 s): the echo joins late and must authenticate with every participant
  // before the run ends, which took more than the 3.6 s of a 3x run when a CPU-heavy test
  // (Batched*) ran beside it.
  BackgroundProcess run = start_process(
      COSIM_BINARY, {"run", source_path("configs/paper/flat.yaml"), "--out", out, "--domain", "183",
                     "--secure", dir + "/pki", "--realtime-factor", "1"});
  ASSERT_GT(wait_until_under_way(run, dir + "/pki", "cosim-vehicle", out + "/run.db", 1), 0);
  const ProcessResult echo = run_cosim({"echo", "vehicle_state", "--domain", "183", "--secure",
                                        dir + "/pki", "--count", "3", "--seconds", "20"});
  EXPECT_EQ(echo.exit_code, 0) << echo.err;
  EXPECT_EQ(std::count(echo.out.begin(), echo.out.end(), '\n'), 3) << echo.out << echo.err;
  EXPECT_EQ(run.wait().exit_code, 0);
}

TEST(SecureRun, DdsSecurityRefusesAWriterThePermissionsDoNotAllow) {
  const std::string dir = fresh_dir("secure-forbidden-writer");
  // `motor` with the terrain's permissions: it may publish terrain_state, not motor_state.
  make_pki(dir + "/pki", {"motor:terrain"});
  DdsParticipant motor(184, "motor", {}, JoinSecurity{{dir + "/pki"}, "motor"});
  try {
    motor.writer<MotorState>(QosKind::step_data);
    ADD_FAILURE() << "a writer on motor_state was created";
  } catch (const DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("motor_state"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(motor.writer<TerrainState>(QosKind::step_data));
}

/// tests/fixtures/camera_flat.yaml (the paper's floor and a camera, each its own process)
/// with a `security:` section naming `pki_dir`. One component only: every secured pair
/// adds a handshake to the admission (docs/security.md), so the test keeps them few.
std::string secure_camera_scenario(const std::string& dir, const std::string& pki_dir) {
  return secured_copy(dir, "tests/fixtures/camera_flat.yaml", pki_dir);
}

TEST(SecureRun, ComponentsRunUnderPermissionsMadeFromTheScenariosStructure) {
  // make-pki.sh --scenario: an identity per participant, each allowed its own topics and
  // the ones its connections read, and nothing else.
  const std::string dir = fresh_dir("secure-components");
  const std::string scenario = secure_camera_scenario(dir, dir + "/pki");
  make_pki(dir + "/pki", {"--scenario", scenario, "--cosim", COSIM_BINARY});
  const std::string camera = read_text(dir + "/pki/camera/permissions.xml");
  EXPECT_NE(camera.find("<topic>camera_state</topic>"), std::string::npos) << camera;
  EXPECT_EQ(camera.find("<topic>terrain_state</topic>"), std::string::npos) << camera;
  const std::string logger = read_text(dir + "/pki/logger/permissions.xml");
  EXPECT_NE(logger.find("<topic>camera_state</topic>"), std::string::npos) << logger;
  const ProcessResult secure =
      run_cosim({"run", scenario, "--out", dir + "/secure", "--domain", "186"});
  ASSERT_EQ(secure.exit_code, 0) << secure.err;
  const ProcessResult plain = run_cosim({"run", source_path("tests/fixtures/camera_flat.yaml"),
                                         "--out", dir + "/plain", "--mode", "in-process"});
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  expect_tables_identical(dir + "/secure/run.db", dir + "/plain/run.db");
  expect_tables_identical(dir + "/secure/run.db", dir + "/plain/run.db", 50, {"camera_state"});
}

TEST(SecureRun, AComponentMayPublishOnlyItsOwnOutputs) {
  const std::string dir = fresh_dir("secure-component-writer");
  const std::string scenario = secure_camera_scenario(dir, dir + "/pki");
  make_pki(dir + "/pki", {"--scenario", scenario, "--cosim", COSIM_BINARY});
  DdsParticipant camera(187, "camera", {}, JoinSecurity{{dir + "/pki"}, "camera"});
  try {
    camera.writer<TerrainState>(QosKind::step_data);
    ADD_FAILURE() << "the camera could write the terrain's topic";
  } catch (const DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("terrain_state"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(camera.writer<SignalSample>(QosKind::step_data, "camera_state"));
  // The identity was the camera's participant's alone: the process's default QoS, which
  // every other participant starts from, has no security properties.
  const auto defaults = eprosima::fastdds::dds::DomainParticipantFactory::get_instance()
                            ->get_default_participant_qos();
  for (const auto& property : defaults.properties().properties())
    EXPECT_NE(property.name().rfind("dds.sec.", 0), 0u) << property.name();
  // The launcher checks every identity against the structure before anything starts: the
  // camera given the terrain's permissions is refused in one line.
  make_pki(dir + "/pki", {"camera:terrain"});
  const ProcessResult r = run_cosim({"run", scenario, "--out", dir + "/out", "--domain", "187"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("camera: the permissions do not allow publishing camera_state"),
            std::string::npos)
      << r.err;
}

TEST(SecureRun, ABatchedRunChecksThePermissionsOfTheBatchedTopics) {
  // make-pki grants each role its topics under both names; the check before the run asks for
  // the names the scenario's layout uses.
  const std::string dir = fresh_dir("secure-batched");
  make_pki(dir + "/pki");
  make_pki(dir + "/pki", {"motor:terrain"});  // the motor may publish terrain_state only
  const std::string motor = read_text(dir + "/pki/motor/permissions.xml");
  EXPECT_NE(motor.find("<topic>terrain_state_batch</topic>"), std::string::npos) << motor;
  const std::string scenario = dir + "/batched.yaml";
  std::ofstream(scenario) << read_text(source_path("configs/paper/flat.yaml"))
                          << "\nnetwork: {samples: batched}\n";
  const ProcessResult r = run_cosim(
      {"run", scenario, "--out", dir + "/out", "--domain", "103", "--secure", dir + "/pki"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("motor: the permissions do not allow publishing motor_state_batch"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir + "/out/run.db"));
}

TEST(SecureParticipantProfile, TheXmlTemplateSetsExactlyTheBuiltInSecurityProperties) {
  const std::string dir = fresh_dir("secure-profile");
  std::string xml = read_text(source_path("configs/qos/secure_participant.xml"));
  for (const auto& [from, to] :
       {std::pair<std::string, std::string>{"file://PKI/", "file://" + dir + "/"},
        {"/NAME/", "/motor/"},
        {"<name>NAME</name>", "<name>motor</name>"}}) {
    for (auto at = xml.find(from); at != std::string::npos; at = xml.find(from, at + to.size()))
      xml.replace(at, from.size(), to);
  }
  std::ofstream(dir + "/secure_participant.xml") << xml;
  auto* factory = eprosima::fastdds::dds::DomainParticipantFactory::get_instance();
  ASSERT_EQ(factory->load_XML_profiles_file(dir + "/secure_participant.xml"),
            ReturnCode_t::RETCODE_OK);
  eprosima::fastdds::dds::DomainParticipantQos from_xml;
  ASSERT_EQ(factory->get_participant_qos_from_profile("cosim_secure_participant", from_xml),
            ReturnCode_t::RETCODE_OK);
  eprosima::fastdds::dds::DomainParticipantQos built_in;
  add_security_properties(built_in, {dir}, "motor");
  std::map<std::string, std::string> expected, actual;
  for (const auto& p : built_in.properties().properties())
    if (p.name().rfind("dds.sec.", 0) == 0) expected[p.name()] = p.value();
  for (const auto& p : from_xml.properties().properties())
    if (p.name().rfind("dds.sec.", 0) == 0) actual[p.name()] = p.value();
  EXPECT_EQ(actual.size(), 9u);
  EXPECT_EQ(actual, expected);
  EXPECT_EQ(from_xml.name().to_string(), "motor");
}

/// A PKI spoiled one way, and what the one-line error must say.
struct BadIdentity {
  std::string name;
  std::function<void(const std::string& pki, const std::string& other_pki)> spoil;
  std::vector<std::string> expected;  ///< texts the error contains ("PKI/" is the folder)
};

void PrintTo(const BadIdentity& bad, std::ostream* out) { *out << bad.name; }

void replace_in(const std::string& path, const std::string& from, const std::string& to) {
  std::string text = read_text(path);
  const auto at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from << " not in " << path;
  text.replace(at, from.size(), to);
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
}

const BadIdentity kBadIdentities[] = {
    {"MissingCertificate",
     [](const std::string& pki, const std::string&) { fs::remove(pki + "/motor/cert.pem"); },
     {"PKI/motor/cert.pem: motor: missing certificate"}},
    {"MissingPrivateKey",
     [](const std::string& pki, const std::string&) { fs::remove(pki + "/vehicle/key.pem"); },
     {"PKI/vehicle/key.pem: vehicle: missing private key"}},
    {"MissingLauncherIdentity",
     [](const std::string& pki, const std::string&) { fs::remove_all(pki + "/cosim-launcher"); },
     {"PKI/cosim-launcher: cosim-launcher: no identity"}},
    {"ExpiredCertificate",
     [](const std::string& pki, const std::string&) {
       make_pki(pki,
                {"--valid-from", "20200101000000Z", "--valid-until", "20210101000000Z", "terrain"});
     },
     {"PKI/terrain/cert.pem: terrain: the certificate expired on 2021-01-01 00:00:00 UTC"}},
    {"NotYetValidCertificate",
     [](const std::string& pki, const std::string&) {
       make_pki(pki,
                {"--valid-from", "20400101000000Z", "--valid-until", "20410101000000Z", "logger"});
     },
     {"PKI/logger/cert.pem: logger: the certificate is not valid yet: valid from 2040-01-01"}},
    {"CertificateFromAnotherCa",
     [](const std::string& pki, const std::string& other) {
       fs::copy_file(other + "/motor/cert.pem", pki + "/motor/cert.pem",
                     fs::copy_options::overwrite_existing);
     },
     {"PKI/motor/cert.pem: motor: the certificate does not verify against the CA"}},
    {"GovernanceSignedByAnotherCa",
     [](const std::string& pki, const std::string& other) {
       fs::copy_file(other + "/governance.p7s", pki + "/governance.p7s",
                     fs::copy_options::overwrite_existing);
     },
     {"PKI/governance.p7s: orchestrator: the signature of the governance does not verify"}},
    {"TamperedPermissions",  // a participant granting itself everything
     [](const std::string& pki, const std::string&) {
       replace_in(pki + "/terrain/permissions.p7s", "<default>DENY</default>",
                  "<default>ALLOW</default>");
     },
     {"PKI/terrain/permissions.p7s: terrain: the signature of the permissions does not verify"}},
    {"PermissionsSignedByAParticipant",  // its certificate is issued by the CA, but is not it
     [](const std::string& pki, const std::string&) {
       const ProcessResult r = run_program(
           "/usr/bin/openssl", {"smime", "-sign", "-text", "-in", pki + "/motor/permissions.xml",
                                "-out", pki + "/motor/permissions.p7s", "-signer",
                                pki + "/motor/cert.pem", "-inkey", pki + "/motor/key.pem"});
       ASSERT_EQ(r.exit_code, 0) << r.err;
     },
     {"PKI/motor/permissions.p7s: motor: the permissions is signed by `CN=motor,O=cosim,C=XX`, "
      "not by the CA"}},
    {"PermissionsForbidPublishingMotorState",
     [](const std::string& pki, const std::string&) { make_pki(pki, {"motor:terrain"}); },
     {"PKI/motor/permissions.p7s: motor: the permissions do not allow publishing motor_state"}},
};

class BadSecurity : public ::testing::TestWithParam<BadIdentity> {};

TEST_P(BadSecurity, IsRefusedWithOneLineNamingFileAndParticipantBeforeAnyProcessStarts) {
  const BadIdentity& bad = GetParam();
  const std::string dir = fresh_dir("bad-security-" + bad.name);
  const std::string pki = dir + "/pki";
  make_pki(pki);
  make_pki(dir + "/other-pki");
  bad.spoil(pki, dir + "/other-pki");
  const std::string out = dir + "/out";
  const ProcessResult r = run_cosim({"run", source_path("configs/paper/flat.yaml"), "--out", out,
                                     "--domain", "185", "--secure", pki});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  for (std::string text : bad.expected) {
    text.replace(0, 3, fs::absolute(pki).string());
    EXPECT_NE(r.err.find(text), std::string::npos) << "expected: " << text << "\ngot: " << r.err;
  }
  EXPECT_FALSE(fs::exists(out + "/run.db"));
  EXPECT_TRUE(processes_matching(pki).empty()) << "a process was left running";
}

INSTANTIATE_TEST_SUITE_P(Identities, BadSecurity, ::testing::ValuesIn(kBadIdentities),
                         [](const auto& test) { return test.param.name; });

}  // namespace
}  // namespace cosim::testing
