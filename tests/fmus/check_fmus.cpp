// The test FMUs' own check: each shared library, loaded from its staging tree, driven as the
// importer drives it (instantiate, set up, set parameters, initialize; then per step n at
// t = n·h: set inputs, get outputs, set inputs, doStep(t, h); terminate, free).
#include <dlfcn.h>
#include <gtest/gtest.h>

#include <cmath>
#include <csignal>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "fmi_api.h"

namespace {

constexpr double kStep = 0.01;
constexpr const char* kLagGuid = "{3f1c9a62-5b7e-4d28-9a41-0c6e2b8d7f01}";
constexpr const char* kGainGuid = "{3f1c9a62-5b7e-4d28-9a41-0c6e2b8d7f02}";
constexpr const char* kFailAtGuid = "{3f1c9a62-5b7e-4d28-9a41-0c6e2b8d7f03}";
constexpr const char* kCrashAtGuid = "{3f1c9a62-5b7e-4d28-9a41-0c6e2b8d7f04}";
constexpr const char* kStringInputGuid = "{3f1c9a62-5b7e-4d28-9a41-0c6e2b8d7f05}";
constexpr const char* kLag3Token = "{3f1c9a62-5b7e-4d28-9a41-0c6e2b8d7f06}";

// One message of an FMU's logger.
struct LogEntry {
  std::string instance;  // FMI 2 only
  int status;
  std::string category;
  std::string message;
};
using Log = std::vector<LogEntry>;

// The FMI 2 logger: formats the message as the standard says (a printf format).
extern "C" void fmi2_logger(fmi2ComponentEnvironment environment, fmi2String instance,
                            fmi2Status status, fmi2String category, fmi2String message, ...) {
  char text[1024];
  va_list arguments;
  va_start(arguments, message);
  std::vsnprintf(text, sizeof text, message, arguments);
  va_end(arguments);
  static_cast<Log*>(environment)->push_back({instance ? instance : "", status, category, text});
}

extern "C" void fmi3_logger(fmi3InstanceEnvironment environment, fmi3Status status,
                            fmi3String category, fmi3String message) {
  static_cast<Log*>(environment)->push_back({"", status, category, message});
}

// Whether the log holds message, logged as an error.
bool logged_error(const Log& log, const std::string& message) {
  for (const LogEntry& entry : log) {
    if (entry.message.find(message) != std::string::npos && entry.status == fmi2Error &&
        entry.category == "logStatusError") {
      return true;
    }
  }
  return false;
}

std::string dump(const Log& log) {
  std::string text;
  for (const LogEntry& entry : log) text += "[" + entry.category + "] " + entry.message + "\n";
  return text;
}

// A shared library, loaded for the lifetime of the object.
class Library {
 public:
  explicit Library(const char* path) : handle_(dlopen(path, RTLD_NOW | RTLD_LOCAL)) {
    if (!handle_) error_ = dlerror();
  }
  ~Library() {
    if (handle_) dlclose(handle_);
  }
  Library(const Library&) = delete;
  Library& operator=(const Library&) = delete;

  bool loaded() const { return handle_ != nullptr; }
  const std::string& error() const { return error_; }
  void* symbol(const char* name) const { return handle_ ? dlsym(handle_, name) : nullptr; }
  template <typename Function>
  Function* function(const char* name) const {
    return reinterpret_cast<Function*>(symbol(name));
  }

