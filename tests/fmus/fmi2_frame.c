/* The FMI 2.0 co-simulation functions of the test FMUs, around the model each one defines
 * (fmi2_frame.h). */
#include "fmi2_frame.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define FMI2_EXPORT __attribute__((visibility("default")))

/* Declared from the project's function types, so that the compiler checks each definition
 * against the standard's signature. */
FMI2_EXPORT fmi2GetTypesPlatform_t fmi2GetTypesPlatform;
FMI2_EXPORT fmi2GetVersion_t fmi2GetVersion;
FMI2_EXPORT fmi2SetDebugLogging_t fmi2SetDebugLogging;
FMI2_EXPORT fmi2Instantiate_t fmi2Instantiate;
FMI2_EXPORT fmi2FreeInstance_t fmi2FreeInstance;
FMI2_EXPORT fmi2SetupExperiment_t fmi2SetupExperiment;
FMI2_EXPORT fmi2EnterInitializationMode_t fmi2EnterInitializationMode;
FMI2_EXPORT fmi2ExitInitializationMode_t fmi2ExitInitializationMode;
FMI2_EXPORT fmi2Terminate_t fmi2Terminate;
FMI2_EXPORT fmi2Reset_t fmi2Reset;
FMI2_EXPORT fmi2GetReal_t fmi2GetReal;
FMI2_EXPORT fmi2GetInteger_t fmi2GetInteger;
FMI2_EXPORT fmi2GetBoolean_t fmi2GetBoolean;
FMI2_EXPORT fmi2GetString_t fmi2GetString;
FMI2_EXPORT fmi2SetReal_t fmi2SetReal;
FMI2_EXPORT fmi2SetInteger_t fmi2SetInteger;
FMI2_EXPORT fmi2SetBoolean_t fmi2SetBoolean;
FMI2_EXPORT fmi2SetString_t fmi2SetString;
FMI2_EXPORT fmi2GetFMUstate_t fmi2GetFMUstate;
FMI2_EXPORT fmi2SetFMUstate_t fmi2SetFMUstate;
FMI2_EXPORT fmi2FreeFMUstate_t fmi2FreeFMUstate;
FMI2_EXPORT fmi2SerializedFMUstateSize_t fmi2SerializedFMUstateSize;
FMI2_EXPORT fmi2SerializeFMUstate_t fmi2SerializeFMUstate;
FMI2_EXPORT fmi2DeSerializeFMUstate_t fmi2DeSerializeFMUstate;
FMI2_EXPORT fmi2GetDirectionalDerivative_t fmi2GetDirectionalDerivative;
FMI2_EXPORT fmi2SetRealInputDerivatives_t fmi2SetRealInputDerivatives;
FMI2_EXPORT fmi2GetRealOutputDerivatives_t fmi2GetRealOutputDerivatives;
FMI2_EXPORT fmi2DoStep_t fmi2DoStep;
FMI2_EXPORT fmi2CancelStep_t fmi2CancelStep;
FMI2_EXPORT fmi2GetStatus_t fmi2GetStatus;
FMI2_EXPORT fmi2GetRealStatus_t fmi2GetRealStatus;
FMI2_EXPORT fmi2GetIntegerStatus_t fmi2GetIntegerStatus;
FMI2_EXPORT fmi2GetBooleanStatus_t fmi2GetBooleanStatus;
FMI2_EXPORT fmi2GetStringStatus_t fmi2GetStringStatus;

/* ---------------------------------------------------------------------------------- */
/* Logging */

/* The logger takes a printf format: the message is formatted here and its '%' doubled, so
 * that an importer which formats it and one which prints it as it is both show the text. */
static void log_message(fmi2CallbackLogger logger, fmi2ComponentEnvironment environment,
                        const char* name, fmi2Status status, const char* category,
                        const char* format, va_list arguments) {
  if (!logger) return;
  char text[512];
  vsnprintf(text, sizeof text, format, arguments);
  char escaped[2 * sizeof text];
  size_t n = 0;
  for (const char* p = text; *p; ++p) {
    if (*p == '%') escaped[n++] = '%';
    escaped[n++] = *p;
  }
  escaped[n] = '\0';
  logger(environment, name, status, category, escaped);
}

