/* The FMI C interface this project uses, declared here from the FMI 2.0.4 and FMI 3.0
 * specifications' text (co-simulation only): the scalar types, the status codes, the
 * callbacks and the signature of every function an importer calls or an exporter defines.
 * Each function type is named <function>_t; an FMU exports the function under its plain
 * name (fmi2DoStep, fmi3DoStep, ...) with C linkage.
 *
 * C and C++: the project's exported FMUs and test FMUs include it as well as the importer.
 */
#ifndef COSIM_FMI_API_H
#define COSIM_FMI_API_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------------------------- */
/* FMI 2.0 */

typedef void* fmi2Component;            /* an instance, owned by the FMU */
typedef void* fmi2ComponentEnvironment; /* the importer's pointer, passed back to callbacks */
typedef void* fmi2FMUstate;
typedef unsigned int fmi2ValueReference;
typedef double fmi2Real;
typedef int fmi2Integer;
typedef int fmi2Boolean; /* fmi2True or fmi2False */
typedef char fmi2Char;
typedef const fmi2Char* fmi2String;
typedef char fmi2Byte;

#define fmi2True 1
#define fmi2False 0

typedef enum { fmi2OK, fmi2Warning, fmi2Discard, fmi2Error, fmi2Fatal, fmi2Pending } fmi2Status;
typedef enum { fmi2ModelExchange, fmi2CoSimulation } fmi2Type;
typedef enum {
  fmi2DoStepStatus,
  fmi2PendingStatus,
  fmi2LastSuccessfulTime,
  fmi2Terminated
} fmi2StatusKind;

typedef void (*fmi2CallbackLogger)(fmi2ComponentEnvironment environment, fmi2String instanceName,
                                   fmi2Status status, fmi2String category, fmi2String message, ...);
typedef void* (*fmi2CallbackAllocateMemory)(size_t count, size_t size);
typedef void (*fmi2CallbackFreeMemory)(void* object);
typedef void (*fmi2StepFinished)(fmi2ComponentEnvironment environment, fmi2Status status);

/* The standard declares each member const: set them when the struct is made. */
typedef struct {
  const fmi2CallbackLogger logger;
  const fmi2CallbackAllocateMemory allocateMemory;
  const fmi2CallbackFreeMemory freeMemory;
  const fmi2StepFinished stepFinished;
  const fmi2ComponentEnvironment componentEnvironment;
} fmi2CallbackFunctions;

typedef const char* fmi2GetTypesPlatform_t(void);
typedef const char* fmi2GetVersion_t(void);
typedef fmi2Status fmi2SetDebugLogging_t(fmi2Component c, fmi2Boolean loggingOn, size_t nCategories,
                                         const fmi2String categories[]);
typedef fmi2Component fmi2Instantiate_t(fmi2String instanceName, fmi2Type fmuType,
                                        fmi2String fmuGUID, fmi2String fmuResourceLocation,
                                        const fmi2CallbackFunctions* functions, fmi2Boolean visible,
                                        fmi2Boolean loggingOn);
typedef void fmi2FreeInstance_t(fmi2Component c);
typedef fmi2Status fmi2SetupExperiment_t(fmi2Component c, fmi2Boolean toleranceDefined,
                                         fmi2Real tolerance, fmi2Real startTime,
                                         fmi2Boolean stopTimeDefined, fmi2Real stopTime);