 private:
  void* handle_;
  std::string error_;
};

// Every function of the FMI 2.0 co-simulation interface.
const char* const kFmi2Functions[] = {"fmi2GetTypesPlatform",
                                      "fmi2GetVersion",
                                      "fmi2SetDebugLogging",
                                      "fmi2Instantiate",
                                      "fmi2FreeInstance",
                                      "fmi2SetupExperiment",
                                      "fmi2EnterInitializationMode",
                                      "fmi2ExitInitializationMode",
                                      "fmi2Terminate",
                                      "fmi2Reset",
                                      "fmi2GetReal",
                                      "fmi2GetInteger",
                                      "fmi2GetBoolean",
                                      "fmi2GetString",
                                      "fmi2SetReal",
                                      "fmi2SetInteger",
                                      "fmi2SetBoolean",
                                      "fmi2SetString",
                                      "fmi2GetFMUstate",
                                      "fmi2SetFMUstate",
                                      "fmi2FreeFMUstate",
                                      "fmi2SerializedFMUstateSize",
                                      "fmi2SerializeFMUstate",
                                      "fmi2DeSerializeFMUstate",
                                      "fmi2GetDirectionalDerivative",
                                      "fmi2SetRealInputDerivatives",
                                      "fmi2GetRealOutputDerivatives",
                                      "fmi2DoStep",
                                      "fmi2CancelStep",
                                      "fmi2GetStatus",
                                      "fmi2GetRealStatus",
                                      "fmi2GetIntegerStatus",
                                      "fmi2GetBooleanStatus",
                                      "fmi2GetStringStatus"};

// The functions of fmi_api.h's FMI 3.0 part.
const char* const kFmi3Functions[] = {"fmi3GetVersion",
                                      "fmi3SetDebugLogging",
                                      "fmi3InstantiateCoSimulation",
                                      "fmi3FreeInstance",
                                      "fmi3EnterInitializationMode",
                                      "fmi3ExitInitializationMode",
                                      "fmi3Terminate",
                                      "fmi3Reset",
                                      "fmi3DoStep",
                                      "fmi3GetFloat32",
                                      "fmi3SetFloat32",
                                      "fmi3GetFloat64",
                                      "fmi3SetFloat64",
                                      "fmi3GetInt8",
                                      "fmi3SetInt8",
                                      "fmi3GetUInt8",
                                      "fmi3SetUInt8",
                                      "fmi3GetInt16",
                                      "fmi3SetInt16",
                                      "fmi3GetUInt16",
                                      "fmi3SetUInt16",
                                      "fmi3GetInt32",
                                      "fmi3SetInt32",
                                      "fmi3GetUInt32",
                                      "fmi3SetUInt32",
                                      "fmi3GetInt64",
                                      "fmi3SetInt64",
                                      "fmi3GetUInt64",
                                      "fmi3SetUInt64",
                                      "fmi3GetBoolean",
                                      "fmi3SetBoolean"};

// An FMI 2.0 FMU's library and the functions the importer calls.
struct Fmi2Fmu {
  explicit Fmi2Fmu(const char* path)
      : library(path),
        instantiate(library.function<fmi2Instantiate_t>("fmi2Instantiate")),
        free_instance(library.function<fmi2FreeInstance_t>("fmi2FreeInstance")),
        setup_experiment(library.function<fmi2SetupExperiment_t>("fmi2SetupExperiment")),
        enter_initialization(
            library.function<fmi2EnterInitializationMode_t>("fmi2EnterInitializationMode")),
        exit_initialization(
            library.function<fmi2ExitInitializationMode_t>("fmi2ExitInitializationMode")),
        terminate(library.function<fmi2Terminate_t>("fmi2Terminate")),
        reset(library.function<fmi2Reset_t>("fmi2Reset")),
        get_real(library.function<fmi2GetReal_t>("fmi2GetReal")),
        get_integer(library.function<fmi2GetInteger_t>("fmi2GetInteger")),
        get_boolean(library.function<fmi2GetBoolean_t>("fmi2GetBoolean")),
        get_string(library.function<fmi2GetString_t>("fmi2GetString")),
        set_real(library.function<fmi2SetReal_t>("fmi2SetReal")),
        set_integer(library.function<fmi2SetInteger_t>("fmi2SetInteger")),
        set_boolean(library.function<fmi2SetBoolean_t>("fmi2SetBoolean")),
        set_string(library.function<fmi2SetString_t>("fmi2SetString")),
        do_step(library.function<fmi2DoStep_t>("fmi2DoStep")),
        get_fmu_state(library.function<fmi2GetFMUstate_t>("fmi2GetFMUstate")) {}

  // Whether the library loaded and defines every FMI 2.0 co-simulation function.
  ::testing::AssertionResult complete() const {
    if (!library.loaded()) return ::testing::AssertionFailure() << library.error();
    for (const char* name : kFmi2Functions) {
      if (!library.symbol(name)) return ::testing::AssertionFailure() << name << " missing";
    }
    return ::testing::AssertionSuccess();
  }

  Library library;
  fmi2Instantiate_t* instantiate;
  fmi2FreeInstance_t* free_instance;
  fmi2SetupExperiment_t* setup_experiment;
  fmi2EnterInitializationMode_t* enter_initialization;
  fmi2ExitInitializationMode_t* exit_initialization;
  fmi2Terminate_t* terminate;
  fmi2Reset_t* reset;
  fmi2GetReal_t* get_real;
  fmi2GetInteger_t* get_integer;
  fmi2GetBoolean_t* get_boolean;
  fmi2GetString_t* get_string;
  fmi2SetReal_t* set_real;
  fmi2SetInteger_t* set_integer;
  fmi2SetBoolean_t* set_boolean;
  fmi2SetString_t* set_string;
  fmi2DoStep_t* do_step;
  fmi2GetFMUstate_t* get_fmu_state;
};

// One FMI 2.0 instance, instantiated and set up as the importer does, freed at the end.
class Fmi2Run {
 public:
  Fmi2Run(const Fmi2Fmu& fmu, const char* guid, const char* name = "instance")
      : fmu_(fmu), functions_{fmi2_logger, std::calloc, std::free, nullptr, &log_} {
    c_ = fmu_.instantiate(name, fmi2CoSimulation, guid, "file:///nonexistent/resources",
                          &functions_, fmi2False, fmi2False);
    if (c_) setup_status_ = fmu_.setup_experiment(c_, fmi2False, 0.0, 0.0, fmi2False, 0.0);
  }
  ~Fmi2Run() {
    if (c_) fmu_.free_instance(c_);
  }
  Fmi2Run(const Fmi2Run&) = delete;
  Fmi2Run& operator=(const Fmi2Run&) = delete;

