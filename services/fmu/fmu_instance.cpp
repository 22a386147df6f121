#include "fmu/fmu_instance.hpp"

#include <dlfcn.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <mutex>

#include "fmu/fmi_api.h"
#include "fmu/fmu_archive.hpp"

namespace cosim {

// ---------------------------------------------------------------------------------------
// The unpacked FMU and its loaded binary.

class FmuBinary {
 public:
  FmuBinary(const std::string& fmu_path, const FmuDescription& d)
      : dir_("cosim-fmu-" + fmu_port_name(d.model_identifier)) {
    FmuArchive(fmu_path).extract_to(dir_.path());
    const std::string so = dir_.path() + "/" + d.binary_entry;
    handle_ = dlopen(so.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle_ == nullptr) {
      const char* why = dlerror();
      throw FmuError("cannot load its binary " + d.binary_entry + ": " + (why ? why : "?"));
    }
  }
  ~FmuBinary() {
    if (handle_ != nullptr) dlclose(handle_);
  }
  FmuBinary(const FmuBinary&) = delete;
  FmuBinary& operator=(const FmuBinary&) = delete;

  /// A function of the binary (FmuError if it lacks it).
  template <class F>
  F* function(const char* name) const {
    void* symbol = dlsym(handle_, name);
    if (symbol == nullptr) throw FmuError(std::string("its binary lacks the function ") + name);
    return reinterpret_cast<F*>(symbol);
  }
  const std::string& dir() const { return dir_.path(); }

 private:
  TemporaryDirectory dir_;
  void* handle_ = nullptr;
};

namespace {

/// One binary per FMU file in a process, unless the FMU can be instantiated only once per
/// process: then each instance loads a copy of its own.
std::shared_ptr<FmuBinary> binary_for(const std::string& fmu_path, const FmuDescription& d) {
  if (d.can_be_instantiated_only_once_per_process) return std::make_shared<FmuBinary>(fmu_path, d);
  static std::mutex mutex;
  static std::map<std::string, std::weak_ptr<FmuBinary>> loaded;
  const std::lock_guard<std::mutex> lock(mutex);
  std::weak_ptr<FmuBinary>& slot = loaded[fmu_path + "\n" + d.token];
  std::shared_ptr<FmuBinary> binary = slot.lock();
  if (!binary) {
    binary = std::make_shared<FmuBinary>(fmu_path, d);
    slot = binary;
  }
  return binary;
}

/// Where the FMU's log messages go: spdlog, tagged with the instance; the last one kept
/// for the error that ends a run.
struct LogSink {
  std::string instance;
  std::string last;
  void log(int level, const std::string& category, const std::string& message) {
    last = message;
    const std::string line =
        "FMU " + instance + (category.empty() ? "" : " [" + category + "]") + ": " + message;
    if (level >= 3)
      spdlog::error("{}", line);
    else if (level >= 1)
      spdlog::warn("{}", line);
    else
      spdlog::debug("{}", line);
  }
};

void fmi2_log(fmi2ComponentEnvironment environment, fmi2String, fmi2Status status,
              fmi2String category, fmi2String message, ...) {
  char text[2048];
  va_list args;
  va_start(args, message);
  std::vsnprintf(text, sizeof text, message ? message : "", args);
  va_end(args);
  static_cast<LogSink*>(environment)->log(static_cast<int>(status), category ? category : "", text);
}

void fmi3_log(fmi3InstanceEnvironment environment, fmi3Status status, fmi3String category,
              fmi3String message) {
  static_cast<LogSink*>(environment)
      ->log(static_cast<int>(status), category ? category : "", message ? message : "");
}

/// An input's value as the FMU's integer type (FmuError if it is not one).
long long as_integer(const FmuVariable& v, double value) {
  const double lo = v.type == FmuType::uint8 || v.type == FmuType::uint16 ||
                            v.type == FmuType::uint32 || v.type == FmuType::uint64
                        ? 0.0
                        : -9.2e18;
  if (!std::isfinite(value) || value < lo || value > 9.2e18)
    throw FmuError("variable \"" + v.name + "\" (" + to_string(v.type) + ") cannot take " +
                   std::to_string(value));
  return std::llround(value);
}

class Fmi2Instance final : public FmuInstance {
 public:
  Fmi2Instance(std::shared_ptr<FmuBinary> binary, std::shared_ptr<const FmuDescription> d,
               const std::string& name)
      : binary_(std::move(binary)),
        d_(std::move(d)),
        sink_{name, ""},
        callbacks_{&fmi2_log, &std::calloc, &std::free, nullptr, &sink_},
        free_(binary_->function<fmi2FreeInstance_t>("fmi2FreeInstance")),
        terminate_(binary_->function<fmi2Terminate_t>("fmi2Terminate")),
        get_real_(binary_->function<fmi2GetReal_t>("fmi2GetReal")),
        get_integer_(binary_->function<fmi2GetInteger_t>("fmi2GetInteger")),
        get_boolean_(binary_->function<fmi2GetBoolean_t>("fmi2GetBoolean")),
        set_real_(binary_->function<fmi2SetReal_t>("fmi2SetReal")),
        set_integer_(binary_->function<fmi2SetInteger_t>("fmi2SetInteger")),
        set_boolean_(binary_->function<fmi2SetBoolean_t>("fmi2SetBoolean")),
        do_step_(binary_->function<fmi2DoStep_t>("fmi2DoStep")) {
    const std::string resources = "file://" + binary_->dir() + "/resources";
    instance_ = binary_->function<fmi2Instantiate_t>("fmi2Instantiate")(
        name.c_str(), fmi2CoSimulation, d_->token.c_str(), resources.c_str(), &callbacks_,
        fmi2False, fmi2False);
    if (instance_ == nullptr) fail("fmi2Instantiate", fmi2Error);
  }
  ~Fmi2Instance() override {
    if (instance_ == nullptr) return;
    if (healthy_) terminate_(instance_);
    free_(instance_);
  }

