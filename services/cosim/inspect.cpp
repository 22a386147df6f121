#include "cosim/inspect.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "cosim/dds.hpp"
#include "cosim/host.hpp"
#include "cosim/recording.hpp"
#include "cosim/replay.hpp"

namespace cosim {
namespace {

int report(const std::exception& e, int code) {
  std::cerr << e.what() << "\n";
  return code;
}

/// Runs `body`, turning an unreadable recording or bad option into one line and exit 2.
int guarded(const std::function<int()>& body) {
  try {
    return body();
  } catch (const RecordingError& e) {
    return report(e, kExitUsage);
  } catch (const std::invalid_argument& e) {
    return report(e, kExitUsage);
  } catch (const std::exception& e) {
    return report(e, kExitFailed);
  }
}

std::string seconds_text(long long ns) {
  std::ostringstream out;
  out << static_cast<double>(ns) / 1e9 << " s";
  return out.str();
}

std::string exact(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

void write_csv_cell(std::ostream& out, const CellValue& value) {
  if (const auto* d = std::get_if<double>(&value)) {
    out << exact(*d);
  } else if (const auto* i = std::get_if<std::int64_t>(&value)) {
    out << *i;
  } else {
    const std::string& text = std::get<std::string>(value);
    const bool quote = text.find_first_of(",\"\n") != std::string::npos;
    if (!quote) {
      out << text;
      return;
    }
    out << '"';
    for (char c : text) out << (c == '"' ? "\"\"" : std::string(1, c));
    out << '"';
  }
}

nlohmann::ordered_json json_cell(const CellValue& value) {
  if (const auto* d = std::get_if<double>(&value)) return *d;
  if (const auto* i = std::get_if<std::int64_t>(&value)) return *i;
  return std::get<std::string>(value);
}

}  // namespace

int print_recording_info(const std::string& db_path) {
  return guarded([&] {
    const Recording recording(db_path);
    std::cout << recording.path() << "\n";
    std::cout << "  scenario      " << recording.metadata("scenario") << " ("
              << recording.metadata("scenario_file") << ")\n";
    std::cout << "  mode          " << recording.metadata("mode") << ", outcome "
              << recording.metadata("outcome") << "\n";
    std::cout << "  written by    cosim " << recording.metadata("tool_version")
              << ", recording schema " << recording.metadata("schema_version") << "\n";
    long long first_ns = -1, last_ns = -1;
    for (const TopicInfo& t : recording.topics()) {
      const TableStats s = recording.stats(t.topic);
      if (s.rows == 0) continue;
      first_ns = first_ns < 0 ? s.first_time_ns : std::min(first_ns, s.first_time_ns);
      last_ns = std::max(last_ns, s.last_time_ns);
    }
    std::cout << "  sim time      " << seconds_text(std::max(first_ns, 0LL)) << " to "
              << seconds_text(std::max(last_ns, 0LL)) << "\n";
    const TableStats vehicle = recording.stats("vehicle_state");
    // One vehicle_state sample per vehicle and step.
    const long long steps = vehicle.rows > 0 ? vehicle.last_step - vehicle.first_step + 1 : 0;
    std::cout << "  steps         " << steps << " (" << vehicle.first_step << " to "
              << vehicle.last_step << "): " << vehicle.rows << " vehicle_state samples of "
              << (steps > 0 ? vehicle.rows / steps : 0) << " vehicle(s)\n";
    std::cout << "  participants  " << recording.metadata("participants") << "\n\n";
    std::cout << "  " << std::left << std::setw(20) << "topic" << std::setw(26) << "type"
              << std::right << std::setw(9) << "samples" << std::setw(8) << "first" << std::setw(8)
              << "last"
              << "  " << std::left << std::setw(12) << "writer"
              << "period\n";
    for (const TopicInfo& t : recording.topics()) {
      const TableStats s = recording.stats(t.topic);
      std::cout << "  " << std::left << std::setw(20) << t.topic << std::setw(26) << t.type_name
                << std::right << std::setw(9) << s.rows << std::setw(8) << s.first_step
                << std::setw(8) << s.last_step << "  " << std::left << std::setw(12) << t.writer
                << static_cast<double>(t.period_ns) / 1e6 << " ms\n";
    }
    return kExitOk;
  });
}

int export_topic(const ExportOptions& options) {
  return guarded([&] {
    if (options.format != "csv" && options.format != "json") {
      throw std::invalid_argument("--format: '" + options.format + "' (use csv or json)");
    }
    const Recording recording(options.db_path);
    const std::vector<std::string> columns = recording.columns(options.topic);
    std::ofstream file;
    const bool to_stdout = options.out_path.empty() || options.out_path == "-";
    if (!to_stdout) {
      file.open(options.out_path);
      if (!file) throw std::invalid_argument(options.out_path + ": cannot write");
    }
    std::ostream& out = to_stdout ? std::cout : file;
    if (options.format == "csv") {
      for (std::size_t c = 0; c < columns.size(); ++c) out << (c ? "," : "") << columns[c];
      out << "\n";
    }
    recording.for_each_row(options.topic, [&](const std::vector<CellValue>& row) {
      if (options.format == "csv") {
        for (std::size_t c = 0; c < row.size(); ++c) {
          if (c) out << ',';
          write_csv_cell(out, row[c]);
        }
        out << "\n";
      } else {
        nlohmann::ordered_json line = nlohmann::ordered_json::object();
        for (std::size_t c = 0; c < row.size(); ++c) line[columns[c]] = json_cell(row[c]);
        out << line.dump() << "\n";
      }
    });
    out.flush();
    if (!out) throw std::runtime_error("export: write failed");
    return kExitOk;
  });
}

namespace {

/// The recorded samples of one topic, published through a DDS writer in time order.
class TopicPlayer {
 public:
  virtual ~TopicPlayer() = default;
  virtual bool done() const = 0;
  virtual SimTimeNs next_time_ns() const = 0;
  /// Publishes the next sample, or with batched samples every sample of the next instant
  /// (up to kBatchItems); returns how many.
  virtual std::size_t publish_next() = 0;
  virtual WriterBase& writer() = 0;
};

template <class T>
class TypedPlayer final : public TopicPlayer {
 public:
  using Batch = typename TopicTraits<T>::Batch;
  TypedPlayer(const std::string& topic, const Recording& recording, DdsParticipant& dds,
              bool batched) {
    if (batched) {
      batches_ = dds.writer<Batch>(QosKind::step_batch, batch_topic_name(topic));
    } else {
      samples_writer_ = dds.writer<T>(QosKind::step_data, topic);
    }
    for_each_recorded<T>(recording, [&](const T& s) { samples_.push_back(s); }, topic);
  }
  bool done() const override { return next_ >= samples_.size(); }
  SimTimeNs next_time_ns() const override { return samples_[next_].sim_time_ns(); }
  std::size_t publish_next() override {
    if (samples_writer_ != nullptr) {
      samples_writer_->write(samples_[next_++]);
      return 1;
    }
    batch_.items().clear();
    const SimTimeNs instant = next_time_ns();
    while (!done() && next_time_ns() == instant && batch_.items().size() < kBatchItems)
      batch_.items().push_back(samples_[next_++]);
    batches_->write(batch_);
    return batch_.items().size();
  }
  WriterBase& writer() override {
    if (samples_writer_ != nullptr) return *samples_writer_;
    return *batches_;
  }