  fmi2Component c() const { return c_; }
  fmi2Status setup_status() const { return setup_status_; }
  const Log& log() const { return log_; }

  fmi2Status initialize() {
    fmi2Status status = fmu_.enter_initialization(c_);
    return status != fmi2OK ? status : fmu_.exit_initialization(c_);
  }
  fmi2Status set_real(fmi2ValueReference vr, double value) {
    return fmu_.set_real(c_, &vr, 1, &value);
  }
  fmi2Status set_integer(fmi2ValueReference vr, int value) {
    return fmu_.set_integer(c_, &vr, 1, &value);
  }
  fmi2Status set_boolean(fmi2ValueReference vr, bool value) {
    fmi2Boolean b = value ? fmi2True : fmi2False;
    return fmu_.set_boolean(c_, &vr, 1, &b);
  }
  double real(fmi2ValueReference vr) {
    double value = NAN;
    EXPECT_EQ(fmu_.get_real(c_, &vr, 1, &value), fmi2OK) << dump(log_);
    return value;
  }
  int integer(fmi2ValueReference vr) {
    int value = -1;
    EXPECT_EQ(fmu_.get_integer(c_, &vr, 1, &value), fmi2OK) << dump(log_);
    return value;
  }
  bool boolean(fmi2ValueReference vr) {
    fmi2Boolean value = fmi2False;
    EXPECT_EQ(fmu_.get_boolean(c_, &vr, 1, &value), fmi2OK) << dump(log_);
    return value != fmi2False;
  }
  fmi2Status step(int n) { return fmu_.do_step(c_, n * kStep, kStep, fmi2True); }

