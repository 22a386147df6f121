// The one FMI 2.0 co-simulation adapter of the exported models: every function of the FMI
// 2.0 co-simulation interface, over the model's table and factory (exported_model.hpp).
// Built into each FMU with COSIM_FMU_DEFINITION naming the model's definition function
// and the generated fmu_guid.h giving the GUID of its model description.
//
// Per instance: the values of every variable (by value reference), the model made from
// the parameters, the communication point, and the phase of the FMI 2.0 state machine.
//   - Parameters (variability fixed) are set between fmi2Instantiate and
//     fmi2ExitInitializationMode; inputs from fmi2Instantiate on; outputs never.
//   - Outputs are read from fmi2EnterInitializationMode on. They are computed when read
//     after an input, a parameter or the time changed (ExportedModel::outputs: the state
//     at the present communication point and the inputs as set), so that an output with
//     direct feedthrough reflects the inputs just set.
//   - fmi2ExitInitializationMode makes the model (or refuses unusable parameters, naming
//     the first, and goes to the error phase); fmi2DoStep(t, h) advances it with the
//     inputs as last set, and the communication point becomes t + h.
// Errors are reported through the logger (category logStatusError) and returned as
// fmi2Error; a call refused in a phase or for a wrong value reference leaves the instance
// as it was, a model that cannot be made or stepped puts it in the error phase (then only
// getters, fmi2Reset and fmi2FreeInstance). FMU state, directional derivatives, input
// and output derivatives and asynchronous steps are not supported (fmi2Error).
#include <cmath>
#include <exception>
#include <initializer_list>
#include <memory>
#include <string>
#include <type_traits>

#include "fmi_api.h"
#include "fmu/export/exported_model.hpp"
#include "fmu_guid.h"  // COSIM_FMU_GUID, generated with the model description

#ifndef COSIM_FMU_DEFINITION
#error "COSIM_FMU_DEFINITION must name the exported model's definition function"
#endif

#define COSIM_FMI2_EXPORT extern "C" __attribute__((visibility("default")))

namespace cosim::fmu_export {
namespace {

const Definition& definition() { return COSIM_FMU_DEFINITION(); }

enum class Phase { instantiated, initialization, step_complete, terminated, error };

const char* to_string(Phase phase) {
  switch (phase) {
    case Phase::instantiated:
      return "instantiated";
    case Phase::initialization:
      return "initialization mode";
    case Phase::step_complete:
      return "step complete";
    case Phase::terminated:
      return "terminated";
    case Phase::error:
      return "error";
  }
  return "?";
}

const char* to_string(VariableType type) {
  switch (type) {
    case VariableType::real:
      return "Real";
    case VariableType::integer:
      return "Integer";
    case VariableType::boolean:
      return "Boolean";
  }
  return "?";
}

struct Instance {
  std::string name;
  fmi2CallbackLogger logger = nullptr;
  fmi2ComponentEnvironment environment = nullptr;
  bool log_errors = true;
  bool log_calls = false;
  Phase phase = Phase::instantiated;
  Values values;
  std::unique_ptr<ExportedModel> model;
  bool model_current = false;    ///< made from the parameters as they are
  bool outputs_current = false;  ///< computed from the inputs and time as they are
  double time_s = 0.0;           ///< the present communication point

