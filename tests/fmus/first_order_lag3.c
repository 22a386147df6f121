/* FirstOrderLag3 (FMI 3.0 co-simulation): the model of FirstOrderLag, T·dy/dt = u − y solved
 * exactly for the input held over each step, y(0) = y0; with the other types: steps (Int32,
 * the number of doSteps done), settled (Boolean, |u − y| < 1e-3, direct feedthrough from u)
 * and unused_count (an Int32 parameter the model only stores).
 *
 * It defines the functions of fmi_api.h: the instance's life cycle, fmi3DoStep and the getters
 * and setters of every numeric type and Boolean (those of a type without variables accept
 * only empty calls). Event mode, intermediate update and FMU states are not supported (the
 * model description's capability flags are false). Errors are logged through logMessage and
 * put the instance in an error state where only the getters, fmi3Reset and fmi3FreeInstance
 * are allowed.
 */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi_api.h"

#define FMI3_EXPORT __attribute__((visibility("default")))

#define INSTANTIATION_TOKEN "{3f1c9a62-5b7e-4d28-9a41-0c6e2b8d7f06}"

/* ---------------------------------------------------------------------------------- */
/* The model */

typedef enum {
  TYPE_FLOAT32,
  TYPE_FLOAT64,
  TYPE_INT8,
  TYPE_UINT8,
  TYPE_INT16,
  TYPE_UINT16,
  TYPE_INT32,
  TYPE_UINT32,
  TYPE_INT64,
  TYPE_UINT64,
  TYPE_BOOLEAN
} VariableType;

static const char* const type_names[] = {"Float32", "Float64", "Int8",   "UInt8",
                                         "Int16",   "UInt16",  "Int32",  "UInt32",
                                         "Int64",   "UInt64",  "Boolean"};

typedef enum { INDEPENDENT, PARAMETER, INPUT, OUTPUT } Causality;
typedef enum { FIXED, TUNABLE, DISCRETE, CONTINUOUS } Variability;

/* One variable as FirstOrderLag3.xml declares it; outputs are calculated (start unused). */
typedef struct {
  const char* name;
  VariableType type;
  Causality causality;
  Variability variability;
  double start;
  double min, max; /* checked by the setters */
} Variable;

#define UNBOUNDED -INFINITY, INFINITY

/* Value references, as in FirstOrderLag3.xml. */
enum { VR_TIME, VR_U, VR_Y, VR_T, VR_Y0, VR_STEPS, VR_SETTLED, VR_UNUSED_COUNT, VARIABLE_COUNT };

static const Variable variables[VARIABLE_COUNT] = {
    [VR_TIME] = {"time", TYPE_FLOAT64, INDEPENDENT, CONTINUOUS, 0.0, UNBOUNDED},
    [VR_U] = {"u", TYPE_FLOAT64, INPUT, CONTINUOUS, 0.0, UNBOUNDED},
    [VR_Y] = {"y", TYPE_FLOAT64, OUTPUT, CONTINUOUS, 0.0, UNBOUNDED},
    [VR_T] = {"T", TYPE_FLOAT64, PARAMETER, FIXED, 1.0, 0.001, 100.0},
    [VR_Y0] = {"y0", TYPE_FLOAT64, PARAMETER, FIXED, 0.0, UNBOUNDED},
    [VR_STEPS] = {"steps", TYPE_INT32, OUTPUT, DISCRETE, 0.0, UNBOUNDED},
    [VR_SETTLED] = {"settled", TYPE_BOOLEAN, OUTPUT, DISCRETE, 0.0, UNBOUNDED},
    [VR_UNUSED_COUNT] = {"unused_count", TYPE_INT32, PARAMETER, FIXED, 3.0, 0.0, 10.0},
};

typedef union {
  fmi3Float64 float64;
  fmi3Int32 int32;
  fmi3Boolean boolean;
} Value;

typedef enum {
  STATE_INSTANTIATED,
  STATE_INITIALIZATION_MODE,
  STATE_STEP_MODE,
  STATE_TERMINATED,
  STATE_ERROR
} State;

