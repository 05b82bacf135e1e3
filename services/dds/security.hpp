#pragma once
/// DDS Security (OMG DDS Security 1.1 builtin plugins of Fast DDS: PKI-DH authentication,
/// Access-Permissions access control, AES-GCM-GMAC cryptography) for one participant, from the
/// files of one identity in a mission PKI made by scripts/make-pki:
///   DIR/identity_ca.pem, DIR/permissions_ca.pem, DIR/governance.p7s,
///   DIR/<identity>/cert.pem, DIR/<identity>/key.pem, DIR/<identity>/permissions.p7s
/// where <identity> is twin, robot-N, operator-K or monitor-K. Security is on when a program is
/// given a PKI directory (`--security DIR`, else $SWARMTWIN_SECURITY_DIR). See SECURITY.md.

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include <filesystem>
#include <optional>
#include <string>

namespace swarmtwin::dds {

/// The files of one identity.
struct SecurityFiles {
  std::filesystem::path identity_ca;
  std::filesystem::path certificate;
  std::filesystem::path private_key;
  std::filesystem::path permissions_ca;
  std::filesystem::path governance;
  std::filesystem::path permissions;

  /// The layout of scripts/make-pki for `identity` in `dir`.
  static SecurityFiles InPki(const std::filesystem::path& dir, const std::string& identity);
};

/// The PKI directory: `flag` if not empty, else $SWARMTWIN_SECURITY_DIR if set and not empty,
/// else nullopt (security off).
std::optional<std::filesystem::path> SecurityDir(const std::string& flag = {});

/// The identity: `given` if not empty, else $SWARMTWIN_SECURITY_IDENTITY.
/// @throws swarmtwin::Error (kInvalidArgument) if both are empty.
std::string SecurityIdentity(const std::string& given);

/// Checks, before Fast DDS does (whose own errors do not name the file), that every file exists,
/// that the certificate chains to the identity CA and is valid now, that the private key belongs
/// to the certificate, and that governance and permissions carry a valid S/MIME signature of the
/// permissions CA.
/// @throws swarmtwin::Error (kNotFound) naming a missing file, (kInvalidArgument) naming the file
/// that is not valid and why.
void VerifySecurityFiles(const SecurityFiles& files);

/// Adds the properties that select the three builtin plugins and point them at `files`.
void ApplySecurity(const SecurityFiles& files, eprosima::fastdds::dds::DomainParticipantQos& qos);

}  // namespace swarmtwin::dds