 private:
  const Fmi2Fmu& fmu_;
  Log log_;
  const fmi2CallbackFunctions functions_;  // the FMU may keep a pointer to it
  fmi2Component c_ = nullptr;
  fmi2Status setup_status_ = fmi2Error;
};

// ---------------------------------------------------------------------------------------
// FirstOrderLag: u 0, y 1, T 2, y0 3

namespace lag {
constexpr fmi2ValueReference u = 0, y = 1, T = 2, y0 = 3;
}

TEST(FirstOrderLag, DefinesEveryFmi2Function) {
  Fmi2Fmu fmu(FIRST_ORDER_LAG_SO);
  ASSERT_TRUE(fmu.complete());
  EXPECT_STREQ(fmu.library.function<fmi2GetVersion_t>("fmi2GetVersion")(), "2.0");
  EXPECT_STREQ(fmu.library.function<fmi2GetTypesPlatform_t>("fmi2GetTypesPlatform")(), "default");
}

// y_n = 1 − exp(−n·h/T) for u = 1 from y0 = 0, to 1e-12, through the importer's sequence.
TEST(FirstOrderLag, FollowsTheExactSolution) {
  Fmi2Fmu fmu(FIRST_ORDER_LAG_SO);
  Fmi2Run run(fmu, kLagGuid);
  ASSERT_NE(run.c(), nullptr);
  ASSERT_EQ(run.setup_status(), fmi2OK);
  ASSERT_EQ(run.set_real(lag::T, 0.5), fmi2OK);
  ASSERT_EQ(run.initialize(), fmi2OK) << dump(run.log());
  for (int n = 0; n <= 300; ++n) {
    ASSERT_EQ(run.set_real(lag::u, 1.0), fmi2OK);
    const double y = run.real(lag::y);
    if (n == 0) {
      EXPECT_EQ(y, 0.0);  // y0
    }
    EXPECT_NEAR(y, 1.0 - std::exp(-n * kStep / 0.5), 1e-12) << "step " << n;
    ASSERT_EQ(run.set_real(lag::u, 1.0), fmi2OK);
    ASSERT_EQ(run.step(n), fmi2OK) << dump(run.log());
  }
  EXPECT_EQ(fmu.terminate(run.c()), fmi2OK);
  EXPECT_TRUE(run.log().empty()) << dump(run.log());
}

TEST(FirstOrderLag, StartsFromY0) {
  Fmi2Fmu fmu(FIRST_ORDER_LAG_SO);
  Fmi2Run run(fmu, kLagGuid);
  ASSERT_NE(run.c(), nullptr);
  ASSERT_EQ(run.set_real(lag::T, 2.0), fmi2OK);
  ASSERT_EQ(run.set_real(lag::y0, 0.25), fmi2OK);
  ASSERT_EQ(run.initialize(), fmi2OK);
  for (int n = 0; n <= 100; ++n) {
    ASSERT_EQ(run.set_real(lag::u, 1.0), fmi2OK);
    const double y = run.real(lag::y);
    if (n == 0) {
      EXPECT_EQ(y, 0.25);
    }
    EXPECT_NEAR(y, 1.0 - 0.75 * std::exp(-n * kStep / 2.0), 1e-12) << "step " << n;
    ASSERT_EQ(run.step(n), fmi2OK);
  }
}

// Two instances of one library, interleaved: each keeps its own state.
TEST(FirstOrderLag, KeepsTheStatePerInstance) {
  Fmi2Fmu fmu(FIRST_ORDER_LAG_SO);
  Fmi2Run a(fmu, kLagGuid, "a");
  Fmi2Run b(fmu, kLagGuid, "b");
  ASSERT_NE(a.c(), nullptr);
  ASSERT_NE(b.c(), nullptr);
  ASSERT_EQ(a.set_real(lag::T, 0.5), fmi2OK);
  ASSERT_EQ(b.set_real(lag::T, 5.0), fmi2OK);
  ASSERT_EQ(a.initialize(), fmi2OK);
  ASSERT_EQ(b.initialize(), fmi2OK);
  for (int n = 0; n <= 50; ++n) {
    ASSERT_EQ(a.set_real(lag::u, 1.0), fmi2OK);
    ASSERT_EQ(b.set_real(lag::u, -2.0), fmi2OK);
    EXPECT_NEAR(a.real(lag::y), 1.0 - std::exp(-n * kStep / 0.5), 1e-12);
    EXPECT_NEAR(b.real(lag::y), -2.0 * (1.0 - std::exp(-n * kStep / 5.0)), 1e-12);
    ASSERT_EQ(a.step(n), fmi2OK);
    ASSERT_EQ(b.step(n), fmi2OK);
  }
}

TEST(FirstOrderLag, RefusesAnotherGuidAndModelExchange) {
  Fmi2Fmu fmu(FIRST_ORDER_LAG_SO);
  {
    Fmi2Run run(fmu, kGainGuid);
    EXPECT_EQ(run.c(), nullptr);
    EXPECT_TRUE(logged_error(run.log(), "does not match FirstOrderLag's")) << dump(run.log());
  }
  Log log;
  const fmi2CallbackFunctions functions{fmi2_logger, std::calloc, std::free, nullptr, &log};
  EXPECT_EQ(
      fmu.instantiate("me", fmi2ModelExchange, kLagGuid, "", &functions, fmi2False, fmi2False),
      nullptr);
  EXPECT_TRUE(logged_error(log, "co-simulation FMU only")) << dump(log);
}

// Out of range or misused: fmi2Error, a message, and the error state.
TEST(FirstOrderLag, RefusesWrongCalls) {
  Fmi2Fmu fmu(FIRST_ORDER_LAG_SO);
  {
    Fmi2Run run(fmu, kLagGuid);
    EXPECT_EQ(run.set_real(lag::T, 0.0), fmi2Error);
    EXPECT_TRUE(logged_error(run.log(), "fmi2SetReal: T = 0 is outside its range [0.001, 100]"))
        << dump(run.log());
    EXPECT_EQ(fmu.enter_initialization(run.c()), fmi2Error);  // error state
    EXPECT_EQ(fmu.reset(run.c()), fmi2OK);
    EXPECT_EQ(run.initialize(), fmi2OK);
  }
  {
    Fmi2Run run(fmu, kLagGuid);
    ASSERT_EQ(run.initialize(), fmi2OK);
    EXPECT_EQ(run.set_real(lag::y, 1.0), fmi2Error);
    EXPECT_TRUE(logged_error(run.log(), "fmi2SetReal: y is an output")) << dump(run.log());
  }
  {
    Fmi2Run run(fmu, kLagGuid);
    ASSERT_EQ(run.initialize(), fmi2OK);
    EXPECT_EQ(run.set_real(lag::T, 1.0), fmi2Error);
    EXPECT_TRUE(logged_error(run.log(), "fmi2SetReal: T is a fixed parameter")) << dump(run.log());
  }
  {
    Fmi2Run run(fmu, kLagGuid);
    ASSERT_EQ(run.initialize(), fmi2OK);
    ASSERT_EQ(run.step(0), fmi2OK);
    EXPECT_EQ(run.step(5), fmi2Error);  // not where the last step ended
    EXPECT_TRUE(logged_error(run.log(), "fmi2DoStep: currentCommunicationPoint 0.05"))
        << dump(run.log());
  }
  {
    Fmi2Run run(fmu, kLagGuid);
    fmi2ValueReference vr = 9;
    double value = 0.0;
    ASSERT_EQ(run.initialize(), fmi2OK);
    EXPECT_EQ(fmu.get_real(run.c(), &vr, 1, &value), fmi2Error);
    EXPECT_TRUE(logged_error(run.log(), "FirstOrderLag has no variable with value reference 9"))
        << dump(run.log());
  }
  {
    Fmi2Run run(fmu, kLagGuid);
    fmi2FMUstate state = nullptr;
    EXPECT_EQ(fmu.get_fmu_state(run.c(), &state), fmi2Error);
    EXPECT_TRUE(logged_error(run.log(), "fmi2GetFMUstate: not supported by FirstOrderLag"))
        << dump(run.log());
  }
}

TEST(FirstOrderLag, ResetsToTheStartValues) {
  Fmi2Fmu fmu(FIRST_ORDER_LAG_SO);
  Fmi2Run run(fmu, kLagGuid);
  ASSERT_EQ(run.set_real(lag::y0, 3.0), fmi2OK);
  ASSERT_EQ(run.initialize(), fmi2OK);
  ASSERT_EQ(run.set_real(lag::u, 1.0), fmi2OK);
  ASSERT_EQ(run.step(0), fmi2OK);
  ASSERT_EQ(fmu.reset(run.c()), fmi2OK);
  ASSERT_EQ(run.initialize(), fmi2OK);
  EXPECT_EQ(run.real(lag::y), 0.0);
  EXPECT_EQ(run.real(lag::u), 0.0);
  EXPECT_EQ(run.real(lag::T), 1.0);
  EXPECT_EQ(run.step(0), fmi2OK);
}

// ---------------------------------------------------------------------------------------
// Gain: u 0, k 1, enable 2, y 3, calls 4

namespace gain {
constexpr fmi2ValueReference u = 0, k = 1, enable = 2, y = 3, calls = 4;
}

TEST(Gain, FeedsTheInputThrough) {
  Fmi2Fmu fmu(GAIN_SO);
  ASSERT_TRUE(fmu.complete());
  Fmi2Run run(fmu, kGainGuid);
  ASSERT_NE(run.c(), nullptr);
  ASSERT_EQ(run.set_real(gain::k, 3.0), fmi2OK);
  ASSERT_EQ(fmu.enter_initialization(run.c()), fmi2OK);
  ASSERT_EQ(run.set_real(gain::u, 0.5), fmi2OK);
  EXPECT_EQ(run.real(gain::y), 1.5);  // in initialization mode too
  ASSERT_EQ(fmu.exit_initialization(run.c()), fmi2OK);
  for (int n = 0; n < 10; ++n) {
    const double u = 2.0 + n;
    ASSERT_EQ(run.set_real(gain::u, u), fmi2OK);
    EXPECT_EQ(run.real(gain::y), 3.0 * u) << "step " << n;  // before doStep
    EXPECT_EQ(run.integer(gain::calls), n);
    ASSERT_EQ(run.set_real(gain::u, u), fmi2OK);
    ASSERT_EQ(run.step(n), fmi2OK);
  }
  EXPECT_EQ(run.integer(gain::calls), 10);
  ASSERT_EQ(run.set_boolean(gain::enable, false), fmi2OK);
  EXPECT_EQ(run.real(gain::y), 0.0);
  EXPECT_FALSE(run.boolean(gain::enable));
  ASSERT_EQ(run.set_boolean(gain::enable, true), fmi2OK);
  EXPECT_EQ(run.real(gain::y), 33.0);
  ASSERT_EQ(run.set_real(gain::k, -1.0), fmi2OK);  // tunable
  EXPECT_EQ(run.real(gain::y), -11.0);
  EXPECT_EQ(fmu.terminate(run.c()), fmi2OK);
  EXPECT_TRUE(run.log().empty()) << dump(run.log());
}

TEST(Gain, StartsEnabledWithK2) {
  Fmi2Fmu fmu(GAIN_SO);
  Fmi2Run run(fmu, kGainGuid);
  ASSERT_EQ(run.initialize(), fmi2OK);
  EXPECT_TRUE(run.boolean(gain::enable));
  EXPECT_EQ(run.real(gain::k), 2.0);
  ASSERT_EQ(run.set_real(gain::u, 4.0), fmi2OK);
  EXPECT_EQ(run.real(gain::y), 8.0);
  fmi2ValueReference vr = gain::enable;
  double value = 0.0;
  EXPECT_EQ(fmu.get_real(run.c(), &vr, 1, &value), fmi2Error);
  EXPECT_TRUE(logged_error(run.log(), "value reference 2 (enable) is a Boolean, not a Real"))
      << dump(run.log());
}

// ---------------------------------------------------------------------------------------
// FailAt and CrashAt: fail_step / crash_step 0, t 1

TEST(FailAt, FailsAtFailStepWithAMessage) {
  Fmi2Fmu fmu(FAIL_AT_SO);
  ASSERT_TRUE(fmu.complete());
  Fmi2Run run(fmu, kFailAtGuid, "failing");
  ASSERT_NE(run.c(), nullptr);
  ASSERT_EQ(run.set_integer(0, 3), fmi2OK);
  ASSERT_EQ(run.initialize(), fmi2OK);
  for (int n = 0; n < 3; ++n) {
    EXPECT_NEAR(run.real(1), n * kStep, 1e-15);
    ASSERT_EQ(run.step(n), fmi2OK) << "step " << n;
  }
  EXPECT_TRUE(run.log().empty()) << dump(run.log());
  EXPECT_EQ(run.step(3), fmi2Error);
  ASSERT_EQ(run.log().size(), 1u) << dump(run.log());
  const LogEntry& entry = run.log().front();
  EXPECT_EQ(entry.message, "FailAt: failing on purpose at step 3");
  EXPECT_EQ(entry.status, fmi2Error);
  EXPECT_EQ(entry.category, "logStatusError");
  EXPECT_EQ(entry.instance, "failing");
  // The error state: the getters, fmi2Reset and fmi2FreeInstance only.
  EXPECT_NEAR(run.real(1), 3 * kStep, 1e-15);
  EXPECT_EQ(fmu.terminate(run.c()), fmi2Error);
  EXPECT_EQ(fmu.reset(run.c()), fmi2OK);
}

TEST(FailAt, FailsAtStep5ByDefault) {
  Fmi2Fmu fmu(FAIL_AT_SO);
  Fmi2Run run(fmu, kFailAtGuid);
  ASSERT_EQ(run.initialize(), fmi2OK);
  for (int n = 0; n < 5; ++n) ASSERT_EQ(run.step(n), fmi2OK);
  EXPECT_EQ(run.step(5), fmi2Error);
  EXPECT_TRUE(logged_error(run.log(), "FailAt: failing on purpose at step 5"));
  EXPECT_EQ(run.set_integer(0, -1), fmi2Error);  // min 0
}

TEST(CrashAt, StepsBelowCrashStep) {
  Fmi2Fmu fmu(CRASH_AT_SO);
  ASSERT_TRUE(fmu.complete());
  Fmi2Run run(fmu, kCrashAtGuid);
  ASSERT_NE(run.c(), nullptr);
  ASSERT_EQ(run.initialize(), fmi2OK);
  for (int n = 0; n < 5; ++n) {  // crash_step 5 by default
    EXPECT_NEAR(run.real(1), n * kStep, 1e-15);
    ASSERT_EQ(run.step(n), fmi2OK) << "step " << n;
  }
  EXPECT_EQ(fmu.terminate(run.c()), fmi2OK);
}

// In a child process (a death test): the crash is a real SIGSEGV.
TEST(CrashAtDeathTest, SegfaultsAtCrashStep) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  Fmi2Fmu fmu(CRASH_AT_SO);
  ASSERT_TRUE(fmu.complete());
  EXPECT_EXIT(
      {
        Fmi2Run run(fmu, kCrashAtGuid);
        run.set_integer(0, 2);
        run.initialize();
        for (int n = 0; n < 3; ++n) run.step(n);
        std::exit(0);
      },
      ::testing::KilledBySignal(SIGSEGV), "");
}