  void initialize(const std::vector<FmuStartValue>& parameters) {
    check("fmi2SetupExperiment", binary_->function<fmi2SetupExperiment_t>("fmi2SetupExperiment")(
                                     instance_, fmi2False, 0.0, 0.0, fmi2False, 0.0));
    for (const FmuStartValue& p : parameters) set({p.variable}, {p.value});
    check("fmi2EnterInitializationMode", binary_->function<fmi2EnterInitializationMode_t>(
                                             "fmi2EnterInitializationMode")(instance_));
    check("fmi2ExitInitializationMode",
          binary_->function<fmi2ExitInitializationMode_t>("fmi2ExitInitializationMode")(instance_));
  }

  void set(const std::vector<const FmuVariable*>& variables,
           const std::vector<double>& values) override {
    for (std::size_t i = 0; i < variables.size(); ++i) {
      const FmuVariable& v = *variables[i];
      const fmi2ValueReference vr = v.value_reference;
      if (v.type == FmuType::float64) {
        check("fmi2SetReal", set_real_(instance_, &vr, 1, &values[i]));
      } else if (v.type == FmuType::boolean) {
        const fmi2Boolean b = values[i] != 0.0 ? fmi2True : fmi2False;
        check("fmi2SetBoolean", set_boolean_(instance_, &vr, 1, &b));
      } else {
        const long long n = as_integer(v, values[i]);
        if (n < std::numeric_limits<fmi2Integer>::min() ||
            n > std::numeric_limits<fmi2Integer>::max())
          throw FmuError("variable \"" + v.name + "\" (Integer) cannot take " + std::to_string(n));
        const fmi2Integer k = static_cast<fmi2Integer>(n);
        check("fmi2SetInteger", set_integer_(instance_, &vr, 1, &k));
      }
    }
  }