typedef struct {
  char* name;
  fmi3InstanceEnvironment environment;
  fmi3LogMessageCallback log_message; /* may be NULL: then nothing is logged */
  bool logging_on;                    /* stored only: the FMU has no debug messages */
  State state;
  fmi3Float64 start_time;
  bool stop_time_defined;
  fmi3Float64 stop_time;
  Value values[VARIABLE_COUNT]; /* values[VR_TIME] is the current communication point */
} Instance;

static void apply_start_values(Instance* instance) {
  for (size_t i = 0; i < VARIABLE_COUNT; ++i) {
    switch (variables[i].type) {
      case TYPE_FLOAT64:
        instance->values[i].float64 = variables[i].start;
        break;
      case TYPE_INT32:
        instance->values[i].int32 = (fmi3Int32)variables[i].start;
        break;
      case TYPE_BOOLEAN:
        instance->values[i].boolean = variables[i].start != 0.0;
        break;
      default:
        break; /* no variables of the other types */
    }
  }
  instance->start_time = 0.0;
  instance->stop_time_defined = false;
  instance->stop_time = 0.0;
}

/* The direct feedthrough output. */
static void update(Instance* instance) {
  Value* v = instance->values;
  v[VR_SETTLED].boolean = fabs(v[VR_U].float64 - v[VR_Y].float64) < 1e-3;
}

/* The calculated variables' initial values. */
static void initialize(Instance* instance) {
  Value* v = instance->values;
  v[VR_TIME].float64 = instance->start_time;
  v[VR_Y].float64 = v[VR_Y0].float64;
  v[VR_STEPS].int32 = 0;
  update(instance);
}

static void step(Instance* instance, fmi3Float64 h) {
  Value* v = instance->values;
  v[VR_Y].float64 =
      v[VR_U].float64 + (v[VR_Y].float64 - v[VR_U].float64) * exp(-h / v[VR_T].float64);
  v[VR_STEPS].int32 += 1;
  update(instance);
}

/* ---------------------------------------------------------------------------------- */
/* Logging and states */

static void log_to(fmi3LogMessageCallback log_message, fmi3InstanceEnvironment environment,
                   fmi3Status status, const char* format, va_list arguments) {
  if (!log_message) return;
  char text[512];
  vsnprintf(text, sizeof text, format, arguments);
  log_message(environment, status, "logStatusError", text);
}

/* Logs an error of the instance and puts it in the error state. */
static fmi3Status fail(Instance* instance, const char* format, ...)
    __attribute__((format(printf, 2, 3)));
static fmi3Status fail(Instance* instance, const char* format, ...) {
  va_list arguments;
  va_start(arguments, format);
  log_to(instance->log_message, instance->environment, fmi3Error, format, arguments);
  va_end(arguments);
  instance->state = STATE_ERROR;
  return fmi3Error;
}

#define IN(state) (1u << (state))
#define GETTABLE \
  (IN(STATE_INITIALIZATION_MODE) | IN(STATE_STEP_MODE) | IN(STATE_TERMINATED) | IN(STATE_ERROR))
#define SETTABLE (IN(STATE_INSTANTIATED) | IN(STATE_INITIALIZATION_MODE) | IN(STATE_STEP_MODE))

/* The states' names in the standard's state machine. */
static const char* state_name(State state) {
  switch (state) {
    case STATE_INSTANTIATED:
      return "Instantiated";
    case STATE_INITIALIZATION_MODE:
      return "Initialization Mode";
    case STATE_STEP_MODE:
      return "Step Mode";
    case STATE_TERMINATED:
      return "Terminated";
    case STATE_ERROR:
      return "error";
  }
  return "unknown";
}

/* Whether function may be called in the instance's state; logs why not. */
static bool allowed(Instance* instance, const char* function, unsigned states) {
  if (states & IN(instance->state)) return true;
  fail(instance, "%s: not allowed in state %s%s", function, state_name(instance->state),
       instance->state == STATE_ERROR
           ? " (after an fmi3Error only the getters, fmi3Reset and fmi3FreeInstance are)"
           : "");
  return false;
}