typedef fmi2Status fmi2EnterInitializationMode_t(fmi2Component c);
typedef fmi2Status fmi2ExitInitializationMode_t(fmi2Component c);
typedef fmi2Status fmi2Terminate_t(fmi2Component c);
typedef fmi2Status fmi2Reset_t(fmi2Component c);
typedef fmi2Status fmi2GetReal_t(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                 fmi2Real value[]);
typedef fmi2Status fmi2GetInteger_t(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                    fmi2Integer value[]);
typedef fmi2Status fmi2GetBoolean_t(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                    fmi2Boolean value[]);
typedef fmi2Status fmi2GetString_t(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                   fmi2String value[]);
typedef fmi2Status fmi2SetReal_t(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                 const fmi2Real value[]);
typedef fmi2Status fmi2SetInteger_t(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                    const fmi2Integer value[]);
typedef fmi2Status fmi2SetBoolean_t(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                    const fmi2Boolean value[]);
typedef fmi2Status fmi2SetString_t(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                   const fmi2String value[]);
typedef fmi2Status fmi2GetFMUstate_t(fmi2Component c, fmi2FMUstate* state);
typedef fmi2Status fmi2SetFMUstate_t(fmi2Component c, fmi2FMUstate state);
typedef fmi2Status fmi2FreeFMUstate_t(fmi2Component c, fmi2FMUstate* state);
typedef fmi2Status fmi2SerializedFMUstateSize_t(fmi2Component c, fmi2FMUstate state, size_t* size);
typedef fmi2Status fmi2SerializeFMUstate_t(fmi2Component c, fmi2FMUstate state,
                                           fmi2Byte serializedState[], size_t size);
typedef fmi2Status fmi2DeSerializeFMUstate_t(fmi2Component c, const fmi2Byte serializedState[],
                                             size_t size, fmi2FMUstate* state);
typedef fmi2Status fmi2GetDirectionalDerivative_t(fmi2Component c,
                                                  const fmi2ValueReference unknowns[],
                                                  size_t nUnknown,
                                                  const fmi2ValueReference knowns[], size_t nKnown,
                                                  const fmi2Real dvKnown[], fmi2Real dvUnknown[]);
/* Co-simulation */
typedef fmi2Status fmi2SetRealInputDerivatives_t(fmi2Component c, const fmi2ValueReference vr[],
                                                 size_t nvr, const fmi2Integer order[],
                                                 const fmi2Real value[]);
typedef fmi2Status fmi2GetRealOutputDerivatives_t(fmi2Component c, const fmi2ValueReference vr[],
                                                  size_t nvr, const fmi2Integer order[],
                                                  fmi2Real value[]);
typedef fmi2Status fmi2DoStep_t(fmi2Component c, fmi2Real currentCommunicationPoint,
                                fmi2Real communicationStepSize,
                                fmi2Boolean noSetFMUStatePriorToCurrentPoint);
typedef fmi2Status fmi2CancelStep_t(fmi2Component c);
typedef fmi2Status fmi2GetStatus_t(fmi2Component c, const fmi2StatusKind s, fmi2Status* value);
typedef fmi2Status fmi2GetRealStatus_t(fmi2Component c, const fmi2StatusKind s, fmi2Real* value);
typedef fmi2Status fmi2GetIntegerStatus_t(fmi2Component c, const fmi2StatusKind s,
                                          fmi2Integer* value);
typedef fmi2Status fmi2GetBooleanStatus_t(fmi2Component c, const fmi2StatusKind s,
                                          fmi2Boolean* value);
typedef fmi2Status fmi2GetStringStatus_t(fmi2Component c, const fmi2StatusKind s,
                                         fmi2String* value);

/* ---------------------------------------------------------------------------------- */
/* FMI 3.0 */

typedef void* fmi3Instance;
typedef void* fmi3InstanceEnvironment;
typedef void* fmi3FMUState;
typedef uint32_t fmi3ValueReference;
typedef float fmi3Float32;
typedef double fmi3Float64;
typedef int8_t fmi3Int8;
typedef uint8_t fmi3UInt8;
typedef int16_t fmi3Int16;
typedef uint16_t fmi3UInt16;
typedef int32_t fmi3Int32;
typedef uint32_t fmi3UInt32;
typedef int64_t fmi3Int64;
typedef uint64_t fmi3UInt64;
typedef bool fmi3Boolean;
typedef char fmi3Char;
typedef const fmi3Char* fmi3String;
typedef uint8_t fmi3Byte;
typedef const fmi3Byte* fmi3Binary;
typedef bool fmi3Clock;