  void reset() {
    phase = Phase::instantiated;
    values = definition().start_values();
    model.reset();
    model_current = outputs_current = false;
    time_s = 0.0;
  }
};

void log(const Instance& c, fmi2Status status, const char* category, const std::string& message) {
  if (c.logger != nullptr)
    c.logger(c.environment, c.name.c_str(), status, category, "%s", message.c_str());
}

fmi2Status fail(const Instance& c, const char* function, const std::string& message) {
  if (c.log_errors) log(c, fmi2Error, "logStatusError", std::string(function) + ": " + message);
  return fmi2Error;
}

/// The instance behind `component`, its call traced; nullptr for a null component.
Instance* instance_of(fmi2Component component, const char* function) {
  auto* c = static_cast<Instance*>(component);
  if (c != nullptr && c->log_calls) log(*c, fmi2OK, "logCalls", function);
  return c;
}

bool allowed(const Instance& c, const char* function, std::initializer_list<Phase> phases) {
  for (Phase p : phases)
    if (c.phase == p) return true;
  fail(c, function, std::string("not allowed in phase ") + to_string(c.phase));
  return false;
}

constexpr std::initializer_list<Phase> kReadable = {Phase::initialization, Phase::step_complete,
                                                    Phase::terminated, Phase::error};

/// Makes the model from the parameters unless it is made from them already.
fmi2Status make_model(Instance& c, const char* function) {
  if (c.model_current) return fmi2OK;
  const std::string problem = check_parameters(definition(), c.values);
  if (!problem.empty()) return fail(c, function, problem);
  try {
    c.model = definition().make(c.values);
  } catch (const std::exception& e) {
    return fail(c, function, e.what());
  }
  c.model_current = true;
  c.outputs_current = false;
  return fmi2OK;
}

fmi2Status compute_outputs(Instance& c, const char* function) {
  if (c.outputs_current) return fmi2OK;
  const fmi2Status made = make_model(c, function);
  if (made != fmi2OK) return made;
  c.model->outputs(c.values, c.time_s);
  c.outputs_current = true;
  return fmi2OK;
}

/// The variable `vr` names if it is of `type`, else nullptr (logged).
const Variable* variable(const Instance& c, const char* function, fmi2ValueReference vr,
                         VariableType type) {
  const std::vector<Variable>& all = definition().variables;
  if (vr >= all.size()) {
    fail(c, function, "no variable has value reference " + std::to_string(vr));
    return nullptr;
  }
  if (all[vr].type != type) {
    fail(c, function, all[vr].name + " is " + to_string(all[vr].type) + ", not " + to_string(type));
    return nullptr;
  }
  return &all[vr];
}

template <class T>
fmi2Status get_values(fmi2Component component, const char* function, VariableType type,
                      const fmi2ValueReference vr[], size_t nvr, T value[]) {
  Instance* c = instance_of(component, function);
  if (c == nullptr) return fmi2Error;
  if (!allowed(*c, function, kReadable)) return fmi2Error;
  if (nvr > 0 && (vr == nullptr || value == nullptr)) return fail(*c, function, "null array");
  try {
    bool wants_outputs = false;
    for (size_t i = 0; i < nvr; ++i) {
      const Variable* v = variable(*c, function, vr[i], type);
      if (v == nullptr) return fmi2Error;
      wants_outputs = wants_outputs || v->causality == Causality::output;
    }
    if (wants_outputs) {
      const fmi2Status computed = compute_outputs(*c, function);
      if (computed != fmi2OK) return computed;
    }
    for (size_t i = 0; i < nvr; ++i) {
      // fmi2Integer and fmi2Boolean are both int: the variable's type tells them apart.
      const double x = c->values[vr[i]];
      if constexpr (std::is_same_v<T, fmi2Real>)
        value[i] = x;
      else
        value[i] =
            type == VariableType::boolean ? (x != 0.0 ? fmi2True : fmi2False) : static_cast<T>(x);
    }
  } catch (const std::exception& e) {
    c->phase = Phase::error;
    return fail(*c, function, e.what());
  }
  return fmi2OK;
}

template <class T>
fmi2Status set_values(fmi2Component component, const char* function, VariableType type,
                      const fmi2ValueReference vr[], size_t nvr, const T value[]) {
  Instance* c = instance_of(component, function);
  if (c == nullptr) return fmi2Error;
  if (!allowed(*c, function, {Phase::instantiated, Phase::initialization, Phase::step_complete}))
    return fmi2Error;
  if (nvr > 0 && (vr == nullptr || value == nullptr)) return fail(*c, function, "null array");
  // Every value is checked before any is set.
  bool parameters = false;
  for (size_t i = 0; i < nvr; ++i) {
    const Variable* v = variable(*c, function, vr[i], type);
    if (v == nullptr) return fmi2Error;
    if (v->causality == Causality::output)
      return fail(*c, function, v->name + " is an output: it cannot be set");
    if (v->causality == Causality::parameter && c->phase == Phase::step_complete)
      return fail(*c, function,
                  v->name +
                      " is a fixed parameter: it can be set only until "
                      "fmi2ExitInitializationMode");
    parameters = parameters || v->causality == Causality::parameter;
  }
  for (size_t i = 0; i < nvr; ++i) {
    if (type == VariableType::boolean)
      c->values[vr[i]] = value[i] != fmi2False ? 1.0 : 0.0;
    else
      c->values[vr[i]] = static_cast<double>(value[i]);
  }
  if (parameters) c->model_current = false;
  c->outputs_current = false;
  return fmi2OK;
}

fmi2Status unsupported(fmi2Component component, const char* function, const char* why) {
  Instance* c = instance_of(component, function);
  if (c == nullptr) return fmi2Error;
  return fail(*c, function, std::string("not supported: ") + why);
}

constexpr const char* kNoState =
    "this FMU cannot get or set its state (canGetAndSetFMUstate=false)";
constexpr const char* kNoPending = "fmi2DoStep never returns fmi2Pending";

/// A status that is not available: fmi2Discard, as the standard says.
fmi2Status no_status(fmi2Component component, const char* function) {
  Instance* c = instance_of(component, function);
  if (c == nullptr) return fmi2Error;
  log(*c, fmi2Discard, "logStatusError",
      std::string(function) + ": no such status (" + kNoPending + ")");
  return fmi2Discard;
}

}  // namespace
}  // namespace cosim::fmu_export

