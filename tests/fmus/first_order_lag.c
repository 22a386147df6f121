/* FirstOrderLag (FMI 2.0): T·dy/dt = u − y, solved exactly for the input held over each step:
 * y(t + h) = u + (y(t) − u)·exp(−h/T), y(0) = y0. The output does not depend directly on the
 * input (no feedthrough). */
#include <math.h>

#include "fmi2_frame.h"

/* Value references, as in FirstOrderLag.xml. */
enum { VR_U, VR_Y, VR_T, VR_Y0 };

static const Fmi2Variable variables[] = {
    [VR_U] = {"u", FMI2_REAL, FMI2_INPUT, FMI2_CONTINUOUS, 0.0, NULL, FMI2_UNBOUNDED},
    [VR_Y] = {"y", FMI2_REAL, FMI2_OUTPUT, FMI2_CONTINUOUS, 0.0, NULL, FMI2_UNBOUNDED},
    [VR_T] = {"T", FMI2_REAL, FMI2_PARAMETER, FMI2_FIXED, 1.0, NULL, 0.001, 100.0},
    [VR_Y0] = {"y0", FMI2_REAL, FMI2_PARAMETER, FMI2_FIXED, 0.0, NULL, FMI2_UNBOUNDED},
};

static void initialize(Fmi2Instance* instance) {
  instance->values[VR_Y].real = instance->values[VR_Y0].real;
}

static fmi2Status do_step(Fmi2Instance* instance, fmi2Real t, fmi2Real h) {
  (void)t;
  Fmi2Value* v = instance->values;
  v[VR_Y].real = v[VR_U].real + (v[VR_Y].real - v[VR_U].real) * exp(-h / v[VR_T].real);
  return fmi2OK;
}

const Fmi2Model fmi2_model = {
    .identifier = "FirstOrderLag",
    .guid = "{3f1c9a62-5b7e-4d28-9a41-0c6e2b8d7f01}",
    .variables = variables,
    .variable_count = sizeof variables / sizeof variables[0],
    .initialize = initialize,
    .update = NULL,
    .do_step = do_step,
};