#define fmi3True true
#define fmi3False false

typedef enum { fmi3OK, fmi3Warning, fmi3Discard, fmi3Error, fmi3Fatal } fmi3Status;

typedef void (*fmi3LogMessageCallback)(fmi3InstanceEnvironment environment, fmi3Status status,
                                       fmi3String category, fmi3String message);
typedef void (*fmi3IntermediateUpdateCallback)(
    fmi3InstanceEnvironment environment, fmi3Float64 intermediateUpdateTime,
    fmi3Boolean intermediateVariableSetRequested, fmi3Boolean intermediateVariableGetAllowed,
    fmi3Boolean intermediateStepFinished, fmi3Boolean canReturnEarly,
    fmi3Boolean* earlyReturnRequested, fmi3Float64* earlyReturnTime);

typedef const char* fmi3GetVersion_t(void);
typedef fmi3Status fmi3SetDebugLogging_t(fmi3Instance instance, fmi3Boolean loggingOn,
                                         size_t nCategories, const fmi3String categories[]);
typedef fmi3Instance fmi3InstantiateCoSimulation_t(
    fmi3String instanceName, fmi3String instantiationToken, fmi3String resourcePath,
    fmi3Boolean visible, fmi3Boolean loggingOn, fmi3Boolean eventModeUsed,
    fmi3Boolean earlyReturnAllowed, const fmi3ValueReference requiredIntermediateVariables[],
    size_t nRequiredIntermediateVariables, fmi3InstanceEnvironment instanceEnvironment,
    fmi3LogMessageCallback logMessage, fmi3IntermediateUpdateCallback intermediateUpdate);
typedef void fmi3FreeInstance_t(fmi3Instance instance);
typedef fmi3Status fmi3EnterInitializationMode_t(fmi3Instance instance,
                                                 fmi3Boolean toleranceDefined,
                                                 fmi3Float64 tolerance, fmi3Float64 startTime,
                                                 fmi3Boolean stopTimeDefined, fmi3Float64 stopTime);
typedef fmi3Status fmi3ExitInitializationMode_t(fmi3Instance instance);
typedef fmi3Status fmi3Terminate_t(fmi3Instance instance);
typedef fmi3Status fmi3Reset_t(fmi3Instance instance);
typedef fmi3Status fmi3DoStep_t(fmi3Instance instance, fmi3Float64 currentCommunicationPoint,
                                fmi3Float64 communicationStepSize,
                                fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                                fmi3Boolean* eventHandlingNeeded, fmi3Boolean* terminateSimulation,
                                fmi3Boolean* earlyReturn, fmi3Float64* lastSuccessfulTime);

/* Getters and setters of the numeric types and Boolean: one signature per type. */
#define COSIM_FMI3_ACCESSORS(Type)                                                                \
  typedef fmi3Status fmi3Get##Type##_t(                                                           \
      fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences, \
      fmi3##Type values[], size_t nValues);                                                       \
  typedef fmi3Status fmi3Set##Type##_t(                                                           \
      fmi3Instance instance, const fmi3ValueReference valueReferences[], size_t nValueReferences, \
      const fmi3##Type values[], size_t nValues);
COSIM_FMI3_ACCESSORS(Float32)
COSIM_FMI3_ACCESSORS(Float64)
COSIM_FMI3_ACCESSORS(Int8)
COSIM_FMI3_ACCESSORS(UInt8)
COSIM_FMI3_ACCESSORS(Int16)
COSIM_FMI3_ACCESSORS(UInt16)
COSIM_FMI3_ACCESSORS(Int32)
COSIM_FMI3_ACCESSORS(UInt32)
COSIM_FMI3_ACCESSORS(Int64)
COSIM_FMI3_ACCESSORS(UInt64)
COSIM_FMI3_ACCESSORS(Boolean)
#undef COSIM_FMI3_ACCESSORS

#ifdef __cplusplus
}
#endif

#endif /* COSIM_FMI_API_H */