 private:
  std::unique_ptr<DdsWriter<T>> samples_writer_;
  std::unique_ptr<DdsWriter<Batch>> batches_;  ///< network.samples: batched
  Batch batch_;
  std::vector<T> samples_;
  std::size_t next_ = 0;
};

/// A component's SignalSample topic: each row's port columns as `values`, in column order;
/// one sample per vehicle in either sample layout (SignalSample has no batches).
class SignalPlayer final : public TopicPlayer {
 public:
  SignalPlayer(const std::string& topic, const Recording& recording, DdsParticipant& dds)
      : writer_(dds.writer<SignalSample>(QosKind::step_data, topic)) {
    const std::vector<std::string> columns = recording.columns(topic);
    recording.for_each_row(topic, [&](const std::vector<CellValue>& row) {
      SignalSample s;
      for (std::size_t c = 0; c < columns.size(); ++c) {
        if (columns[c] == "step") {
          s.step(static_cast<std::uint64_t>(std::get<std::int64_t>(row[c])));
        } else if (columns[c] == "sim_time_ns") {
          s.sim_time_ns(std::get<std::int64_t>(row[c]));
        } else if (columns[c] == "vehicle_id") {
          s.vehicle_id(std::get<std::string>(row[c]));
        } else {
          s.values().push_back(std::get<double>(row[c]));
        }
      }
      samples_.push_back(std::move(s));
    });
  }
  bool done() const override { return next_ >= samples_.size(); }
  SimTimeNs next_time_ns() const override { return samples_[next_].sim_time_ns(); }
  std::size_t publish_next() override {
    writer_->write(samples_[next_++]);
    return 1;
  }
  WriterBase& writer() override { return *writer_; }

