#pragma once
// Component kinds known by name: each declares its ports for an instance (they may depend
// on its parameters), reads its own `parameters:`, and makes one model per vehicle. A kind
// lives in its own folder (services/<kind>/) and is registered once, in services/kinds.cpp.
//
// These are the kinds whose samples travel as cosim::SignalSample (values in the order of
// their topic's outputs). The paper's vehicle, motor and terrain keep their IDL types and
// their own participants.
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "cosim/parameters.hpp"
#include "cosim/sim_time.hpp"
#include "cosim/system.hpp"

namespace cosim {

/// One vehicle's instance of a component's model: plain C++, no DDS, no wall clock.
/// Life cycle: made before the run, then step() once per step of the component, in order.
class ComponentModel {
 public:
  virtual ~ComponentModel() = default;
  /// Step n at `time_ns` (= n x period; `step_s` is the period in seconds). `inputs` holds
  /// every input's value at this instant in the interface's input order (an unconnected
  /// input its default; an input taking many connections their sum). The model writes every
  /// output, in the interface's output order, and advances its state to step n + 1.
  virtual void step(Step n, SimTimeNs time_ns, double step_s, const std::vector<double>& inputs,
                    std::vector<double>& outputs) = 0;
};

/// A configured component: its ports and how to make its model for vehicle number i.
struct ComponentSetup {
  ComponentInterface interface;
  std::function<std::unique_ptr<ComponentModel>(std::size_t vehicle_index)> make_model;
};

struct ComponentKind {
  std::string name;
  std::string description;
  std::vector<std::string> parameter_keys;  ///< what `parameters:` may hold
  SimTimeNs default_period_ns = 0;          ///< 0: the component must give one
  /// Reads `parameters:` (a bad value throws ScenarioError naming its key).
  std::function<ComponentSetup(const Parameters&)> configure;
};

class KindRegistry {
 public:
  /// Adds a kind; a second kind of the same name is a programming error (std::logic_error).
  void add(ComponentKind kind);
  const ComponentKind* find(const std::string& name) const;
  std::vector<std::string> names() const;

 private:
  std::vector<ComponentKind> kinds_;
};

/// Every builtin kind (filled once, on first use, by register_builtin_kinds).
const KindRegistry& kind_registry();

/// Registers the project's builtin kinds; defined by the services (services/kinds.cpp).
void register_builtin_kinds(KindRegistry& registry);

}  // namespace cosim
