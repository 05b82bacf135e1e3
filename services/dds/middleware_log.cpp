#include "services/dds/middleware_log.hpp"

#include <fastdds/dds/log/Log.hpp>

#include <atomic>
#include <cstring>
#include <memory>
#include <mutex>

namespace swarmtwin::dds {
namespace {

std::atomic<std::uint64_t> oversized{0};

class DropCounter final : public eprosima::fastdds::dds::LogConsumer {
 public:
  void Consume(const eprosima::fastdds::dds::Log::Entry& entry) override {
    const char* category = entry.context.category;
    if (category != nullptr && std::strcmp(category, "RTPS_READER_HISTORY") == 0 &&
        entry.message.find("larger than the history payload size") != std::string::npos) {
      ++oversized;
    }
  }
};

}  // namespace

void CountMiddlewareDrops() {
  static std::once_flag once;
  std::call_once(once, [] {
    eprosima::fastdds::dds::Log::RegisterConsumer(std::make_unique<DropCounter>());
  });
}

std::uint64_t OversizedSamplesDropped() { return oversized.load(); }

}  // namespace swarmtwin::dds
