/* Gain (FMI 2.0): y = enable ? k·u : 0, with direct feedthrough (recomputed on every set, so
 * that y reflects the inputs just set), and calls, the number of doSteps done. */
#include "fmi2_frame.h"

/* Value references, as in Gain.xml. */
enum { VR_U, VR_K, VR_ENABLE, VR_Y, VR_CALLS };

static const Fmi2Variable variables[] = {
    [VR_U] = {"u", FMI2_REAL, FMI2_INPUT, FMI2_CONTINUOUS, 0.0, NULL, FMI2_UNBOUNDED},
    [VR_K] = {"k", FMI2_REAL, FMI2_PARAMETER, FMI2_TUNABLE, 2.0, NULL, FMI2_UNBOUNDED},
    [VR_ENABLE] = {"enable", FMI2_BOOLEAN, FMI2_INPUT, FMI2_DISCRETE, 1.0, NULL, FMI2_UNBOUNDED},
    [VR_Y] = {"y", FMI2_REAL, FMI2_OUTPUT, FMI2_CONTINUOUS, 0.0, NULL, FMI2_UNBOUNDED},
    [VR_CALLS] = {"calls", FMI2_INTEGER, FMI2_OUTPUT, FMI2_DISCRETE, 0.0, NULL, FMI2_UNBOUNDED},
};

static void update(Fmi2Instance* instance) {
  Fmi2Value* v = instance->values;
  v[VR_Y].real = v[VR_ENABLE].boolean ? v[VR_K].real * v[VR_U].real : 0.0;
}

static void initialize(Fmi2Instance* instance) {
  update(instance);
  instance->values[VR_CALLS].integer = 0;
}

static fmi2Status do_step(Fmi2Instance* instance, fmi2Real t, fmi2Real h) {
  (void)t;
  (void)h;
  instance->values[VR_CALLS].integer += 1;
  return fmi2OK;
}

const Fmi2Model fmi2_model = {
    .identifier = "Gain",
    .guid = "{3f1c9a62-5b7e-4d28-9a41-0c6e2b8d7f02}",
    .variables = variables,
    .variable_count = sizeof variables / sizeof variables[0],
    .initialize = initialize,
    .update = update,
    .do_step = do_step,
};
