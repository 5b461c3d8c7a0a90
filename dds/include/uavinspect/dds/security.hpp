#pragma once
/// @file security.hpp DDS Security for the runtime (docs/security.md): the fleet directory that
/// keys_init() makes with OpenSSL (one CA, one identity per process, the signed governance and
/// permissions documents), the check every process runs on its identity before it joins, and
/// the names that bind an identity to the partition it may write into.
///
/// A fleet directory DIR holds
///   ca.pem, ca.key               the fleet CA (identity and permissions CA); ca.key signs only
///   governance.xml, .p7s         the domain rules (signed): authentication required, discovery,
///                                liveliness and every topic encrypted, access control on
///   <name>/cert.pem, key.pem     one identity per process: uav-0 .. uav-<N-1>, world, launcher
///   <name>/permissions.xml, .p7s what <name> may publish and subscribe, in which partitions
/// Private keys are written with mode 0600 and refused when group or others may read them.
#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace uavinspect::runtime {

/// The identity (certificate common name and write partition) of agent `id`: "uav-<id>".
std::string uav_identity(int id);
inline constexpr const char* kWorldIdentity = "world";
inline constexpr const char* kLauncherIdentity = "launcher";
/// The agent id of an identity "uav-<id>" (no sign, no leading zero), -1 for "world",
/// std::nullopt for anything else.
std::optional<int> identity_speaker(const std::string& identity);

/// The files one identity needs, inside the fleet directory.
struct IdentityFiles {
  std::filesystem::path ca;           ///< DIR/ca.pem
  std::filesystem::path certificate;  ///< DIR/<name>/cert.pem
  std::filesystem::path private_key;  ///< DIR/<name>/key.pem (mode 0600)
  std::filesystem::path governance;   ///< DIR/governance.p7s
  std::filesystem::path permissions;  ///< DIR/<name>/permissions.p7s
};
IdentityFiles identity_files(const std::filesystem::path& dir, const std::string& name);

/// Checks, at `now`, that `name` can join a secured mission from `dir`: every file is there;
/// no private key of DIR (the identity's, the CA's) can be read by group or others; the
/// certificate is issued by DIR's CA, valid at `now` and matches the private key; governance and
/// permissions are signed by the CA, and the permissions grant `name`'s certificate subject and
/// are valid at `now`. Throws InputError naming the file and what was expected (so that a
/// process refuses to start with exit code 2 instead of failing inside Fast DDS).
void check_identity(const std::filesystem::path& dir, const std::string& name,
                    std::chrono::system_clock::time_point now = std::chrono::system_clock::now());

/// The identities of a fleet of `agents` agents: world, launcher, uav-0 .. uav-<agents-1>.
std::vector<std::string> fleet_identities(int agents);
/// check_identity() for every identity of a run of `agents` agents (world, launcher, uav-0 ..):
/// the launcher's check before it starts anything.
void check_fleet(const std::filesystem::path& dir, int agents);

/// `uavinspect keys init DIR --agents N [--force] [--days D]`.
struct KeysOptions {
  std::filesystem::path dir;
  int agents = 0;      ///< identities uav-0 .. uav-<agents-1> (1..256)
  bool force = false;  ///< replace the whole fleet (a new CA: rotation)
  int days = 365;      ///< validity of the certificates and the permissions, from valid_from
  /// Start of the validity; empty: now minus one hour (clock skew between hosts).
  std::optional<std::chrono::system_clock::time_point> valid_from;
};

struct KeysReport {
  std::vector<std::string> created;  ///< files written, relative to DIR (empty: up to date)
};

/// Makes (or completes) the fleet directory. Idempotent: on a directory that already holds a
/// valid fleet it writes nothing; identities missing from a valid fleet (a larger --agents) are
/// added with the existing CA. Without `force` it refuses (InputError naming the file) to touch
/// a directory whose files are not a valid fleet (expired, foreign, tampered, partial); with
/// `force` it replaces every fleet file with a new CA and new identities. Other files in DIR
/// are left alone.
KeysReport keys_init(const KeysOptions& options);

/// The `uavinspect keys init` command around keys_init(): prints what it wrote (or that the
/// fleet is up to date) to stderr and returns the exit code: 0, or 2 after a one-line error
/// "uavinspect: error: ..." for bad input or a refusal.
int keys_init_command(const KeysOptions& options);

}  // namespace uavinspect::runtime
