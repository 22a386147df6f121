/* CrashAt (FMI 2.0): outputs the time t; its doStep crashes the process (SIGSEGV, a store
 * through a null pointer) at step crash_step, the step that starts at start time +
 * crash_step·h. The importer's crash handling is what it tests. */
#include "fmi2_frame.h"

/* Value references, as in CrashAt.xml. */
enum { VR_CRASH_STEP, VR_T, VR_U };

static const Fmi2Variable variables[] = {
    [VR_CRASH_STEP] = {"crash_step", FMI2_INTEGER, FMI2_PARAMETER, FMI2_FIXED, 5.0, NULL, 0.0,
                       INFINITY},
    [VR_T] = {"t", FMI2_REAL, FMI2_OUTPUT, FMI2_CONTINUOUS, 0.0, NULL, FMI2_UNBOUNDED},
    /* Read and ignored: it lets a test put the FMU in a chain, in step with the others. */
    [VR_U] = {"u", FMI2_REAL, FMI2_INPUT, FMI2_CONTINUOUS, 0.0, NULL, FMI2_UNBOUNDED},
};

static void initialize(Fmi2Instance* instance) {
  instance->values[VR_T].real = instance->start_time;
}

static fmi2Status do_step(Fmi2Instance* instance, fmi2Real t, fmi2Real h) {
  if (fmi2_step_index(instance, t, h) == instance->values[VR_CRASH_STEP].integer) {
    /* Volatile twice: the compiler can neither drop the store nor turn it into a trap. */
    volatile int* volatile null = NULL;
    *null = 1;
  }
  instance->values[VR_T].real = t + h;
  return fmi2OK;
}

const Fmi2Model fmi2_model = {
    .identifier = "CrashAt",
    .guid = "{3f1c9a62-5b7e-4d28-9a41-0c6e2b8d7f04}",
    .variables = variables,
    .variable_count = sizeof variables / sizeof variables[0],
    .initialize = initialize,
    .update = NULL,
    .do_step = do_step,
};
