/* The FMI 2.0 co-simulation frame the project's FMI 2.0 test FMUs share.
 *
 * fmi2_frame.c defines every FMI 2.0 co-simulation function around a model: instance
 * allocation with the importer's callbacks, the state machine of the standard (which call is
 * allowed in which state), value references, types, causality and bounds of each variable,
 * start values and fmi2Reset, the logger and the functions the test FMUs do not support (they
 * return fmi2Error with a message). A test FMU supplies only its model: the table of its
 * variables (in the order of its modelDescription.xml, value reference = index in the table)
 * and three hooks, as the one definition of `fmi2_model`.
 *
 * Errors are always logged, whatever fmi2SetDebugLogging says: the test FMUs have no debug
 * messages. Any fmi2Error puts the instance in the error state of the standard, where only the
 * getters, fmi2Reset and fmi2FreeInstance are allowed.
 */
#ifndef COSIM_TEST_FMUS_FMI2_FRAME_H
#define COSIM_TEST_FMUS_FMI2_FRAME_H

#include <math.h>
#include <stdbool.h>
#include <stddef.h>

#include "fmi_api.h"

typedef enum { FMI2_REAL, FMI2_INTEGER, FMI2_BOOLEAN, FMI2_STRING } Fmi2VariableType;
typedef enum { FMI2_PARAMETER, FMI2_INPUT, FMI2_OUTPUT, FMI2_LOCAL } Fmi2Causality;
typedef enum { FMI2_FIXED, FMI2_TUNABLE, FMI2_DISCRETE, FMI2_CONTINUOUS } Fmi2Variability;

/* One variable as its modelDescription.xml declares it. Outputs and locals are calculated
 * (initial="calculated"): their start is unused. */
typedef struct {
  const char* name;
  Fmi2VariableType type;
  Fmi2Causality causality;
  Fmi2Variability variability;
  double start;             /* Real, Integer, Boolean (0 or 1) */
  const char* start_string; /* String */
  double min, max;          /* checked by the setters; -INFINITY and INFINITY when undeclared */
} Fmi2Variable;

/* The min and max of a variable without bounds. */
#define FMI2_UNBOUNDED -INFINITY, INFINITY

typedef union {
  fmi2Real real;
  fmi2Integer integer;
  fmi2Boolean boolean;
  char* string; /* allocated with the importer's callbacks, never NULL */
} Fmi2Value;

typedef enum {
  FMI2_STATE_INSTANTIATED,
  FMI2_STATE_INITIALIZATION,
  FMI2_STATE_STEP_COMPLETE,
  FMI2_STATE_TERMINATED,
  FMI2_STATE_ERROR
} Fmi2State;

typedef struct Fmi2Instance Fmi2Instance;

typedef struct {
  const char* identifier; /* the model identifier, first word of the frame's log messages */
  const char* guid;       /* as in modelDescription.xml, checked by fmi2Instantiate */
  const Fmi2Variable* variables;
  size_t variable_count;
  /* Computes the calculated variables' initial values from the parameters and inputs: called
   * on fmi2EnterInitializationMode and after every set in initialization mode. */
  void (*initialize)(Fmi2Instance* instance);
  /* Recomputes the outputs that depend directly on inputs or tunable parameters: called after
   * every set once initialized. NULL when the model has none. */
  void (*update)(Fmi2Instance* instance);
  /* Advances the model from time t over h (t is checked against the instance's time and h is
   * > 0). Returns fmi2OK, or fmi2Error after logging why with fmi2_log. */
  fmi2Status (*do_step)(Fmi2Instance* instance, fmi2Real t, fmi2Real h);
} Fmi2Model;

/* The model of this FMU: each FMI 2.0 test FMU defines it once. */
extern const Fmi2Model fmi2_model;

struct Fmi2Instance {
  char* name;
  fmi2CallbackLogger logger; /* may be NULL: then nothing is logged */
  fmi2CallbackAllocateMemory allocate;
  fmi2CallbackFreeMemory free;
  fmi2ComponentEnvironment environment;
  bool logging_on; /* as set by fmi2Instantiate and fmi2SetDebugLogging; unused otherwise */
  Fmi2State state;
  fmi2Real start_time; /* fmi2SetupExperiment's, 0 by default */
  bool stop_time_defined;
  fmi2Real stop_time;
  fmi2Real time;      /* the current communication point */
  Fmi2Value values[]; /* one per variable of fmi2_model, by value reference */
};

/* Logs through the importer's logger (printf-style format, formatted here). */
void fmi2_log(Fmi2Instance* instance, fmi2Status status, const char* category, const char* format,
              ...) __attribute__((format(printf, 4, 5)));

/* The index of the step that starts at t: round((t - start time) / h). */
long fmi2_step_index(const Fmi2Instance* instance, fmi2Real t, fmi2Real h);

#endif /* COSIM_TEST_FMUS_FMI2_FRAME_H */