/* Checks a getter's or setter's call: the state, the arrays (one value per value reference:
 * all variables are scalars) and each value reference's type. */
static bool check_access(Instance* instance, const char* function, unsigned states,
                         VariableType type, const fmi3ValueReference vr[], size_t nvr,
                         const void* values, size_t nValues) {
  if (!allowed(instance, function, states)) return false;
  if (nValues != nvr) {
    fail(instance, "%s: %zu values for %zu value references (the variables are scalars)", function,
         nValues, nvr);
    return false;
  }
  if (nvr > 0 && (!vr || !values)) {
    fail(instance, "%s: NULL array for %zu value references", function, nvr);
    return false;
  }
  for (size_t i = 0; i < nvr; ++i) {
    if (vr[i] >= VARIABLE_COUNT) {
      fail(instance, "%s: FirstOrderLag3 has no variable with value reference %u", function, vr[i]);
      return false;
    }
    const Variable* variable = &variables[vr[i]];
    if (variable->type != type) {
      fail(instance, "%s: value reference %u (%s) is a %s, not a %s", function, vr[i],
           variable->name, type_names[variable->type], type_names[type]);
      return false;
    }
  }
  return true;
}

/* Whether a variable may be set in the instance's state to value; logs why not. */
static bool settable(Instance* instance, const char* function, fmi3ValueReference vr,
                     double value) {
  const Variable* variable = &variables[vr];
  if (variable->causality == OUTPUT || variable->causality == INDEPENDENT) {
    fail(instance, "%s: %s is %s, it cannot be set", function, variable->name,
         variable->causality == OUTPUT ? "an output" : "the independent variable");
    return false;
  }
  if (variable->causality == PARAMETER && variable->variability != TUNABLE &&
      instance->state == STATE_STEP_MODE) {
    fail(instance,
         "%s: %s is a fixed parameter, it can only be set before "
         "fmi3ExitInitializationMode",
         function, variable->name);
    return false;
  }
  if (!(value >= variable->min && value <= variable->max)) {
    fail(instance, "%s: %s = %g is outside its range [%g, %g]", function, variable->name, value,
         variable->min, variable->max);
    return false;
  }
  return true;
}

/* After a set: the initial values or the direct feedthrough output. */
static void recompute(Instance* instance) {
  if (instance->state == STATE_INITIALIZATION_MODE) {
    initialize(instance);
  } else if (instance->state == STATE_STEP_MODE) {
    update(instance);
  }
}

/* ---------------------------------------------------------------------------------- */
/* The life cycle */

FMI3_EXPORT fmi3GetVersion_t fmi3GetVersion;
FMI3_EXPORT fmi3SetDebugLogging_t fmi3SetDebugLogging;
FMI3_EXPORT fmi3InstantiateCoSimulation_t fmi3InstantiateCoSimulation;
FMI3_EXPORT fmi3FreeInstance_t fmi3FreeInstance;
FMI3_EXPORT fmi3EnterInitializationMode_t fmi3EnterInitializationMode;
FMI3_EXPORT fmi3ExitInitializationMode_t fmi3ExitInitializationMode;
FMI3_EXPORT fmi3Terminate_t fmi3Terminate;
FMI3_EXPORT fmi3Reset_t fmi3Reset;
FMI3_EXPORT fmi3DoStep_t fmi3DoStep;

const char* fmi3GetVersion(void) { return "3.0"; }

fmi3Status fmi3SetDebugLogging(fmi3Instance instance, fmi3Boolean loggingOn, size_t nCategories,
                               const fmi3String categories[]) {
  Instance* self = instance;
  if (!self) return fmi3Error;
  /* The one category FirstOrderLag3.xml declares. */
  for (size_t i = 0; i < nCategories; ++i) {
    const char* category = categories ? categories[i] : NULL;
    if (!category || strcmp(category, "logStatusError") != 0) {
      return fail(self, "fmi3SetDebugLogging: unknown log category \"%s\"",
                  category ? category : "(null)");
    }
  }
  self->logging_on = loggingOn;
  return fmi3OK;
}