// ---------------------------------------------------------------------------------------
// StringInput: label 0, length 1

TEST(StringInput, KeepsACopyOfTheString) {
  Fmi2Fmu fmu(STRING_INPUT_SO);
  ASSERT_TRUE(fmu.complete());
  Fmi2Run run(fmu, kStringInputGuid);
  ASSERT_EQ(run.initialize(), fmi2OK);
  EXPECT_EQ(run.integer(1), 0);
  std::string text = "hello";
  fmi2ValueReference vr = 0;
  fmi2String value = text.c_str();
  ASSERT_EQ(fmu.set_string(run.c(), &vr, 1, &value), fmi2OK);
  text = "changed";
  EXPECT_EQ(run.integer(1), 5);
  fmi2String got = nullptr;
  ASSERT_EQ(fmu.get_string(run.c(), &vr, 1, &got), fmi2OK);
  EXPECT_STREQ(got, "hello");
  EXPECT_EQ(run.step(0), fmi2OK);
}

// ---------------------------------------------------------------------------------------
// FirstOrderLag3: time 0, u 1, y 2, T 3, y0 4, steps 5, settled 6, unused_count 7

// An FMI 3.0 FMU's library and instance, instantiated as the importer does.
class Fmi3Run {
 public:
  explicit Fmi3Run(const Library& library, const char* token = kLag3Token) : library_(library) {
    auto instantiate =
        library_.function<fmi3InstantiateCoSimulation_t>("fmi3InstantiateCoSimulation");
    instance_ = instantiate("lag3", token, "/nonexistent/resources/", fmi3False, fmi3False,
                            fmi3False, fmi3False, nullptr, 0, &log_, fmi3_logger, nullptr);
  }
  ~Fmi3Run() {
    if (instance_) library_.function<fmi3FreeInstance_t>("fmi3FreeInstance")(instance_);
  }
  Fmi3Run(const Fmi3Run&) = delete;
  Fmi3Run& operator=(const Fmi3Run&) = delete;

