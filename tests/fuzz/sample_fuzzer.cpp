// libFuzzer target: a step sample as it arrives off the wire.
//
// Input: byte 0 picks the topic (value % 8: vehicle_kinematics, motor_state, terrain_state,
// vehicle_state, then their batches <topic>_batch, whose items each go the way of one
// sample); the other bytes are the serialized payload exactly as a DataWriter puts
// it on the wire (4-byte encapsulation header 00 01 00 00 for CDR little endian, then the
// CDR body) and go to the fastddsgen-generated <Type>PubSubType::deserialize. A sample that
// deserializes then goes through what a participant does with it (ParticipantHost::input):
//   - ParticipantHost::validate_step_sample(sample, period) for producer periods 1 ns, 1 ms,
//     200 ms; a sample it passes goes, as in ParticipantHost::accept, to InputPort<T>::deliver
//     (ports for vehicles {ev1, ev2}, consumer period = producer's and 10x it; an unknown
//     vehicle must be refused), then InputPort::at, missing_at and release_before at the
//     consumer's own times around the sample's stamp, and deliver again (late/repeated);
//   - getKey (the key hash a reader computes) and a serialize/deserialize round trip,
//     which must reproduce the same bytes.
// Nothing may crash, hang or trip ASan/UBSan.
//
// deserialize is called as Fast DDS calls it, through cosim::RobustType, the type support
// the participants register. Any exception escaping it is a bug (abort): Fast DDS 2.9 does
// not catch around deserialize, so it would end the participant. (This target found that
// the generated code lets fastcdr's BadParamException through; RobustType is the fix.)
// COSIM_FUZZ_ALLOW_CDR_EXCEPTIONS=1 counts such inputs as rejected instead.
//
// Seed corpus: COSIM_SAMPLE_FUZZER_WRITE_SEEDS=DIR ./sample_fuzzer writes the files of
// tests/fuzz/corpus/sample/ (valid samples of each topic) into DIR and exits.
#include <fastcdr/exceptions/Exception.h>
#include <fastdds/rtps/common/InstanceHandle.h>
#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <fstream>
#include <string>
#include <type_traits>
#include <typeinfo>
#include <vector>

#include "cosim/host.hpp"
#include "cosim/lockstep.hpp"
#include "cosim/robust_type.hpp"
#include "cosim/topics.hpp"
#include "motor_statePubSubTypes.h"
#include "terrain_statePubSubTypes.h"
#include "vehicle_statePubSubTypes.h"