void fmi2_log(Fmi2Instance* instance, fmi2Status status, const char* category, const char* format,
              ...) {
  va_list arguments;
  va_start(arguments, format);
  log_message(instance->logger, instance->environment, instance->name, status, category, format,
              arguments);
  va_end(arguments);
}

/* Logs an error of the instance and puts it in the error state. */
static fmi2Status fail(Fmi2Instance* instance, const char* format, ...)
    __attribute__((format(printf, 2, 3)));
static fmi2Status fail(Fmi2Instance* instance, const char* format, ...) {
  va_list arguments;
  va_start(arguments, format);
  log_message(instance->logger, instance->environment, instance->name, fmi2Error, "logStatusError",
              format, arguments);
  va_end(arguments);
  instance->state = FMI2_STATE_ERROR;
  return fmi2Error;
}

/* ---------------------------------------------------------------------------------- */
/* States and variables */

#define IN(state) (1u << (state))
#define GETTABLE                                                                              \
  (IN(FMI2_STATE_INITIALIZATION) | IN(FMI2_STATE_STEP_COMPLETE) | IN(FMI2_STATE_TERMINATED) | \
   IN(FMI2_STATE_ERROR))
#define SETTABLE \
  (IN(FMI2_STATE_INSTANTIATED) | IN(FMI2_STATE_INITIALIZATION) | IN(FMI2_STATE_STEP_COMPLETE))

/* The states' names in the standard's state machine. */
static const char* state_name(Fmi2State state) {
  switch (state) {
    case FMI2_STATE_INSTANTIATED:
      return "instantiated";
    case FMI2_STATE_INITIALIZATION:
      return "initializationMode";
    case FMI2_STATE_STEP_COMPLETE:
      return "stepComplete";
    case FMI2_STATE_TERMINATED:
      return "terminated";
    case FMI2_STATE_ERROR:
      return "error";
  }
  return "unknown";
}

/* Whether function may be called in the instance's state; logs why not. */
static bool allowed(Fmi2Instance* instance, const char* function, unsigned states) {
  if (states & IN(instance->state)) return true;
  fail(instance, "%s: not allowed in state %s%s", function, state_name(instance->state),
       instance->state == FMI2_STATE_ERROR
           ? " (after an fmi2Error only the getters, fmi2Reset and fmi2FreeInstance are)"
           : "");
  return false;
}

static const char* type_name(Fmi2VariableType type) {
  switch (type) {
    case FMI2_REAL:
      return "Real";
    case FMI2_INTEGER:
      return "Integer";
    case FMI2_BOOLEAN:
      return "Boolean";
    case FMI2_STRING:
      return "String";
  }
  return "unknown";
}

static char* copy_string(Fmi2Instance* instance, const char* text) {
  size_t size = strlen(text) + 1;
  char* copy = instance->allocate(size, 1);
  if (copy) memcpy(copy, text, size);
  return copy;
}

static void free_strings(Fmi2Instance* instance) {
  for (size_t i = 0; i < fmi2_model.variable_count; ++i) {
    if (fmi2_model.variables[i].type == FMI2_STRING) {
      instance->free(instance->values[i].string);
      instance->values[i].string = NULL;
    }
  }
}

/* Every variable to its start value (calculated ones to 0), the times to 0. */
static bool apply_start_values(Fmi2Instance* instance) {
  for (size_t i = 0; i < fmi2_model.variable_count; ++i) {
    const Fmi2Variable* variable = &fmi2_model.variables[i];
    Fmi2Value* value = &instance->values[i];
    switch (variable->type) {
      case FMI2_REAL:
        value->real = variable->start;
        break;
      case FMI2_INTEGER:
        value->integer = (fmi2Integer)variable->start;
        break;
      case FMI2_BOOLEAN:
        value->boolean = variable->start != 0.0 ? fmi2True : fmi2False;
        break;
      case FMI2_STRING:
        value->string = copy_string(instance, variable->start_string ? variable->start_string : "");
        if (!value->string) return false;
        break;
    }
  }
  instance->start_time = 0.0;
  instance->stop_time_defined = false;
  instance->stop_time = 0.0;
  instance->time = 0.0;
  return true;
}

