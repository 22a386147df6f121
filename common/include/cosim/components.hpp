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

/// Where a model is in the run when it is called.
struct StepContext {
  Step step = 0;
  SimTimeNs time_ns = 0;  ///< step x period
  double step_s = 0.0;    ///< the period in seconds, for the model's arithmetic
  std::size_t vehicle = 0;
};

/// One vehicle's instance of a component's model: plain C++, no DDS, no wall clock.
/// Life cycle: made before the run; then, for each step n in order: outputs() once per
/// topic of the component, each as soon as the inputs that topic's outputs depend on are
/// there, then advance() with every input.
class ComponentModel {
 public:
  virtual ~ComponentModel() = default;
  /// The outputs at step n (every output, in the interface's output order) from the state
  /// and `inputs` (the interface's input order; an unconnected input holds its default, an
  /// input taking many connections their sum). Inputs that no output of the topic being
  /// published depends on may still be NaN. Must not advance the state, unless the kind
  /// has one topic whose outputs depend on every input (then it is called once per step,
  /// with every input, right before advance()).
  virtual void outputs(const StepContext& at, const std::vector<double>& inputs,
                       std::vector<double>& outputs) = 0;
  /// Advances the state from step n to n + 1 with every input of step n.
  virtual void advance(const StepContext& at, const std::vector<double>& inputs) = 0;
};

/// A configured component: its ports and how to make its model for vehicle number i.
struct ComponentSetup {
  ComponentInterface interface;
  std::function<std::unique_ptr<ComponentModel>(std::size_t vehicle_index)> make_model;
  /// Every parameter as the model uses it, defaults included, as a JSON object: what an
  /// external program playing the component is given (`exec:` placeholder {params_json}).
  std::string parameters_json;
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
