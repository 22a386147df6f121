#include "cosim/logging.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <stdexcept>

namespace cosim {

void setup_logging(const std::string& role, const std::string& name, const std::string& level) {
  const spdlog::level::level_enum parsed = spdlog::level::from_str(level);
  if (parsed == spdlog::level::off && level != "off") {
    throw std::invalid_argument("--log-level: unknown level '" + level + "' (use " + kLogLevels +
                                ")");
  }
  auto logger = spdlog::stderr_color_mt(role + "/" + name);
  logger->set_pattern("[%H:%M:%S.%e] [%^%l%$] [" + role + "/" + name + "] %v");
  logger->set_level(parsed);
  logger->flush_on(spdlog::level::warn);
  spdlog::set_default_logger(logger);
}

}  // namespace cosim