/* The variable of a value reference, of the type a getter or setter handles; logs why not. */
static const Fmi2Variable* variable_of(Fmi2Instance* instance, const char* function,
                                       fmi2ValueReference vr, Fmi2VariableType type) {
  if (vr >= fmi2_model.variable_count) {
    fail(instance, "%s: %s has no variable with value reference %u", function,
         fmi2_model.identifier, vr);
    return NULL;
  }
  const Fmi2Variable* variable = &fmi2_model.variables[vr];
  if (variable->type != type) {
    fail(instance, "%s: value reference %u (%s) is a %s, not a %s", function, vr, variable->name,
         type_name(variable->type), type_name(type));
    return NULL;
  }
  return variable;
}

/* Whether the variable may be set in the instance's state; logs why not. */
static bool settable(Fmi2Instance* instance, const char* function, const Fmi2Variable* variable) {
  if (variable->causality == FMI2_INPUT) return true;
  if (variable->causality != FMI2_PARAMETER) {
    fail(instance, "%s: %s is %s, it cannot be set", function, variable->name,
         variable->causality == FMI2_OUTPUT ? "an output" : "a local variable");
    return false;
  }
  if (instance->state == FMI2_STATE_STEP_COMPLETE && variable->variability != FMI2_TUNABLE) {
    fail(instance,
         "%s: %s is a fixed parameter, it can only be set before "
         "fmi2ExitInitializationMode",
         function, variable->name);
    return false;
  }
  return true;
}

static bool within_bounds(Fmi2Instance* instance, const char* function,
                          const Fmi2Variable* variable, double value) {
  if (value >= variable->min && value <= variable->max) return true;
  fail(instance, "%s: %s = %g is outside its range [%g, %g]", function, variable->name, value,
       variable->min, variable->max);
  return false;
}

/* Checks a getter's or setter's call: the instance, its state, the arrays and each value
 * reference's type. */
static bool check_access(Fmi2Instance* instance, const char* function, unsigned states,
                         Fmi2VariableType type, const fmi2ValueReference vr[], size_t nvr,
                         const void* values) {
  if (!allowed(instance, function, states)) return false;
  if (nvr > 0 && (!vr || !values)) {
    fail(instance, "%s: NULL array for %zu value references", function, nvr);
    return false;
  }
  for (size_t i = 0; i < nvr; ++i) {
    if (!variable_of(instance, function, vr[i], type)) return false;
  }
  return true;
}

/* After a set: the initial values or the direct feedthrough outputs. */
static void recompute(Fmi2Instance* instance) {
  if (instance->state == FMI2_STATE_INITIALIZATION) {
    fmi2_model.initialize(instance);
  } else if (instance->state == FMI2_STATE_STEP_COMPLETE && fmi2_model.update) {
    fmi2_model.update(instance);
  }
}

/* ---------------------------------------------------------------------------------- */
/* Instances */

const char* fmi2GetTypesPlatform(void) { return "default"; }

const char* fmi2GetVersion(void) { return "2.0"; }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[]) {
  Fmi2Instance* instance = c;
  if (!instance) return fmi2Error;
  if (!allowed(instance, "fmi2SetDebugLogging", SETTABLE | IN(FMI2_STATE_TERMINATED))) {
    return fmi2Error;
  }
  /* The one category the modelDescription.xml files declare. */
  for (size_t i = 0; i < nCategories; ++i) {
    const char* category = categories ? categories[i] : NULL;
    if (!category || strcmp(category, "logStatusError") != 0) {
      return fail(instance, "fmi2SetDebugLogging: unknown log category \"%s\"",
                  category ? category : "(null)");
    }
  }
  instance->logging_on = loggingOn != fmi2False;
  return fmi2OK;
}