  fmi3Instance instance() const { return instance_; }
  const Log& log() const { return log_; }

  fmi3Status initialize() {
    fmi3Status status = library_.function<fmi3EnterInitializationMode_t>(
        "fmi3EnterInitializationMode")(instance_, fmi3False, 0.0, 0.0, fmi3False, 0.0);
    if (status != fmi3OK) return status;
    return library_.function<fmi3ExitInitializationMode_t>("fmi3ExitInitializationMode")(instance_);
  }
  fmi3Status set_float64(fmi3ValueReference vr, double value) {
    return library_.function<fmi3SetFloat64_t>("fmi3SetFloat64")(instance_, &vr, 1, &value, 1);
  }
  fmi3Status set_int32(fmi3ValueReference vr, int32_t value) {
    return library_.function<fmi3SetInt32_t>("fmi3SetInt32")(instance_, &vr, 1, &value, 1);
  }
  double float64(fmi3ValueReference vr) {
    double value = NAN;
    EXPECT_EQ(library_.function<fmi3GetFloat64_t>("fmi3GetFloat64")(instance_, &vr, 1, &value, 1),
              fmi3OK)
        << dump(log_);
    return value;
  }
  int32_t int32(fmi3ValueReference vr) {
    int32_t value = -1;
    EXPECT_EQ(library_.function<fmi3GetInt32_t>("fmi3GetInt32")(instance_, &vr, 1, &value, 1),
              fmi3OK)
        << dump(log_);
    return value;
  }
  bool boolean(fmi3ValueReference vr) {
    fmi3Boolean value = false;
    EXPECT_EQ(library_.function<fmi3GetBoolean_t>("fmi3GetBoolean")(instance_, &vr, 1, &value, 1),
              fmi3OK)
        << dump(log_);
    return value;
  }
  fmi3Status step(int n) {
    fmi3Boolean event = true, terminate = true, early = true;
    fmi3Float64 last = NAN;
    fmi3Status status = library_.function<fmi3DoStep_t>("fmi3DoStep")(
        instance_, n * kStep, kStep, fmi3True, &event, &terminate, &early, &last);
    if (status == fmi3OK) {
      EXPECT_FALSE(event);
      EXPECT_FALSE(terminate);
      EXPECT_FALSE(early);
      EXPECT_EQ(last, n * kStep + kStep);
    }
    return status;
  }