using cosim::fmu_export::Instance;
using cosim::fmu_export::Phase;
using cosim::fmu_export::VariableType;
namespace fx = cosim::fmu_export;

// ---------------------------------------------------------------------------------------
// Inquire the platform and version; create and destroy an instance.

COSIM_FMI2_EXPORT const char* fmi2GetTypesPlatform(void) { return "default"; }

COSIM_FMI2_EXPORT const char* fmi2GetVersion(void) { return "2.0"; }

COSIM_FMI2_EXPORT fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType,
                                                fmi2String fmuGUID,
                                                fmi2String /*fmuResourceLocation*/,
                                                const fmi2CallbackFunctions* functions,
                                                fmi2Boolean /*visible*/, fmi2Boolean loggingOn) {
  // Errors before the instance exists go to the logger as well, under the name given.
  Instance probe;
  probe.name = instanceName != nullptr ? instanceName : "";
  if (functions != nullptr) {
    probe.logger = functions->logger;
    probe.environment = functions->componentEnvironment;
  }
  const char* function = "fmi2Instantiate";
  if (instanceName == nullptr || *instanceName == '\0') {
    fx::fail(probe, function, "an instance needs a name");
    return nullptr;
  }
  if (fmuType != fmi2CoSimulation) {
    fx::fail(probe, function, "this FMU is for co-simulation only (fmuType fmi2CoSimulation)");
    return nullptr;
  }
  if (fmuGUID == nullptr || std::string(fmuGUID) != COSIM_FMU_GUID) {
    fx::fail(probe, function,
             std::string("GUID ") + (fmuGUID != nullptr ? fmuGUID : "(null)") +
                 " is not this FMU's " + COSIM_FMU_GUID +
                 ": the model description does not belong to this binary");
    return nullptr;
  }
  try {
    auto c = std::make_unique<Instance>();
    c->name = probe.name;
    c->logger = probe.logger;
    c->environment = probe.environment;
    c->log_calls = loggingOn != fmi2False;
    c->reset();
    if (c->log_calls) fx::log(*c, fmi2OK, "logCalls", function);
    return c.release();
  } catch (const std::exception& e) {
    fx::fail(probe, function, e.what());
    return nullptr;
  }
}

COSIM_FMI2_EXPORT void fmi2FreeInstance(fmi2Component c) {
  delete fx::instance_of(c, "fmi2FreeInstance");
}

COSIM_FMI2_EXPORT fmi2Status fmi2SetDebugLogging(fmi2Component component, fmi2Boolean loggingOn,
                                                 size_t nCategories,
                                                 const fmi2String categories[]) {
  const char* function = "fmi2SetDebugLogging";
  Instance* c = fx::instance_of(component, function);
  if (c == nullptr) return fmi2Error;
  const bool on = loggingOn != fmi2False;
  if (nCategories == 0) {  // every category
    c->log_errors = true;
    c->log_calls = on;
    return fmi2OK;
  }
  if (categories == nullptr) return fx::fail(*c, function, "null categories");
  for (size_t i = 0; i < nCategories; ++i) {
    const std::string category = categories[i] != nullptr ? categories[i] : "";
    if (category == "logStatusError")
      c->log_errors = on;
    else if (category == "logCalls")
      c->log_calls = on;
    else
      return fx::fail(*c, function, "no log category \"" + category + "\"");
  }
  return fmi2OK;
}

// ---------------------------------------------------------------------------------------
// Initialization, termination, reset.

