#pragma once
/// The Fast DDS side of the interop matrix: JSON of every generated C++ wire type in exactly the
/// form swarmtwin-cyclone prints (clients/cyclone/wire_json.c: IDL member names, enums as their
/// integer value, arrays and sequences as JSON arrays), and seeded test samples of every type.

#include "services/dds/topic_traits.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <random>

namespace swarmtwin::interop {

nlohmann::json ToJson(const msg::Vec3& v);
nlohmann::json ToJson(const msg::SurfacePoint& p);
nlohmann::json ToJson(const msg::SurfaceRect& r);
nlohmann::json ToJson(const msg::RobotState& s);
nlohmann::json ToJson(const msg::VibrationSample& s);
nlohmann::json ToJson(const msg::VibrationSampleBatch& b);
nlohmann::json ToJson(const msg::SourceReport& r);
nlohmann::json ToJson(const msg::NicheMessage& m);
nlohmann::json ToJson(const msg::ConfirmedSource& s);
nlohmann::json ToJson(const msg::MissionStatus& s);
nlohmann::json ToJson(const msg::CoverageTile& t);
nlohmann::json ToJson(const msg::MissionCommand& c);
nlohmann::json ToJson(const msg::QueryRequest& r);
nlohmann::json ToJson(const msg::RegionCoverage& r);
nlohmann::json ToJson(const msg::QueryReply& r);

/// Builds test sample `index` of T from rng: every member random, the identity member
/// (IdentityOf<T>) = index + 1, sequences and strings empty for index 0, at their IDL bound for
/// index 1, of random length otherwise. The same rng state gives the same sample.
template <typename T>
T MakeSample(std::mt19937_64& rng, std::uint32_t index);

/// The member that tells the test samples of T apart (the key, or a per-sample counter on keyless
/// topics): samples are matched by it, since readers may deliver instances in any order.
template <typename T>
const char* IdentityOf();

}  // namespace swarmtwin::interop
