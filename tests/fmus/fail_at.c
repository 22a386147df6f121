/* FailAt (FMI 2.0): outputs the time t; its doStep fails (fmi2Error, with a log message) at
 * step fail_step, the step that starts at start time + fail_step·h. */
#include "fmi2_frame.h"

/* Value references, as in FailAt.xml. */
enum { VR_FAIL_STEP, VR_T, VR_U };

static const Fmi2Variable variables[] = {
    [VR_FAIL_STEP] = {"fail_step", FMI2_INTEGER, FMI2_PARAMETER, FMI2_FIXED, 5.0, NULL, 0.0,
                      INFINITY},
    [VR_T] = {"t", FMI2_REAL, FMI2_OUTPUT, FMI2_CONTINUOUS, 0.0, NULL, FMI2_UNBOUNDED},
    /* Read and ignored: it lets a test put the FMU in a chain, in step with the others. */
    [VR_U] = {"u", FMI2_REAL, FMI2_INPUT, FMI2_CONTINUOUS, 0.0, NULL, FMI2_UNBOUNDED},
};

static void initialize(Fmi2Instance* instance) {
  instance->values[VR_T].real = instance->start_time;
}

static fmi2Status do_step(Fmi2Instance* instance, fmi2Real t, fmi2Real h) {
  const long step = fmi2_step_index(instance, t, h);
  if (step == instance->values[VR_FAIL_STEP].integer) {
    fmi2_log(instance, fmi2Error, "logStatusError", "FailAt: failing on purpose at step %ld", step);
    return fmi2Error;
  }
  instance->values[VR_T].real = t + h;
  return fmi2OK;
}

const Fmi2Model fmi2_model = {
    .identifier = "FailAt",
    .guid = "{3f1c9a62-5b7e-4d28-9a41-0c6e2b8d7f03}",
    .variables = variables,
    .variable_count = sizeof variables / sizeof variables[0],
    .initialize = initialize,
    .update = NULL,
    .do_step = do_step,
};