COSIM_FMI2_EXPORT fmi2Status fmi2SetupExperiment(fmi2Component component,
                                                 fmi2Boolean /*toleranceDefined*/,
                                                 fmi2Real /*tolerance*/, fmi2Real startTime,
                                                 fmi2Boolean /*stopTimeDefined*/,
                                                 fmi2Real /*stopTime*/) {
  const char* function = "fmi2SetupExperiment";
  Instance* c = fx::instance_of(component, function);
  if (c == nullptr) return fmi2Error;
  if (!fx::allowed(*c, function, {Phase::instantiated})) return fmi2Error;
  if (!std::isfinite(startTime)) return fx::fail(*c, function, "the start time must be finite");
  c->time_s = startTime;
  c->outputs_current = false;
  return fmi2OK;
}

COSIM_FMI2_EXPORT fmi2Status fmi2EnterInitializationMode(fmi2Component component) {
  const char* function = "fmi2EnterInitializationMode";
  Instance* c = fx::instance_of(component, function);
  if (c == nullptr) return fmi2Error;
  if (!fx::allowed(*c, function, {Phase::instantiated})) return fmi2Error;
  c->phase = Phase::initialization;
  return fmi2OK;
}

COSIM_FMI2_EXPORT fmi2Status fmi2ExitInitializationMode(fmi2Component component) {
  const char* function = "fmi2ExitInitializationMode";
  Instance* c = fx::instance_of(component, function);
  if (c == nullptr) return fmi2Error;
  if (!fx::allowed(*c, function, {Phase::initialization})) return fmi2Error;
  if (fx::make_model(*c, function) != fmi2OK) {
    c->phase = Phase::error;
    return fmi2Error;
  }
  c->phase = Phase::step_complete;
  return fmi2OK;
}

COSIM_FMI2_EXPORT fmi2Status fmi2Terminate(fmi2Component component) {
  const char* function = "fmi2Terminate";
  Instance* c = fx::instance_of(component, function);
  if (c == nullptr) return fmi2Error;
  if (!fx::allowed(*c, function, {Phase::step_complete})) return fmi2Error;
  c->phase = Phase::terminated;
  return fmi2OK;
}

COSIM_FMI2_EXPORT fmi2Status fmi2Reset(fmi2Component component) {
  Instance* c = fx::instance_of(component, "fmi2Reset");
  if (c == nullptr) return fmi2Error;
  c->reset();
  return fmi2OK;
}

// ---------------------------------------------------------------------------------------
// Getting and setting values.

COSIM_FMI2_EXPORT fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                         fmi2Real value[]) {
  return fx::get_values(c, "fmi2GetReal", VariableType::real, vr, nvr, value);
}

COSIM_FMI2_EXPORT fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[],
                                            size_t nvr, fmi2Integer value[]) {
  return fx::get_values(c, "fmi2GetInteger", VariableType::integer, vr, nvr, value);
}

COSIM_FMI2_EXPORT fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[],
                                            size_t nvr, fmi2Boolean value[]) {
  return fx::get_values(c, "fmi2GetBoolean", VariableType::boolean, vr, nvr, value);
}

COSIM_FMI2_EXPORT fmi2Status fmi2GetString(fmi2Component component, const fmi2ValueReference vr[],
                                           size_t nvr, fmi2String /*value*/[]) {
  Instance* c = fx::instance_of(component, "fmi2GetString");
  if (c == nullptr) return fmi2Error;
  if (nvr == 0) return fmi2OK;
  return fx::fail(*c, "fmi2GetString",
                  "this FMU has no String variables (value reference " +
                      std::to_string(vr != nullptr ? vr[0] : 0) + ")");
}

COSIM_FMI2_EXPORT fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                         const fmi2Real value[]) {
  return fx::set_values(c, "fmi2SetReal", VariableType::real, vr, nvr, value);
}

COSIM_FMI2_EXPORT fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[],
                                            size_t nvr, const fmi2Integer value[]) {
  return fx::set_values(c, "fmi2SetInteger", VariableType::integer, vr, nvr, value);
}

COSIM_FMI2_EXPORT fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[],
                                            size_t nvr, const fmi2Boolean value[]) {
  return fx::set_values(c, "fmi2SetBoolean", VariableType::boolean, vr, nvr, value);
}

COSIM_FMI2_EXPORT fmi2Status fmi2SetString(fmi2Component component, const fmi2ValueReference vr[],
                                           size_t nvr, const fmi2String /*value*/[]) {
  Instance* c = fx::instance_of(component, "fmi2SetString");
  if (c == nullptr) return fmi2Error;
  if (nvr == 0) return fmi2OK;
  return fx::fail(*c, "fmi2SetString",
                  "this FMU has no String variables (value reference " +
                      std::to_string(vr != nullptr ? vr[0] : 0) + ")");
}