/* Logs an fmi3InstantiateCoSimulation error, before there is an instance. */
static void instantiate_error(fmi3LogMessageCallback log_message,
                              fmi3InstanceEnvironment environment, const char* format, ...)
    __attribute__((format(printf, 3, 4)));
static void instantiate_error(fmi3LogMessageCallback log_message,
                              fmi3InstanceEnvironment environment, const char* format, ...) {
  va_list arguments;
  va_start(arguments, format);
  log_to(log_message, environment, fmi3Error, format, arguments);
  va_end(arguments);
}

fmi3Instance fmi3InstantiateCoSimulation(
    fmi3String instanceName, fmi3String instantiationToken, fmi3String resourcePath,
    fmi3Boolean visible, fmi3Boolean loggingOn, fmi3Boolean eventModeUsed,
    fmi3Boolean earlyReturnAllowed, const fmi3ValueReference requiredIntermediateVariables[],
    size_t nRequiredIntermediateVariables, fmi3InstanceEnvironment instanceEnvironment,
    fmi3LogMessageCallback logMessage, fmi3IntermediateUpdateCallback intermediateUpdate) {
  (void)resourcePath; /* no resources */
  (void)visible;
  (void)earlyReturnAllowed; /* allowed or not, the FMU never returns early */
  (void)requiredIntermediateVariables;
  (void)intermediateUpdate;
  static const char function[] = "fmi3InstantiateCoSimulation";
  if (!instanceName || !*instanceName) {
    instantiate_error(logMessage, instanceEnvironment, "%s: the instance name is empty", function);
    return NULL;
  }
  if (!instantiationToken || strcmp(instantiationToken, INSTANTIATION_TOKEN) != 0) {
    instantiate_error(logMessage, instanceEnvironment,
                      "%s: instantiation token %s does not match FirstOrderLag3's %s (another "
                      "modelDescription.xml?)",
                      function, instantiationToken ? instantiationToken : "(null)",
                      INSTANTIATION_TOKEN);
    return NULL;
  }
  if (eventModeUsed) {
    instantiate_error(logMessage, instanceEnvironment,
                      "%s: FirstOrderLag3 has no event mode (hasEventMode is false)", function);
    return NULL;
  }
  if (nRequiredIntermediateVariables > 0) {
    instantiate_error(logMessage, instanceEnvironment,
                      "%s: FirstOrderLag3 provides no intermediate update "
                      "(providesIntermediateUpdate is false)",
                      function);
    return NULL;
  }
  Instance* self = calloc(1, sizeof *self);
  size_t name_size = strlen(instanceName) + 1;
  char* name = malloc(name_size);
  if (!self || !name) {
    free(self);
    free(name);
    instantiate_error(logMessage, instanceEnvironment, "%s: out of memory", function);
    return NULL;
  }
  memcpy(name, instanceName, name_size);
  self->name = name;
  self->environment = instanceEnvironment;
  self->log_message = logMessage;
  self->logging_on = loggingOn;
  self->state = STATE_INSTANTIATED;
  apply_start_values(self);
  return self;
}

void fmi3FreeInstance(fmi3Instance instance) {
  Instance* self = instance;
  if (!self) return;
  free(self->name);
  free(self);
}