namespace {

using eprosima::fastrtps::rtps::InstanceHandle_t;
using eprosima::fastrtps::rtps::SerializedPayload_t;

bool allow_cdr_exceptions() {
  static const bool allow = [] {
    const char* env = std::getenv("COSIM_FUZZ_ALLOW_CDR_EXCEPTIONS");
    return env != nullptr && std::strcmp(env, "0") != 0 && env[0] != '\0';
  }();
  return allow;
}

[[noreturn]] void bug(const std::string& topic, const std::string& what) {
  std::fprintf(stderr, "sample_fuzzer: %s: %s\n", topic.c_str(), what.c_str());
  std::fflush(stderr);
  std::abort();
}

/// Serializes `sample` as a DataWriter does; empty on failure.
template <class PubSub, class T>
std::vector<std::uint8_t> serialize(PubSub& type, T& sample) {
  const std::uint32_t size = type.getSerializedSizeProvider(&sample)();
  SerializedPayload_t payload(size);
  if (!type.serialize(&sample, &payload)) return {};
  return std::vector<std::uint8_t>(payload.data, payload.data + payload.length);
}

/// Deserializes `bytes` into `sample` as a DataReader does. false: rejected.
template <class PubSub, class T>
bool deserialize(PubSub& type, const std::uint8_t* bytes, std::size_t size, T& sample,
                 const char* topic) {
  SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  if (size > 0) std::memcpy(payload.data, bytes, size);
  payload.length = static_cast<std::uint32_t>(size);
  try {
    return type.deserialize(&payload, &sample);
  } catch (const eprosima::fastcdr::exception::Exception& error) {
    if (allow_cdr_exceptions()) return false;
    bug(topic, std::string("fastcdr exception escaped PubSubType::deserialize: ") +
                   typeid(error).name() + ": " + error.what());
  } catch (const std::exception& error) {
    bug(topic, std::string("exception escaped PubSubType::deserialize: ") + typeid(error).name() +
                   ": " + error.what());
  }
}

// InputPort::deliver says whether it stored the sample: a bool, or "" / the reason.
template <class R>
bool stored(const R& result) {
  if constexpr (std::is_same_v<R, bool>) {
    return result;
  } else {
    return result.empty();
  }
}

/// The participant's own times stay within what the loader accepts (0 .. 9e18 ns) and are
/// multiples of its period.
cosim::SimTimeNs own_time(cosim::SimTimeNs t, cosim::SimTimeNs period_ns) {
  constexpr cosim::SimTimeNs kMaxTimeNs = 9'000'000'000'000'000'000;
  t = t < 0 ? 0 : (t > kMaxTimeNs ? kMaxTimeNs : t);
  return t / period_ns * period_ns;
}

/// An input port; with a consumer period when InputPort takes one (multi-rate lockstep).
template <class T>
cosim::InputPort<T> make_port(cosim::SimTimeNs producer_ns, cosim::SimTimeNs consumer_ns,
                              const std::vector<std::string>& vehicles) {
  if constexpr (std::is_constructible_v<cosim::InputPort<T>, std::string, cosim::SimTimeNs,
                                        const std::vector<std::string>&, cosim::SimTimeNs>) {
    return cosim::InputPort<T>(cosim::TopicTraits<T>::topic, producer_ns, vehicles, consumer_ns);
  } else {
    (void)consumer_ns;
    return cosim::InputPort<T>(cosim::TopicTraits<T>::topic, producer_ns, vehicles);
  }
}

/// What ParticipantHost::input does with a sample that passed validate_step_sample (deliver
/// it, the step cast as the host casts it) and what a consumer's steps then do (look it up
/// at the consumer's own times, release what is done), in one port per consumer period.
template <class T>
void exercise_port(const T& sample, cosim::SimTimeNs producer_ns) {
  static const std::vector<std::string> kVehicles{"ev1", "ev2"};
  const std::string id = sample.vehicle_id().c_str();
  const auto step = static_cast<cosim::Step>(sample.step());
  const bool known = id == kVehicles[0] || id == kVehicles[1];
  for (const cosim::SimTimeNs consumer_ns : {producer_ns, 10 * producer_ns}) {
    cosim::InputPort<T> port = make_port<T>(producer_ns, consumer_ns, kVehicles);
    if (stored(port.deliver(id, step, sample)) && !known)
      bug(port.topic(), "InputPort::deliver accepted a sample of unknown vehicle " + id);
    const cosim::SimTimeNs t = own_time(sample.sim_time_ns(), consumer_ns);
    for (std::size_t v = 0; v < kVehicles.size(); ++v) {
      const T* held = port.at(v, t);
      if (held != nullptr && std::string(held->vehicle_id().c_str()) != kVehicles[v])
        bug(port.topic(), "InputPort::at returned another vehicle's sample");
    }
    (void)port.missing_at(t, kVehicles);
    port.release_before(t);
    // The same sample again once the consumer moved on (a late or repeated sample).
    (void)port.deliver(id, step, sample);
    (void)port.at(0, t);
    port.release_before(own_time(t + consumer_ns, consumer_ns));
    (void)port.deliver(id, step, sample);
    (void)port.missing_at(t, kVehicles);
  }
}

/// What a participant does with one step sample (ParticipantHost::deliver).
template <class T>
void exercise_sample(const T& sample, const char* topic) {
  for (const cosim::SimTimeNs period_ns :
       {cosim::SimTimeNs{1}, cosim::SimTimeNs{1'000'000}, cosim::SimTimeNs{200'000'000}}) {
    const std::string problem = cosim::ParticipantHost::validate_step_sample(sample, period_ns);
    if (problem.find('\n') != std::string::npos)
      bug(topic, "validate_step_sample's reason is not one line: " + problem);
    if (problem.empty()) exercise_port(sample, period_ns);  // as ParticipantHost::accept
  }
}

template <class T, class PubSub>
void run_one(PubSub& type, const std::uint8_t* bytes, std::size_t size) {
  const char* topic = cosim::TopicTraits<T>::topic;
  T sample;
  if (!deserialize(type, bytes, size, sample, topic)) return;
  if constexpr (cosim::is_batch_v<T>) {
    // Each item, as ParticipantHost::input does with a batch (network.samples: batched).
    if (sample.items().size() > cosim::kBatchItems)
      bug(topic, "a batch above the IDL's bound deserialized");
    for (const auto& item : sample.items()) exercise_sample(item, topic);
  } else {
    exercise_sample(sample, topic);
    InstanceHandle_t handle;
    (void)type.getKey(&sample, &handle, false);
  }

  // Round trip: what we send again must read back to the same bytes.
  const std::vector<std::uint8_t> once = serialize(type, sample);
  if (once.empty()) bug(topic, "a deserialized sample does not serialize");
  T again;
  if (!deserialize(type, once.data(), once.size(), again, topic))
    bug(topic, "a serialized sample does not deserialize");
  if (serialize(type, again) != once) bug(topic, "serialize/deserialize round trip differs");
}

/// The type support the participants register for a generated PubSubType, one per type.
template <class PubSub>
cosim::RobustType<PubSub>& type_support() {
  static cosim::RobustType<PubSub> type;
  return type;
}

// ---------------------------------------------------------------------------------------
// Seed corpus writer.

template <class T, class PubSub>
void write_seed(const std::string& dir, const std::string& name, std::uint8_t selector,
                PubSub& type, T sample) {
  std::vector<std::uint8_t> bytes{selector};
  const std::vector<std::uint8_t> body = serialize(type, sample);
  if (body.empty()) bug(name, "seed does not serialize");
  bytes.insert(bytes.end(), body.begin(), body.end());
  std::ofstream out(dir + "/" + name, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
  if (!out) bug(name, "cannot write seed into " + dir);
  std::printf("%s/%s (%zu bytes)\n", dir.c_str(), name.c_str(), bytes.size());
}

void write_seeds(const std::string& dir) {
  // Stamps as the paper's scenarios make them: step k at k * 200 ms (vehicle, terrain),
  // k * 1 ms (the multirate dynamic motor).
  cosim::VehicleKinematics k;
  k.vehicle_id("ev1");
  k.step(3);
  k.sim_time_ns(600'000'000);
  k.position_m(0.4213);
  k.velocity_mps(0.7311);
  k.shaft_speed_radps(280.55);
  write_seed(dir, "vehicle_kinematics_ev1_step3", 0,
             type_support<cosim::VehicleKinematicsPubSubType>(), k);

  cosim::MotorState m;
  m.vehicle_id("ev2");
  m.step(1250);
  m.sim_time_ns(1'250'000'000);
  m.shaft_torque_nm(0.00512);
  m.shaft_speed_radps(301.2);
  m.current_a(0.41);
  m.voltage_v(6.0);
  m.torque_speed_slope_nm_per_radps(-8.04e-6);
  write_seed(dir, "motor_state_ev2_step1250", 1, type_support<cosim::MotorStatePubSubType>(), m);

  cosim::TerrainState t;
  t.vehicle_id("ev1");
  t.step(0);
  t.sim_time_ns(0);
  t.slope_rad(0.0872664626);
  t.rolling_coefficient(0.136);
  write_seed(dir, "terrain_state_ev1_step0", 2, type_support<cosim::TerrainStatePubSubType>(), t);

  cosim::VehicleState s;
  s.vehicle_id("ev1");
  s.step(50);
  s.sim_time_ns(10'000'000'000);
  s.position_m(9.12);
  s.velocity_mps(1.0);
  s.acceleration_mps2(-0.0001);
  s.tractive_force_n(1.6);
  s.rolling_resistance_n(1.6);
  s.grade_resistance_n(0.0);
  s.aero_drag_n(0.0);
  s.inertia_force_n(-0.00012);
  write_seed(dir, "vehicle_state_ev1_step50", 3, type_support<cosim::VehicleStatePubSubType>(), s);

  // An unknown vehicle (refused by the port) with the longest id the type holds.
  cosim::VehicleState u = s;
  u.vehicle_id("intruder_with_a_31_char_long_id");
  write_seed(dir, "vehicle_state_unknown_vehicle", 3, type_support<cosim::VehicleStatePubSubType>(),
             u);

  // Batches (selectors 4-7): two vehicles of one step.
  auto pair_of = [](auto first, const char* other) {
    typename cosim::TopicTraits<decltype(first)>::Batch batch;
    batch.items().push_back(first);
    first.vehicle_id(other);
    batch.items().push_back(first);
    return batch;
  };
  write_seed(dir, "vehicle_kinematics_batch_step3", 4,
             type_support<cosim::VehicleKinematicsBatchPubSubType>(), pair_of(k, "ev2"));
  write_seed(dir, "motor_state_batch_step1250", 5, type_support<cosim::MotorStateBatchPubSubType>(),
             pair_of(m, "ev1"));
  write_seed(dir, "terrain_state_batch_step0", 6,
             type_support<cosim::TerrainStateBatchPubSubType>(), pair_of(t, "ev2"));
  write_seed(dir, "vehicle_state_batch_step50", 7,
             type_support<cosim::VehicleStateBatchPubSubType>(), pair_of(s, "ev2"));
}

}  // namespace

// UB is a bug: stop at the first report (UBSAN_OPTIONS adds to or overrides this).
extern "C" const char* __ubsan_default_options() { return "halt_on_error=1:print_stacktrace=1"; }

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  if (const char* dir = std::getenv("COSIM_SAMPLE_FUZZER_WRITE_SEEDS")) {
    write_seeds(dir);
    std::exit(0);
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  // Samples are < 200 bytes; a batch of up to 30 of them fits (a full batch is ~30 kB, but
  // its items are what matters, and the bound is checked at any size).
  if (size > 4096) return -1;
  const std::uint8_t* body = data + 1;
  const std::size_t body_size = size - 1;
  switch (data[0] % 8) {
    case 0:
      run_one<cosim::VehicleKinematics>(type_support<cosim::VehicleKinematicsPubSubType>(), body,
                                        body_size);
      break;
    case 1:
      run_one<cosim::MotorState>(type_support<cosim::MotorStatePubSubType>(), body, body_size);
      break;
    case 2:
      run_one<cosim::TerrainState>(type_support<cosim::TerrainStatePubSubType>(), body, body_size);
      break;
    case 3:
      run_one<cosim::VehicleState>(type_support<cosim::VehicleStatePubSubType>(), body, body_size);
      break;
    case 4:
      run_one<cosim::VehicleKinematicsBatch>(
          type_support<cosim::VehicleKinematicsBatchPubSubType>(), body, body_size);
      break;
    case 5:
      run_one<cosim::MotorStateBatch>(type_support<cosim::MotorStateBatchPubSubType>(), body,
                                      body_size);
      break;
    case 6:
      run_one<cosim::TerrainStateBatch>(type_support<cosim::TerrainStateBatchPubSubType>(), body,
                                        body_size);
      break;
    default:
      run_one<cosim::VehicleStateBatch>(type_support<cosim::VehicleStateBatchPubSubType>(), body,
                                        body_size);
      break;
  }
  return 0;
}