// ---------------------------------------------------------------------------------------
// Not supported: FMU state, directional derivatives.

COSIM_FMI2_EXPORT fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate* /*state*/) {
  return fx::unsupported(c, "fmi2GetFMUstate", fx::kNoState);
}

COSIM_FMI2_EXPORT fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate /*state*/) {
  return fx::unsupported(c, "fmi2SetFMUstate", fx::kNoState);
}

COSIM_FMI2_EXPORT fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate* state) {
  // Freeing no state is a no-op, as the standard says; no other state was ever given out.
  if (state == nullptr || *state == nullptr)
    return fx::instance_of(c, "fmi2FreeFMUstate") != nullptr ? fmi2OK : fmi2Error;
  return fx::unsupported(c, "fmi2FreeFMUstate", fx::kNoState);
}

COSIM_FMI2_EXPORT fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate /*state*/,
                                                        size_t* /*size*/) {
  return fx::unsupported(c, "fmi2SerializedFMUstateSize", fx::kNoState);
}

COSIM_FMI2_EXPORT fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate /*state*/,
                                                   fmi2Byte /*serializedState*/[],
                                                   size_t /*size*/) {
  return fx::unsupported(c, "fmi2SerializeFMUstate", fx::kNoState);
}

COSIM_FMI2_EXPORT fmi2Status fmi2DeSerializeFMUstate(fmi2Component c,
                                                     const fmi2Byte /*serializedState*/[],
                                                     size_t /*size*/, fmi2FMUstate* /*state*/) {
  return fx::unsupported(c, "fmi2DeSerializeFMUstate", fx::kNoState);
}

COSIM_FMI2_EXPORT fmi2Status fmi2GetDirectionalDerivative(
    fmi2Component c, const fmi2ValueReference /*unknowns*/[], size_t /*nUnknown*/,
    const fmi2ValueReference /*knowns*/[], size_t /*nKnown*/, const fmi2Real /*dvKnown*/[],
    fmi2Real /*dvUnknown*/[]) {
  return fx::unsupported(c, "fmi2GetDirectionalDerivative",
                         "no directional derivatives (providesDirectionalDerivative=false)");
}

// ---------------------------------------------------------------------------------------
// Co-simulation.

COSIM_FMI2_EXPORT fmi2Status fmi2SetRealInputDerivatives(fmi2Component c,
                                                         const fmi2ValueReference /*vr*/[],
                                                         size_t /*nvr*/,
                                                         const fmi2Integer /*order*/[],
                                                         const fmi2Real /*value*/[]) {
  return fx::unsupported(c, "fmi2SetRealInputDerivatives",
                         "inputs are held over a step (canInterpolateInputs=false)");
}

COSIM_FMI2_EXPORT fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c,
                                                          const fmi2ValueReference /*vr*/[],
                                                          size_t /*nvr*/,
                                                          const fmi2Integer /*order*/[],
                                                          fmi2Real /*value*/[]) {
  return fx::unsupported(c, "fmi2GetRealOutputDerivatives",
                         "no output derivatives (maxOutputDerivativeOrder=0)");
}

COSIM_FMI2_EXPORT fmi2Status fmi2DoStep(fmi2Component component, fmi2Real currentCommunicationPoint,
                                        fmi2Real communicationStepSize,
                                        fmi2Boolean /*noSetFMUStatePriorToCurrentPoint*/) {
  const char* function = "fmi2DoStep";
  Instance* c = fx::instance_of(component, function);
  if (c == nullptr) return fmi2Error;
  if (!fx::allowed(*c, function, {Phase::step_complete})) return fmi2Error;
  if (!std::isfinite(currentCommunicationPoint) || !(communicationStepSize > 0.0) ||
      !std::isfinite(communicationStepSize))
    return fx::fail(*c, function,
                    "the communication point must be finite and the step size finite and > 0");
  try {
    c->model->advance(c->values, currentCommunicationPoint, communicationStepSize);
  } catch (const std::exception& e) {
    c->phase = Phase::error;
    return fx::fail(*c, function, e.what());
  }
  c->time_s = currentCommunicationPoint + communicationStepSize;
  c->outputs_current = false;
  return fmi2OK;
}

COSIM_FMI2_EXPORT fmi2Status fmi2CancelStep(fmi2Component c) {
  return fx::unsupported(c, "fmi2CancelStep", fx::kNoPending);
}