/* Logs an fmi2Instantiate error, before there is an instance. */
static void instantiate_error(const fmi2CallbackFunctions* functions, fmi2String name,
                              const char* format, ...) __attribute__((format(printf, 3, 4)));
static void instantiate_error(const fmi2CallbackFunctions* functions, fmi2String name,
                              const char* format, ...) {
  va_list arguments;
  va_start(arguments, format);
  log_message(functions->logger, functions->componentEnvironment, name ? name : "", fmi2Error,
              "logStatusError", format, arguments);
  va_end(arguments);
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation,
                              const fmi2CallbackFunctions* functions, fmi2Boolean visible,
                              fmi2Boolean loggingOn) {
  (void)fmuResourceLocation; /* the test FMUs have no resources */
  (void)visible;
  if (!functions) return NULL;
  if (!instanceName || !*instanceName) {
    instantiate_error(functions, instanceName, "fmi2Instantiate: the instance name is empty");
    return NULL;
  }
  if (fmuType != fmi2CoSimulation) {
    instantiate_error(functions, instanceName,
                      "fmi2Instantiate: %s is a co-simulation FMU only, fmuType must be "
                      "fmi2CoSimulation",
                      fmi2_model.identifier);
    return NULL;
  }
  if (!fmuGUID || strcmp(fmuGUID, fmi2_model.guid) != 0) {
    instantiate_error(functions, instanceName,
                      "fmi2Instantiate: GUID %s does not match %s's %s (another "
                      "modelDescription.xml?)",
                      fmuGUID ? fmuGUID : "(null)", fmi2_model.identifier, fmi2_model.guid);
    return NULL;
  }
  /* The importer's memory functions when it gives both, the C library's otherwise. */
  bool callbacks = functions->allocateMemory && functions->freeMemory;
  fmi2CallbackAllocateMemory allocate = callbacks ? functions->allocateMemory : calloc;
  fmi2CallbackFreeMemory release = callbacks ? functions->freeMemory : free;
  Fmi2Instance* instance =
      allocate(1, sizeof(Fmi2Instance) + fmi2_model.variable_count * sizeof(Fmi2Value));
  if (!instance) {
    instantiate_error(functions, instanceName, "fmi2Instantiate: out of memory");
    return NULL;
  }
  instance->logger = functions->logger;
  instance->allocate = allocate;
  instance->free = release;
  instance->environment = functions->componentEnvironment;
  instance->logging_on = loggingOn != fmi2False;
  instance->state = FMI2_STATE_INSTANTIATED;
  instance->name = copy_string(instance, instanceName);
  if (!instance->name || !apply_start_values(instance)) {
    instantiate_error(functions, instanceName, "fmi2Instantiate: out of memory");
    fmi2FreeInstance(instance);
    return NULL;
  }
  return instance;
}

void fmi2FreeInstance(fmi2Component c) {
  Fmi2Instance* instance = c;
  if (!instance) return;
  free_strings(instance);
  instance->free(instance->name);
  instance->free(instance);
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime) {
  (void)toleranceDefined; /* the models are solved exactly */
  (void)tolerance;
  Fmi2Instance* instance = c;
  if (!instance) return fmi2Error;
  if (!allowed(instance, "fmi2SetupExperiment", IN(FMI2_STATE_INSTANTIATED))) return fmi2Error;
  if (!isfinite(startTime)) {
    return fail(instance, "fmi2SetupExperiment: startTime %g is not finite", startTime);
  }
  if (stopTimeDefined && !(stopTime >= startTime)) {
    return fail(instance, "fmi2SetupExperiment: stopTime %g is before startTime %g", stopTime,
                startTime);
  }
  instance->start_time = startTime;
  instance->time = startTime;
  instance->stop_time_defined = stopTimeDefined != fmi2False;
  instance->stop_time = stopTime;
  return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
  Fmi2Instance* instance = c;
  if (!instance) return fmi2Error;
  if (!allowed(instance, "fmi2EnterInitializationMode", IN(FMI2_STATE_INSTANTIATED))) {
    return fmi2Error;
  }
  instance->state = FMI2_STATE_INITIALIZATION;
  fmi2_model.initialize(instance);
  return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
  Fmi2Instance* instance = c;
  if (!instance) return fmi2Error;
  if (!allowed(instance, "fmi2ExitInitializationMode", IN(FMI2_STATE_INITIALIZATION))) {
    return fmi2Error;
  }
  fmi2_model.initialize(instance);
  instance->state = FMI2_STATE_STEP_COMPLETE;
  return fmi2OK;
}