  void get(const std::vector<const FmuVariable*>& variables, std::vector<double>& values) override {
    values.resize(variables.size());
    for (std::size_t i = 0; i < variables.size(); ++i) {
      const FmuVariable& v = *variables[i];
      const fmi2ValueReference vr = v.value_reference;
      if (v.type == FmuType::float64) {
        check("fmi2GetReal", get_real_(instance_, &vr, 1, &values[i]));
      } else if (v.type == FmuType::boolean) {
        fmi2Boolean b = fmi2False;
        check("fmi2GetBoolean", get_boolean_(instance_, &vr, 1, &b));
        values[i] = b != fmi2False ? 1.0 : 0.0;
      } else {
        fmi2Integer k = 0;
        check("fmi2GetInteger", get_integer_(instance_, &vr, 1, &k));
        values[i] = static_cast<double>(k);
      }
    }
  }

  void do_step(double time_s, double step_s) override {
    check("fmi2DoStep", do_step_(instance_, time_s, step_s, fmi2True));
  }

  std::string last_message() const override { return sink_.last; }

 private:
  void check(const char* call, fmi2Status status) {
    if (status == fmi2OK || status == fmi2Warning) return;
    fail(call, status);
  }
  [[noreturn]] void fail(const char* call, fmi2Status status) {
    static const char* const kNames[] = {"OK", "Warning", "Discard", "Error", "Fatal", "Pending"};
    healthy_ = false;
    const int s = static_cast<int>(status);
    throw FmuError(std::string(call) + " returned " + (s >= 0 && s <= 5 ? kNames[s] : "?") +
                   (sink_.last.empty() ? "" : " (the FMU's last message: " + sink_.last + ")"));
  }

  std::shared_ptr<FmuBinary> binary_;
  std::shared_ptr<const FmuDescription> d_;
  LogSink sink_;
  const fmi2CallbackFunctions callbacks_;  // the FMU may keep a pointer to it
  fmi2FreeInstance_t* free_;
  fmi2Terminate_t* terminate_;
  fmi2GetReal_t* get_real_;
  fmi2GetInteger_t* get_integer_;
  fmi2GetBoolean_t* get_boolean_;
  fmi2SetReal_t* set_real_;
  fmi2SetInteger_t* set_integer_;
  fmi2SetBoolean_t* set_boolean_;
  fmi2DoStep_t* do_step_;
  fmi2Component instance_ = nullptr;
  bool healthy_ = true;  // terminate only an instance that never failed
};

/// FMI 3.0's getters and setters of one type.
template <class T>
struct Fmi3Access {
  using Get = fmi3Status(fmi3Instance, const fmi3ValueReference[], size_t, T[], size_t);
  using Set = fmi3Status(fmi3Instance, const fmi3ValueReference[], size_t, const T[], size_t);
  Get* get = nullptr;
  Set* set = nullptr;
};

class Fmi3Instance final : public FmuInstance {
 public:
  Fmi3Instance(std::shared_ptr<FmuBinary> binary, std::shared_ptr<const FmuDescription> d,
               const std::string& name)
      : binary_(std::move(binary)), d_(std::move(d)), sink_{name, ""} {
    free_ = binary_->function<fmi3FreeInstance_t>("fmi3FreeInstance");
    terminate_ = binary_->function<fmi3Terminate_t>("fmi3Terminate");
    do_step_ = binary_->function<fmi3DoStep_t>("fmi3DoStep");
    // Only the accessors of the types the FMU uses must exist.
    for (const FmuVariable& v : d_->variables) bind(v.type);
    const std::string resources = binary_->dir() + "/resources/";
    instance_ = binary_->function<fmi3InstantiateCoSimulation_t>("fmi3InstantiateCoSimulation")(
        name.c_str(), d_->token.c_str(), resources.c_str(), fmi3False, fmi3False,
        fmi3False /* event mode */, fmi3False /* early return */, nullptr, 0, &sink_, &fmi3_log,
        nullptr);
    if (instance_ == nullptr) fail("fmi3InstantiateCoSimulation", fmi3Error);
  }
  ~Fmi3Instance() override {
    if (instance_ == nullptr) return;
    if (healthy_) terminate_(instance_);
    free_(instance_);
  }

  void initialize(const std::vector<FmuStartValue>& parameters) {
    for (const FmuStartValue& p : parameters) set({p.variable}, {p.value});
    check("fmi3EnterInitializationMode",
          binary_->function<fmi3EnterInitializationMode_t>("fmi3EnterInitializationMode")(
              instance_, fmi3False, 0.0, 0.0, fmi3False, 0.0));
    check("fmi3ExitInitializationMode",
          binary_->function<fmi3ExitInitializationMode_t>("fmi3ExitInitializationMode")(instance_));
  }