 private:
  const Library& library_;
  Log log_;
  fmi3Instance instance_ = nullptr;
};

namespace lag3 {
constexpr fmi3ValueReference time = 0, u = 1, y = 2, T = 3, y0 = 4, steps = 5, settled = 6,
                             unused_count = 7;
}

TEST(FirstOrderLag3, DefinesTheFmi3Functions) {
  Library library(FIRST_ORDER_LAG3_SO);
  ASSERT_TRUE(library.loaded()) << library.error();
  for (const char* name : kFmi3Functions) EXPECT_NE(library.symbol(name), nullptr) << name;
  EXPECT_STREQ(library.function<fmi3GetVersion_t>("fmi3GetVersion")(), "3.0");
}

TEST(FirstOrderLag3, FollowsTheExactSolutionAndCountsSteps) {
  Library library(FIRST_ORDER_LAG3_SO);
  Fmi3Run run(library);
  ASSERT_NE(run.instance(), nullptr) << dump(run.log());
  ASSERT_EQ(run.set_float64(lag3::T, 0.5), fmi3OK);
  ASSERT_EQ(run.initialize(), fmi3OK) << dump(run.log());
  EXPECT_EQ(run.int32(lag3::unused_count), 3);
  bool was_settled = false;
  for (int n = 0; n <= 1000; ++n) {
    ASSERT_EQ(run.set_float64(lag3::u, 1.0), fmi3OK);
    const double y = run.float64(lag3::y);
    const double expected = 1.0 - std::exp(-n * kStep / 0.5);
    if (n == 0) {
      EXPECT_EQ(y, 0.0);
    }
    EXPECT_NEAR(y, expected, 1e-12) << "step " << n;
    EXPECT_NEAR(run.float64(lag3::time), n * kStep, 1e-12);
    EXPECT_EQ(run.int32(lag3::steps), n);
    const bool settled = run.boolean(lag3::settled);
    EXPECT_EQ(settled, std::fabs(1.0 - expected) < 1e-3) << "step " << n;
    was_settled = was_settled || settled;
    ASSERT_EQ(run.set_float64(lag3::u, 1.0), fmi3OK);
    ASSERT_EQ(run.step(n), fmi3OK) << dump(run.log());
  }
  EXPECT_TRUE(was_settled);
  EXPECT_EQ(library.function<fmi3Terminate_t>("fmi3Terminate")(run.instance()), fmi3OK);
  EXPECT_TRUE(run.log().empty()) << dump(run.log());
}