fmi3Status fmi3EnterInitializationMode(fmi3Instance instance, fmi3Boolean toleranceDefined,
                                       fmi3Float64 tolerance, fmi3Float64 startTime,
                                       fmi3Boolean stopTimeDefined, fmi3Float64 stopTime) {
  (void)toleranceDefined; /* the model is solved exactly */
  (void)tolerance;
  static const char function[] = "fmi3EnterInitializationMode";
  Instance* self = instance;
  if (!self) return fmi3Error;
  if (!allowed(self, function, IN(STATE_INSTANTIATED))) return fmi3Error;
  if (!isfinite(startTime)) {
    return fail(self, "%s: startTime %g is not finite", function, startTime);
  }
  if (stopTimeDefined && !(stopTime >= startTime)) {
    return fail(self, "%s: stopTime %g is before startTime %g", function, stopTime, startTime);
  }
  self->start_time = startTime;
  self->stop_time_defined = stopTimeDefined;
  self->stop_time = stopTime;
  self->state = STATE_INITIALIZATION_MODE;
  initialize(self);
  return fmi3OK;
}

fmi3Status fmi3ExitInitializationMode(fmi3Instance instance) {
  Instance* self = instance;
  if (!self) return fmi3Error;
  if (!allowed(self, "fmi3ExitInitializationMode", IN(STATE_INITIALIZATION_MODE))) return fmi3Error;
  initialize(self);
  self->state = STATE_STEP_MODE;
  return fmi3OK;
}

fmi3Status fmi3Terminate(fmi3Instance instance) {
  Instance* self = instance;
  if (!self) return fmi3Error;
  if (!allowed(self, "fmi3Terminate", IN(STATE_STEP_MODE))) return fmi3Error;
  self->state = STATE_TERMINATED;
  return fmi3OK;
}

fmi3Status fmi3Reset(fmi3Instance instance) {
  Instance* self = instance;
  if (!self) return fmi3Error;
  apply_start_values(self);
  self->state = STATE_INSTANTIATED;
  return fmi3OK;
}

fmi3Status fmi3DoStep(fmi3Instance instance, fmi3Float64 currentCommunicationPoint,
                      fmi3Float64 communicationStepSize,
                      fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                      fmi3Boolean* eventHandlingNeeded, fmi3Boolean* terminateSimulation,
                      fmi3Boolean* earlyReturn, fmi3Float64* lastSuccessfulTime) {
  (void)noSetFMUStatePriorToCurrentPoint; /* no FMU states to keep */
  static const char function[] = "fmi3DoStep";
  Instance* self = instance;
  if (!self) return fmi3Error;
  if (!allowed(self, function, IN(STATE_STEP_MODE))) return fmi3Error;
  const fmi3Float64 t = currentCommunicationPoint;
  const fmi3Float64 h = communicationStepSize;
  if (!(h > 0.0 && isfinite(h))) {
    return fail(self, "%s: communicationStepSize %g must be > 0", function, h);
  }
  /* The standard wants each step to start where the previous one ended. */
  const fmi3Float64 time = self->values[VR_TIME].float64;
  const fmi3Float64 tolerance = 1e-9 * fmax(fabs(t), h);
  if (!(fabs(t - time) <= tolerance)) {
    return fail(self, "%s: currentCommunicationPoint %.17g is not the FMU's time %.17g", function,
                t, time);
  }
  if (self->stop_time_defined && t + h > self->stop_time + tolerance) {
    return fail(self, "%s: the step [%g, %g] ends after the stop time %g", function, t, t + h,
                self->stop_time);
  }
  step(self, h);
  self->values[VR_TIME].float64 = t + h;
  if (eventHandlingNeeded) *eventHandlingNeeded = fmi3False;
  if (terminateSimulation) *terminateSimulation = fmi3False;
  if (earlyReturn) *earlyReturn = fmi3False;
  if (lastSuccessfulTime) *lastSuccessfulTime = t + h;
  return fmi3OK;
}

/* ---------------------------------------------------------------------------------- */
/* Getters and setters */

