#pragma once
/// How participants discover each other, chosen by the environment for every swarmtwin program:
///   SWARMTWIN_DISCOVERY unset, "" or "simple"  simple discovery (the profile file's default
///                                              participant profile, unicast initial peers)
///   SWARMTWIN_DISCOVERY=ds                     a client of Fast DDS's Discovery Server: the
///                                              participant profile swarmtwin_ds_client
///   SWARMTWIN_DISCOVERY=NAME                   the participant profile NAME
/// With a Discovery Server profile and no $SWARMTWIN_DDS_PROFILE, the file is
/// config/dds/fastdds-discovery-server.xml (servers on 127.0.0.1:11811 and :11812). Cyclone DDS does
/// not implement the Discovery Server; Fast DDS 2.9.1 has no secure one (2.10+).

#include <optional>
#include <string>

namespace swarmtwin::dds {

/// The profile name SWARMTWIN_DISCOVERY asks for; nullopt for simple discovery.
std::optional<std::string> DiscoveryProfileName();

/// The participant profile a participant uses: `requested` unless it is the default
/// "swarmtwin_participant" and SWARMTWIN_DISCOVERY names another.
/// @throws swarmtwin::Error (kInvalidArgument) if SWARMTWIN_DISCOVERY asks for a Discovery Server
/// profile while DDS Security is on (Fast DDS 2.9.1 has no secure Discovery Server).
std::string ResolveParticipantProfile(const std::string& requested, bool secure);

}  // namespace swarmtwin::dds
