/* StringInput (FMI 2.0): a String input, label, and its length as an Integer output (direct
 * feedthrough). A valid FMU the importer must refuse: it has no String signals. */
#include <string.h>

#include "fmi2_frame.h"

/* Value references, as in StringInput.xml. */
enum { VR_LABEL, VR_LENGTH };

static const Fmi2Variable variables[] = {
    [VR_LABEL] = {"label", FMI2_STRING, FMI2_INPUT, FMI2_DISCRETE, 0.0, "", FMI2_UNBOUNDED},
    [VR_LENGTH] = {"length", FMI2_INTEGER, FMI2_OUTPUT, FMI2_DISCRETE, 0.0, NULL, FMI2_UNBOUNDED},
};

static void update(Fmi2Instance* instance) {
  instance->values[VR_LENGTH].integer = (fmi2Integer)strlen(instance->values[VR_LABEL].string);
}

static fmi2Status do_step(Fmi2Instance* instance, fmi2Real t, fmi2Real h) {
  (void)instance;
  (void)t;
  (void)h;
  return fmi2OK;
}

const Fmi2Model fmi2_model = {
    .identifier = "StringInput",
    .guid = "{3f1c9a62-5b7e-4d28-9a41-0c6e2b8d7f05}",
    .variables = variables,
    .variable_count = sizeof variables / sizeof variables[0],
    .initialize = update,
    .update = update,
    .do_step = do_step,
};
