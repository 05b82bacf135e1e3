#pragma once
/// Strong integer ids: a RobotId cannot be passed where a SourceId is expected.

#include <compare>
#include <cstdint>
#include <functional>

namespace swarmtwin {

template <typename Tag, typename Rep = std::uint32_t>
class Id {
 public:
  constexpr Id() = default;
  constexpr explicit Id(Rep value) : value_(value) {}
  constexpr Rep value() const { return value_; }
  constexpr auto operator<=>(const Id&) const = default;

 private:
  Rep value_{};
};

using RobotId = Id<struct RobotTag>;
using SourceId = Id<struct SourceTag>;
using MissionId = Id<struct MissionTag>;

}  // namespace swarmtwin

template <typename Tag, typename Rep>
struct std::hash<swarmtwin::Id<Tag, Rep>> {
  std::size_t operator()(const swarmtwin::Id<Tag, Rep>& id) const noexcept {
    return std::hash<Rep>{}(id.value());
  }
};