  void set(const std::vector<const FmuVariable*>& variables,
           const std::vector<double>& values) override {
    for (std::size_t i = 0; i < variables.size(); ++i) {
      const FmuVariable& v = *variables[i];
      const double x = values[i];
      switch (v.type) {
        case FmuType::float64:
          put(float64_, v, x);
          break;
        case FmuType::float32:
          put(float32_, v, static_cast<fmi3Float32>(x));
          break;
        case FmuType::boolean:
          put(boolean_, v, static_cast<fmi3Boolean>(x != 0.0));
          break;
        case FmuType::int8:
          put(int8_, v, narrow<fmi3Int8>(v, x));
          break;
        case FmuType::uint8:
          put(uint8_, v, narrow<fmi3UInt8>(v, x));
          break;
        case FmuType::int16:
          put(int16_, v, narrow<fmi3Int16>(v, x));
          break;
        case FmuType::uint16:
          put(uint16_, v, narrow<fmi3UInt16>(v, x));
          break;
        case FmuType::int32:
          put(int32_, v, narrow<fmi3Int32>(v, x));
          break;
        case FmuType::uint32:
          put(uint32_, v, narrow<fmi3UInt32>(v, x));
          break;
        case FmuType::int64:
          put(int64_, v, narrow<fmi3Int64>(v, x));
          break;
        case FmuType::uint64:
          put(uint64_, v, narrow<fmi3UInt64>(v, x));
          break;
      }
    }
  }

  void get(const std::vector<const FmuVariable*>& variables, std::vector<double>& values) override {
    values.resize(variables.size());
    for (std::size_t i = 0; i < variables.size(); ++i) {
      const FmuVariable& v = *variables[i];
      switch (v.type) {
        case FmuType::float64:
          values[i] = take(float64_, v);
          break;
        case FmuType::float32:
          values[i] = static_cast<double>(take(float32_, v));
          break;
        case FmuType::boolean:
          values[i] = take(boolean_, v) ? 1.0 : 0.0;
          break;
        case FmuType::int8:
          values[i] = take(int8_, v);
          break;
        case FmuType::uint8:
          values[i] = take(uint8_, v);
          break;
        case FmuType::int16:
          values[i] = take(int16_, v);
          break;
        case FmuType::uint16:
          values[i] = take(uint16_, v);
          break;
        case FmuType::int32:
          values[i] = take(int32_, v);
          break;
        case FmuType::uint32:
          values[i] = take(uint32_, v);
          break;
        case FmuType::int64:
          values[i] = static_cast<double>(take(int64_, v));
          break;
        case FmuType::uint64:
          values[i] = static_cast<double>(take(uint64_, v));
          break;
      }
    }
  }

  void do_step(double time_s, double step_s) override {
    fmi3Boolean event_needed = fmi3False;
    fmi3Boolean terminate = fmi3False;
    fmi3Boolean early = fmi3False;
    fmi3Float64 last_time = 0.0;
    check("fmi3DoStep", do_step_(instance_, time_s, step_s, fmi3True, &event_needed, &terminate,
                                 &early, &last_time));
    if (terminate)
      throw FmuError("fmi3DoStep asked to terminate the simulation" +
                     (sink_.last.empty() ? "" : " (the FMU's last message: " + sink_.last + ")"));
  }

  std::string last_message() const override { return sink_.last; }

