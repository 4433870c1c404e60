#include "engine/Log.h"

#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>

#include <memory>

namespace hfdib {

spdlog::logger& logger() {
  static std::shared_ptr<spdlog::logger> log = [] {
    auto console = std::make_shared<spdlog::sinks::stderr_color_sink_mt>();
    auto l = std::make_shared<spdlog::logger>("hfdib", console);
    l->set_pattern("[%H:%M:%S] %^%l%$ %v");
    l->set_level(spdlog::level::info);
    l->flush_on(spdlog::level::info);
    return l;
  }();
  return *log;
}

void attachLogFile(const std::string& path) {
  auto file = std::make_shared<spdlog::sinks::basic_file_sink_mt>(path, true);
  file->set_pattern("[%Y-%m-%d %H:%M:%S.%e] %l %v");
  logger().sinks().push_back(file);
}

void setVerbosity(const std::string& level) {
  if (level == "quiet") logger().set_level(spdlog::level::warn);
  else if (level == "debug") logger().set_level(spdlog::level::debug);
  else logger().set_level(spdlog::level::info);
}

}  // namespace hfdib