// settled depends directly on u: it follows a set of u before any doStep.
TEST(FirstOrderLag3, SettledFollowsTheInput) {
  Library library(FIRST_ORDER_LAG3_SO);
  Fmi3Run run(library);
  ASSERT_EQ(run.set_float64(lag3::y0, 0.5), fmi3OK);
  ASSERT_EQ(run.initialize(), fmi3OK);
  EXPECT_FALSE(run.boolean(lag3::settled));  // u 0, y 0.5
  ASSERT_EQ(run.set_float64(lag3::u, 0.5), fmi3OK);
  EXPECT_TRUE(run.boolean(lag3::settled));
  ASSERT_EQ(run.set_float64(lag3::u, 0.6), fmi3OK);
  EXPECT_FALSE(run.boolean(lag3::settled));
}

TEST(FirstOrderLag3, RefusesWrongCalls) {
  Library library(FIRST_ORDER_LAG3_SO);
  {
    Fmi3Run run(library, "{another}");
    EXPECT_EQ(run.instance(), nullptr);
    EXPECT_TRUE(logged_error(run.log(), "does not match FirstOrderLag3's")) << dump(run.log());
  }
  {
    Fmi3Run run(library);
    EXPECT_EQ(run.set_int32(lag3::unused_count, 11), fmi3Error);
    EXPECT_TRUE(logged_error(run.log(), "unused_count = 11 is outside its range [0, 10]"))
        << dump(run.log());
  }
  {
    Fmi3Run run(library);
    ASSERT_EQ(run.initialize(), fmi3OK);
    // A type without variables: empty calls only.
    auto get_int8 = library.function<fmi3GetInt8_t>("fmi3GetInt8");
    fmi3Int8 value = 0;
    fmi3ValueReference vr = lag3::u;
    EXPECT_EQ(get_int8(run.instance(), nullptr, 0, nullptr, 0), fmi3OK);
    EXPECT_EQ(get_int8(run.instance(), &vr, 1, &value, 1), fmi3Error);
    EXPECT_TRUE(logged_error(run.log(), "fmi3GetInt8: value reference 1 (u) is a Float64"))
        << dump(run.log());
  }
  {
    Fmi3Run run(library);
    ASSERT_EQ(run.initialize(), fmi3OK);
    EXPECT_EQ(run.set_float64(lag3::time, 1.0), fmi3Error);
    EXPECT_TRUE(logged_error(run.log(), "time is the independent variable")) << dump(run.log());
  }
  {
    Fmi3Run run(library);
    ASSERT_EQ(run.initialize(), fmi3OK);
    double values[2] = {0.0, 0.0};
    fmi3ValueReference vr = lag3::y;
    EXPECT_EQ(
        library.function<fmi3GetFloat64_t>("fmi3GetFloat64")(run.instance(), &vr, 1, values, 2),
        fmi3Error);
    EXPECT_TRUE(logged_error(run.log(), "2 values for 1 value references")) << dump(run.log());
  }
}

// ---------------------------------------------------------------------------------------
// The packages

TEST(Packages, AreWhereTheTestsLookForThem) {
  const char* const zips[] = {"FirstOrderLag", "FirstOrderLag3", "Gain",
                              "FailAt",        "CrashAt",        "StringInput",
                              "NoBinary",      "NoCoSimulation", "NoModelDescription",
                              "Fmi1"};
  for (const char* name : zips) {
    std::ifstream file(std::string(COSIM_TEST_FMU_DIR) + "/" + name + ".fmu", std::ios::binary);
    ASSERT_TRUE(file) << name;
    char magic[4] = {};
    file.read(magic, 4);
    EXPECT_EQ(std::string(magic, 4), std::string("PK\x03\x04", 4)) << name << " is not a zip";
  }
  std::ifstream not_a_zip(std::string(COSIM_TEST_FMU_DIR) + "/NotAZip.fmu", std::ios::binary);
  ASSERT_TRUE(not_a_zip);
  char magic[2] = {};
  not_a_zip.read(magic, 2);
  EXPECT_NE(std::string(magic, 2), "PK");
}

}  // namespace
