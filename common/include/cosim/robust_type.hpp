#pragma once
// A generated Fast DDS type whose deserialisation never throws. fastcdr throws on a
// malformed payload (a bad encapsulation, say); Fast DDS 2.9 does not catch it, so any
// process on the domain could end a participant with one packet. Refusing the payload
// instead makes Fast DDS drop it. Found by tests/fuzz/sample_fuzzer.
#include <fastcdr/exceptions/Exception.h>
#include <fastdds/rtps/common/SerializedPayload.h>

namespace cosim {

template <class Generated>
class RobustType final : public Generated {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    try {
      return Generated::deserialize(payload, data);
    } catch (const eprosima::fastcdr::exception::Exception&) {
      return false;
    }
  }
};

}  // namespace cosim