/* Of a type with variables: the setters check every value before they set any. */
#define ACCESSORS(Type, TYPE, field)                                                             \
  FMI3_EXPORT fmi3Get##Type##_t fmi3Get##Type;                                                   \
  FMI3_EXPORT fmi3Set##Type##_t fmi3Set##Type;                                                   \
  fmi3Status fmi3Get##Type(fmi3Instance instance, const fmi3ValueReference valueReferences[],    \
                           size_t nValueReferences, fmi3##Type values[], size_t nValues) {       \
    Instance* self = instance;                                                                   \
    if (!self) return fmi3Error;                                                                 \
    if (!check_access(self, "fmi3Get" #Type, GETTABLE, TYPE, valueReferences, nValueReferences,  \
                      values, nValues)) {                                                        \
      return fmi3Error;                                                                          \
    }                                                                                            \
    for (size_t i = 0; i < nValueReferences; ++i) {                                              \
      values[i] = self->values[valueReferences[i]].field;                                        \
    }                                                                                            \
    return fmi3OK;                                                                               \
  }                                                                                              \
  fmi3Status fmi3Set##Type(fmi3Instance instance, const fmi3ValueReference valueReferences[],    \
                           size_t nValueReferences, const fmi3##Type values[], size_t nValues) { \
    Instance* self = instance;                                                                   \
    if (!self) return fmi3Error;                                                                 \
    if (!check_access(self, "fmi3Set" #Type, SETTABLE, TYPE, valueReferences, nValueReferences,  \
                      values, nValues)) {                                                        \
      return fmi3Error;                                                                          \
    }                                                                                            \
    for (size_t i = 0; i < nValueReferences; ++i) {                                              \
      if (!settable(self, "fmi3Set" #Type, valueReferences[i], (double)values[i])) {             \
        return fmi3Error;                                                                        \
      }                                                                                          \
    }                                                                                            \
    for (size_t i = 0; i < nValueReferences; ++i) {                                              \
      self->values[valueReferences[i]].field = values[i];                                        \
    }                                                                                            \
    recompute(self);                                                                             \
    return fmi3OK;                                                                               \
  }

/* Of a type without variables: only calls with no value references succeed. */
#define EMPTY_ACCESSORS(Type, TYPE)                                                               \
  FMI3_EXPORT fmi3Get##Type##_t fmi3Get##Type;                                                    \
  FMI3_EXPORT fmi3Set##Type##_t fmi3Set##Type;                                                    \
  fmi3Status fmi3Get##Type(fmi3Instance instance, const fmi3ValueReference valueReferences[],     \
                           size_t nValueReferences, fmi3##Type values[], size_t nValues) {        \
    Instance* self = instance;                                                                    \
    if (!self) return fmi3Error;                                                                  \
    return check_access(self, "fmi3Get" #Type, GETTABLE, TYPE, valueReferences, nValueReferences, \
                        values, nValues)                                                          \
               ? fmi3OK                                                                           \
               : fmi3Error;                                                                       \
  }                                                                                               \
  fmi3Status fmi3Set##Type(fmi3Instance instance, const fmi3ValueReference valueReferences[],     \
                           size_t nValueReferences, const fmi3##Type values[], size_t nValues) {  \
    Instance* self = instance;                                                                    \
    if (!self) return fmi3Error;                                                                  \
    return check_access(self, "fmi3Set" #Type, SETTABLE, TYPE, valueReferences, nValueReferences, \
                        values, nValues)                                                          \
               ? fmi3OK                                                                           \
               : fmi3Error;                                                                       \
  }

ACCESSORS(Float64, TYPE_FLOAT64, float64)
ACCESSORS(Int32, TYPE_INT32, int32)
ACCESSORS(Boolean, TYPE_BOOLEAN, boolean)
EMPTY_ACCESSORS(Float32, TYPE_FLOAT32)
EMPTY_ACCESSORS(Int8, TYPE_INT8)
EMPTY_ACCESSORS(UInt8, TYPE_UINT8)
EMPTY_ACCESSORS(Int16, TYPE_INT16)
EMPTY_ACCESSORS(UInt16, TYPE_UINT16)
EMPTY_ACCESSORS(UInt32, TYPE_UINT32)
EMPTY_ACCESSORS(Int64, TYPE_INT64)
EMPTY_ACCESSORS(UInt64, TYPE_UINT64)