 private:
  std::unique_ptr<DdsWriter<SignalSample>> writer_;
  std::vector<SignalSample> samples_;
  std::size_t next_ = 0;
};

/// The player of a recorded topic, by the type it was recorded with.
std::unique_ptr<TopicPlayer> make_player(const std::string& topic, const Recording& recording,
                                         DdsParticipant& dds, bool batched) {
  const std::string type = recording.topic(topic).type_name;  // names the recorded topics
  std::unique_ptr<TopicPlayer> player;
  const auto typed = [&](auto sample) {
    player = std::make_unique<TypedPlayer<decltype(sample)>>(topic, recording, dds, batched);
  };
  if (with_step_type(type, typed)) return player;
  if (type == TopicTraits<SignalSample>::type_name)
    return std::make_unique<SignalPlayer>(topic, recording, dds);
  throw std::invalid_argument("--topics: cannot replay '" + topic + "' of type " + type);
}

}  // namespace

int replay_to_domain(const ReplayOptions& options) {
  return guarded([&] {
    const Recording recording(options.db_path);
    std::vector<std::string> topics = options.topics;
    if (topics.empty()) {
      for (const TopicInfo& t : recording.topics()) topics.push_back(t.topic);
    }
    DdsParticipant dds(options.domain_id, "cosim-replay", options.network, options.security);
    std::vector<std::unique_ptr<TopicPlayer>> players;
    for (const std::string& topic : topics)
      players.push_back(make_player(topic, recording, dds, options.network.batched()));

    using Clock = std::chrono::steady_clock;
    const auto wait_until =
        Clock::now() + std::chrono::duration<double>(options.wait_for_readers_s);
    for (auto& p : players) {
      while (p->writer().matched_readers() == 0 && Clock::now() < wait_until) {
        std::this_thread::sleep_for(std::chrono::milliseconds(10));  // discovery, not a sync
      }
      if (p->writer().matched_readers() == 0) {
        spdlog::warn("no reader of {} in domain {}; publishing anyway", p->writer().topic(),
                     options.domain_id);
      }
    }
    const auto start = Clock::now();
    std::size_t published = 0;
    while (!interrupt_requested()) {
      TopicPlayer* next = nullptr;
      for (auto& p : players) {
        if (!p->done() && (next == nullptr || p->next_time_ns() < next->next_time_ns()))
          next = p.get();
      }
      if (next == nullptr) break;
      if (options.realtime_factor > 0.0) {
        std::this_thread::sleep_until(
            start + std::chrono::nanoseconds(static_cast<long long>(
                        static_cast<double>(next->next_time_ns()) / options.realtime_factor)));
      }
      published += next->publish_next();
    }
    for (auto& p : players) p->writer().wait_for_acknowledgments(std::chrono::seconds(5));
    std::cout << "published " << published << " samples of " << topics.size()
              << " topic(s) into domain " << options.domain_id << "\n";
    return interrupt_requested() ? kExitInterrupted : kExitOk;
  });
}

}  // namespace cosim