COSIM_FMI2_EXPORT fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind /*s*/,
                                           fmi2Status* /*value*/) {
  return fx::no_status(c, "fmi2GetStatus");
}

COSIM_FMI2_EXPORT fmi2Status fmi2GetRealStatus(fmi2Component component, const fmi2StatusKind s,
                                               fmi2Real* value) {
  const char* function = "fmi2GetRealStatus";
  if (s != fmi2LastSuccessfulTime || value == nullptr) return fx::no_status(component, function);
  Instance* c = fx::instance_of(component, function);
  if (c == nullptr) return fmi2Error;
  *value = c->time_s;  // every step succeeds in full
  return fmi2OK;
}

COSIM_FMI2_EXPORT fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind /*s*/,
                                                  fmi2Integer* /*value*/) {
  return fx::no_status(c, "fmi2GetIntegerStatus");
}

COSIM_FMI2_EXPORT fmi2Status fmi2GetBooleanStatus(fmi2Component component, const fmi2StatusKind s,
                                                  fmi2Boolean* value) {
  const char* function = "fmi2GetBooleanStatus";
  if (s != fmi2Terminated || value == nullptr) return fx::no_status(component, function);
  if (fx::instance_of(component, function) == nullptr) return fmi2Error;
  *value = fmi2False;  // the slave never asks to end the simulation
  return fmi2OK;
}

COSIM_FMI2_EXPORT fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind /*s*/,
                                                 fmi2String* /*value*/) {
  return fx::no_status(c, "fmi2GetStringStatus");
}

// Each function defined above has the signature fmi_api.h declares for it.
#define COSIM_FMI2_SIGNATURE(name) \
  static_assert(std::is_same_v<decltype(name), name##_t>, #name " has the wrong signature");
COSIM_FMI2_SIGNATURE(fmi2GetTypesPlatform)
COSIM_FMI2_SIGNATURE(fmi2GetVersion)
COSIM_FMI2_SIGNATURE(fmi2SetDebugLogging)
COSIM_FMI2_SIGNATURE(fmi2Instantiate)
COSIM_FMI2_SIGNATURE(fmi2FreeInstance)
COSIM_FMI2_SIGNATURE(fmi2SetupExperiment)
COSIM_FMI2_SIGNATURE(fmi2EnterInitializationMode)
COSIM_FMI2_SIGNATURE(fmi2ExitInitializationMode)
COSIM_FMI2_SIGNATURE(fmi2Terminate)
COSIM_FMI2_SIGNATURE(fmi2Reset)
COSIM_FMI2_SIGNATURE(fmi2GetReal)
COSIM_FMI2_SIGNATURE(fmi2GetInteger)
COSIM_FMI2_SIGNATURE(fmi2GetBoolean)
COSIM_FMI2_SIGNATURE(fmi2GetString)
COSIM_FMI2_SIGNATURE(fmi2SetReal)
COSIM_FMI2_SIGNATURE(fmi2SetInteger)
COSIM_FMI2_SIGNATURE(fmi2SetBoolean)
COSIM_FMI2_SIGNATURE(fmi2SetString)
COSIM_FMI2_SIGNATURE(fmi2GetFMUstate)
COSIM_FMI2_SIGNATURE(fmi2SetFMUstate)
COSIM_FMI2_SIGNATURE(fmi2FreeFMUstate)
COSIM_FMI2_SIGNATURE(fmi2SerializedFMUstateSize)
COSIM_FMI2_SIGNATURE(fmi2SerializeFMUstate)
COSIM_FMI2_SIGNATURE(fmi2DeSerializeFMUstate)
COSIM_FMI2_SIGNATURE(fmi2GetDirectionalDerivative)
COSIM_FMI2_SIGNATURE(fmi2SetRealInputDerivatives)
COSIM_FMI2_SIGNATURE(fmi2GetRealOutputDerivatives)
COSIM_FMI2_SIGNATURE(fmi2DoStep)
COSIM_FMI2_SIGNATURE(fmi2CancelStep)
COSIM_FMI2_SIGNATURE(fmi2GetStatus)
COSIM_FMI2_SIGNATURE(fmi2GetRealStatus)
COSIM_FMI2_SIGNATURE(fmi2GetIntegerStatus)
COSIM_FMI2_SIGNATURE(fmi2GetBooleanStatus)
COSIM_FMI2_SIGNATURE(fmi2GetStringStatus)
#undef COSIM_FMI2_SIGNATURE
