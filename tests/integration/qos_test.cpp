// The XML profile that external Fast DDS participants load says what the built-in
// services do.
#include <gtest/gtest.h>

#include "cosim/dds.hpp"
#include "process.hpp"

namespace cosim::testing {
namespace {

TEST(DdsQos, XmlProfileMatchesTheBuiltInQos) {
  DdsParticipant dds(130, "qos-check");
  EXPECT_EQ(dds.compare_with_qos_profiles(source_path("configs/qos/cosim.xml")), "");
}

}  // namespace
}  // namespace cosim::testing