 private:
  template <class T>
  static T narrow(const FmuVariable& v, double x) {
    const long long n = as_integer(v, x);
    if (static_cast<long double>(n) < static_cast<long double>(std::numeric_limits<T>::min()) ||
        static_cast<long double>(n) > static_cast<long double>(std::numeric_limits<T>::max()))
      throw FmuError("variable \"" + v.name + "\" (" + to_string(v.type) + ") cannot take " +
                     std::to_string(n));
    return static_cast<T>(n);
  }
  template <class T>
  void put(const Fmi3Access<T>& a, const FmuVariable& v, T x) {
    const fmi3ValueReference vr = v.value_reference;
    check("fmi3Set", a.set(instance_, &vr, 1, &x, 1));
  }
  template <class T>
  T take(const Fmi3Access<T>& a, const FmuVariable& v) {
    const fmi3ValueReference vr = v.value_reference;
    T x{};
    check("fmi3Get", a.get(instance_, &vr, 1, &x, 1));
    return x;
  }
  template <class T>
  void bind_access(Fmi3Access<T>& a, const std::string& type) {
    if (a.get != nullptr) return;
    a.get = binary_->function<typename Fmi3Access<T>::Get>(("fmi3Get" + type).c_str());
    a.set = binary_->function<typename Fmi3Access<T>::Set>(("fmi3Set" + type).c_str());
  }
  void bind(FmuType type) {
    const std::string name = to_string(type);
    switch (type) {
      case FmuType::float64:
        bind_access(float64_, name);
        break;
      case FmuType::float32:
        bind_access(float32_, name);
        break;
      case FmuType::boolean:
        bind_access(boolean_, name);
        break;
      case FmuType::int8:
        bind_access(int8_, name);
        break;
      case FmuType::uint8:
        bind_access(uint8_, name);
        break;
      case FmuType::int16:
        bind_access(int16_, name);
        break;
      case FmuType::uint16:
        bind_access(uint16_, name);
        break;
      case FmuType::int32:
        bind_access(int32_, name);
        break;
      case FmuType::uint32:
        bind_access(uint32_, name);
        break;
      case FmuType::int64:
        bind_access(int64_, name);
        break;
      case FmuType::uint64:
        bind_access(uint64_, name);
        break;
    }
  }
  void check(const char* call, fmi3Status status) {
    if (status == fmi3OK || status == fmi3Warning) return;
    fail(call, status);
  }
  [[noreturn]] void fail(const char* call, fmi3Status status) {
    static const char* const kNames[] = {"OK", "Warning", "Discard", "Error", "Fatal"};
    healthy_ = false;
    const int s = static_cast<int>(status);
    throw FmuError(std::string(call) + " returned " + (s >= 0 && s <= 4 ? kNames[s] : "?") +
                   (sink_.last.empty() ? "" : " (the FMU's last message: " + sink_.last + ")"));
  }

  std::shared_ptr<FmuBinary> binary_;
  std::shared_ptr<const FmuDescription> d_;
  LogSink sink_;
  fmi3FreeInstance_t* free_ = nullptr;
  fmi3Terminate_t* terminate_ = nullptr;
  fmi3DoStep_t* do_step_ = nullptr;
  Fmi3Access<fmi3Float64> float64_;
  Fmi3Access<fmi3Float32> float32_;
  Fmi3Access<fmi3Boolean> boolean_;
  Fmi3Access<fmi3Int8> int8_;
  Fmi3Access<fmi3UInt8> uint8_;
  Fmi3Access<fmi3Int16> int16_;
  Fmi3Access<fmi3UInt16> uint16_;
  Fmi3Access<fmi3Int32> int32_;
  Fmi3Access<fmi3UInt32> uint32_;
  Fmi3Access<fmi3Int64> int64_;
  Fmi3Access<fmi3UInt64> uint64_;
  fmi3Instance instance_ = nullptr;
  bool healthy_ = true;
};

}  // namespace

std::unique_ptr<FmuInstance> FmuInstance::open(const std::string& fmu_path,
                                               std::shared_ptr<const FmuDescription> description,
                                               const std::string& instance_name,
                                               const std::vector<FmuStartValue>& parameters) {
  std::shared_ptr<FmuBinary> binary = binary_for(fmu_path, *description);
  if (description->fmi_major == 2) {
    auto instance = std::make_unique<Fmi2Instance>(std::move(binary), description, instance_name);
    instance->initialize(parameters);
    return instance;
  }
  auto instance = std::make_unique<Fmi3Instance>(std::move(binary), description, instance_name);
  instance->initialize(parameters);
  return instance;
}

}  // namespace cosim