fmi2Status fmi2Terminate(fmi2Component c) {
  Fmi2Instance* instance = c;
  if (!instance) return fmi2Error;
  if (!allowed(instance, "fmi2Terminate", IN(FMI2_STATE_STEP_COMPLETE))) return fmi2Error;
  instance->state = FMI2_STATE_TERMINATED;
  return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component c) {
  Fmi2Instance* instance = c;
  if (!instance) return fmi2Error;
  free_strings(instance);
  if (!apply_start_values(instance)) return fail(instance, "fmi2Reset: out of memory");
  instance->state = FMI2_STATE_INSTANTIATED;
  return fmi2OK;
}

/* ---------------------------------------------------------------------------------- */
/* Getters and setters */

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                       fmi2Real value[]) {
  Fmi2Instance* instance = c;
  if (!instance) return fmi2Error;
  if (!check_access(instance, "fmi2GetReal", GETTABLE, FMI2_REAL, vr, nvr, value)) {
    return fmi2Error;
  }
  for (size_t i = 0; i < nvr; ++i) value[i] = instance->values[vr[i]].real;
  return fmi2OK;
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          fmi2Integer value[]) {
  Fmi2Instance* instance = c;
  if (!instance) return fmi2Error;
  if (!check_access(instance, "fmi2GetInteger", GETTABLE, FMI2_INTEGER, vr, nvr, value)) {
    return fmi2Error;
  }
  for (size_t i = 0; i < nvr; ++i) value[i] = instance->values[vr[i]].integer;
  return fmi2OK;
}

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          fmi2Boolean value[]) {
  Fmi2Instance* instance = c;
  if (!instance) return fmi2Error;
  if (!check_access(instance, "fmi2GetBoolean", GETTABLE, FMI2_BOOLEAN, vr, nvr, value)) {
    return fmi2Error;
  }
  for (size_t i = 0; i < nvr; ++i) value[i] = instance->values[vr[i]].boolean;
  return fmi2OK;
}

/* The strings stay valid until the next set of the variable, fmi2Reset or fmi2FreeInstance. */
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                         fmi2String value[]) {
  Fmi2Instance* instance = c;
  if (!instance) return fmi2Error;
  if (!check_access(instance, "fmi2GetString", GETTABLE, FMI2_STRING, vr, nvr, value)) {
    return fmi2Error;
  }
  for (size_t i = 0; i < nvr; ++i) value[i] = instance->values[vr[i]].string;
  return fmi2OK;
}

/* The setters check every value before they set any. */

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                       const fmi2Real value[]) {
  static const char function[] = "fmi2SetReal";
  Fmi2Instance* instance = c;
  if (!instance) return fmi2Error;
  if (!check_access(instance, function, SETTABLE, FMI2_REAL, vr, nvr, value)) return fmi2Error;
  for (size_t i = 0; i < nvr; ++i) {
    const Fmi2Variable* variable = &fmi2_model.variables[vr[i]];
    if (!settable(instance, function, variable) ||
        !within_bounds(instance, function, variable, value[i])) {
      return fmi2Error;
    }
  }
  for (size_t i = 0; i < nvr; ++i) instance->values[vr[i]].real = value[i];
  recompute(instance);
  return fmi2OK;
}

fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Integer value[]) {
  static const char function[] = "fmi2SetInteger";
  Fmi2Instance* instance = c;
  if (!instance) return fmi2Error;
  if (!check_access(instance, function, SETTABLE, FMI2_INTEGER, vr, nvr, value)) {
    return fmi2Error;
  }
  for (size_t i = 0; i < nvr; ++i) {
    const Fmi2Variable* variable = &fmi2_model.variables[vr[i]];
    if (!settable(instance, function, variable) ||
        !within_bounds(instance, function, variable, value[i])) {
      return fmi2Error;
    }
  }
  for (size_t i = 0; i < nvr; ++i) instance->values[vr[i]].integer = value[i];
  recompute(instance);
  return fmi2OK;
}

fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Boolean value[]) {
  static const char function[] = "fmi2SetBoolean";
  Fmi2Instance* instance = c;
  if (!instance) return fmi2Error;
  if (!check_access(instance, function, SETTABLE, FMI2_BOOLEAN, vr, nvr, value)) {
    return fmi2Error;
  }
  for (size_t i = 0; i < nvr; ++i) {
    if (!settable(instance, function, &fmi2_model.variables[vr[i]])) return fmi2Error;
  }
  for (size_t i = 0; i < nvr; ++i) {
    instance->values[vr[i]].boolean = value[i] != fmi2False ? fmi2True : fmi2False;
  }
  recompute(instance);
  return fmi2OK;
}

/* The FMU keeps a copy of each string. */
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                         const fmi2String value[]) {
  static const char function[] = "fmi2SetString";
  Fmi2Instance* instance = c;
  if (!instance) return fmi2Error;
  if (!check_access(instance, function, SETTABLE, FMI2_STRING, vr, nvr, value)) {
    return fmi2Error;
  }
  for (size_t i = 0; i < nvr; ++i) {
    const Fmi2Variable* variable = &fmi2_model.variables[vr[i]];
    if (!settable(instance, function, variable)) return fmi2Error;
    if (!value[i]) return fail(instance, "%s: %s set to NULL", function, variable->name);
  }
  for (size_t i = 0; i < nvr; ++i) {
    char* copy = copy_string(instance, value[i]);
    if (!copy) return fail(instance, "%s: out of memory", function);
    instance->free(instance->values[vr[i]].string);
    instance->values[vr[i]].string = copy;
  }
  recompute(instance);
  return fmi2OK;
}

/* ---------------------------------------------------------------------------------- */
/* Stepping */

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint,
                      fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentPoint) {
  (void)noSetFMUStatePriorToCurrentPoint; /* no FMU states to keep */
  static const char function[] = "fmi2DoStep";
  Fmi2Instance* instance = c;
  if (!instance) return fmi2Error;
  if (!allowed(instance, function, IN(FMI2_STATE_STEP_COMPLETE))) return fmi2Error;
  const fmi2Real t = currentCommunicationPoint;
  const fmi2Real h = communicationStepSize;
  if (!(h > 0.0 && isfinite(h))) {
    return fail(instance, "%s: communicationStepSize %g must be > 0", function, h);
  }
  /* The standard wants each step to start where the previous one ended. */
  const fmi2Real tolerance = 1e-9 * fmax(fabs(t), h);
  if (!(fabs(t - instance->time) <= tolerance)) {
    return fail(instance, "%s: currentCommunicationPoint %.17g is not the FMU's time %.17g",
                function, t, instance->time);
  }
  if (instance->stop_time_defined && t + h > instance->stop_time + tolerance) {
    return fail(instance, "%s: the step [%g, %g] ends after the stop time %g", function, t, t + h,
                instance->stop_time);
  }
  fmi2Status status = fmi2_model.do_step(instance, t, h);
  if (status == fmi2OK || status == fmi2Warning) {
    instance->time = t + h;
  } else {
    instance->state = FMI2_STATE_ERROR;
  }
  return status;
}

long fmi2_step_index(const Fmi2Instance* instance, fmi2Real t, fmi2Real h) {
  return lround((t - instance->start_time) / h);
}

fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real* value) {
  Fmi2Instance* instance = c;
  if (!instance) return fmi2Error;
  if (!allowed(instance, "fmi2GetRealStatus",
               IN(FMI2_STATE_STEP_COMPLETE) | IN(FMI2_STATE_TERMINATED) | IN(FMI2_STATE_ERROR))) {
    return fmi2Error;
  }
  if (s != fmi2LastSuccessfulTime) {
    return fail(instance, "fmi2GetRealStatus: only fmi2LastSuccessfulTime is a Real status");
  }
  if (!value) return fail(instance, "fmi2GetRealStatus: value is NULL");
  *value = instance->time;
  return fmi2OK;
}

fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean* value) {
  Fmi2Instance* instance = c;
  if (!instance) return fmi2Error;
  if (!allowed(instance, "fmi2GetBooleanStatus",
               IN(FMI2_STATE_STEP_COMPLETE) | IN(FMI2_STATE_TERMINATED) | IN(FMI2_STATE_ERROR))) {
    return fmi2Error;
  }
  if (s != fmi2Terminated) {
    return fail(instance, "fmi2GetBooleanStatus: only fmi2Terminated is a Boolean status");
  }
  if (!value) return fail(instance, "fmi2GetBooleanStatus: value is NULL");
  *value = fmi2False; /* the models never ask to end the simulation */
  return fmi2OK;
}

/* ---------------------------------------------------------------------------------- */
/* Not supported, as the modelDescription.xml files say (capability flags false) */

static fmi2Status unsupported(fmi2Component c, const char* function, const char* why) {
  Fmi2Instance* instance = c;
  if (!instance) return fmi2Error;
  return fail(instance, "%s: not supported by %s (%s)", function, fmi2_model.identifier, why);
}

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate* state) {
  (void)state;
  return unsupported(c, "fmi2GetFMUstate", "canGetAndSetFMUstate is false");
}

fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate state) {
  (void)state;
  return unsupported(c, "fmi2SetFMUstate", "canGetAndSetFMUstate is false");
}

fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate* state) {
  (void)state;
  return unsupported(c, "fmi2FreeFMUstate", "canGetAndSetFMUstate is false");
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate state, size_t* size) {
  (void)state;
  (void)size;
  return unsupported(c, "fmi2SerializedFMUstateSize", "canSerializeFMUstate is false");
}

fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate state, fmi2Byte serializedState[],
                                 size_t size) {
  (void)state;
  (void)serializedState;
  (void)size;
  return unsupported(c, "fmi2SerializeFMUstate", "canSerializeFMUstate is false");
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte serializedState[], size_t size,
                                   fmi2FMUstate* state) {
  (void)serializedState;
  (void)size;
  (void)state;
  return unsupported(c, "fmi2DeSerializeFMUstate", "canSerializeFMUstate is false");
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference unknowns[],
                                        size_t nUnknown, const fmi2ValueReference knowns[],
                                        size_t nKnown, const fmi2Real dvKnown[],
                                        fmi2Real dvUnknown[]) {
  (void)unknowns;
  (void)nUnknown;
  (void)knowns;
  (void)nKnown;
  (void)dvKnown;
  (void)dvUnknown;
  return unsupported(c, "fmi2GetDirectionalDerivative", "providesDirectionalDerivative is false");
}

fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                       const fmi2Integer order[], const fmi2Real value[]) {
  (void)vr;
  (void)nvr;
  (void)order;
  (void)value;
  return unsupported(c, "fmi2SetRealInputDerivatives", "canInterpolateInputs is false");
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                        const fmi2Integer order[], fmi2Real value[]) {
  (void)vr;
  (void)nvr;
  (void)order;
  (void)value;
  return unsupported(c, "fmi2GetRealOutputDerivatives", "maxOutputDerivativeOrder is 0");
}

fmi2Status fmi2CancelStep(fmi2Component c) {
  return unsupported(c, "fmi2CancelStep", "canRunAsynchronuously is false");
}

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status* value) {
  (void)s;
  (void)value;
  return unsupported(c, "fmi2GetStatus", "fmi2DoStep never returns fmi2Pending");
}

fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer* value) {
  (void)s;
  (void)value;
  return unsupported(c, "fmi2GetIntegerStatus", "the standard defines no Integer status");
}

fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String* value) {
  (void)s;
  (void)value;
  return unsupported(c, "fmi2GetStringStatus", "fmi2DoStep never returns fmi2Pending");
}
