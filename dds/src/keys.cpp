// keys_init(): the fleet directory of docs/security.md, made with OpenSSL's libcrypto.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "fleet_crypto.hpp"
#include "fleet_documents.hpp"
#include "uavinspect/base/types.hpp"
#include "uavinspect/dds/security.hpp"
#include "uavinspect/transport/messages.hpp"

namespace uavinspect::runtime {

namespace fs = std::filesystem;

namespace {

constexpr const char* kIdentityFiles[] = {"cert.pem", "key.pem", "permissions.xml",
                                          "permissions.p7s"};
constexpr const char* kFleetFiles[] = {"ca.pem", "ca.key", "governance.xml", "governance.p7s"};

bool is_identity_dir(const fs::directory_entry& e) {
  const std::string n = e.path().filename().string();
  return e.is_directory() &&
         (n == kWorldIdentity || n == kLauncherIdentity || identity_speaker(n).has_value());
}

// Writes `text` to `file` with `mode` (umask does not apply): a temporary file, then rename.
void write_file(const fs::path& file, const std::string& text, mode_t mode) {
  const fs::path tmp = file.string() + ".tmp";
  ::unlink(tmp.c_str());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, mode);
  if (fd < 0) {
    throw InputError(tmp.string() + ": cannot create (" + std::strerror(errno) +
                     "): expected a writable fleet directory");
  }
  bool ok = ::fchmod(fd, mode) == 0;
  std::size_t done = 0;
  while (ok && done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    ok = n > 0;
    if (ok) done += static_cast<std::size_t>(n);
  }
  ok = ::fsync(fd) == 0 && ok;
  ok = ::close(fd) == 0 && ok;
  if (!ok || ::rename(tmp.c_str(), file.c_str()) != 0) {
    ::unlink(tmp.c_str());
    throw InputError(file.string() + ": cannot write (" + std::strerror(errno) + ")");
  }
}

void make_private_dir(const fs::path& d) {
  std::error_code ec;
  fs::create_directories(d, ec);
  if (ec || ::chmod(d.c_str(), 0700) != 0) {
    throw InputError(d.string() + ": cannot create a directory (" +
                     (ec ? ec.message() : std::string(std::strerror(errno))) + ")");
  }
}

// The fleet's files in `dir` (not the other files a user may keep there), relative to it.
std::vector<fs::path> fleet_files(const fs::path& dir) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (const char* f : kFleetFiles) {
    if (fs::exists(dir / f, ec)) out.emplace_back(f);
  }
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (!is_identity_dir(e)) continue;
    for (const char* f : kIdentityFiles) {
      if (fs::exists(e.path() / f, ec)) out.push_back(e.path().filename() / f);
    }
  }
  return out;
}

void remove_fleet(const fs::path& dir) {
  std::error_code ec;
  for (const fs::path& f : fleet_files(dir)) fs::remove(dir / f, ec);
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (is_identity_dir(e)) fs::remove(e.path(), ec);  // only when empty
  }
}

std::string iso_utc(std::time_t t) {
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

struct Ca {
  crypto::Cert cert;
  crypto::Key key;
};

struct Maker {
  fs::path dir;
  crypto::Validity validity;
  KeysReport report;

  void write(const fs::path& rel, const std::string& text, mode_t mode) {
    write_file(dir / rel, text, mode);
    report.created.push_back(rel.string());
  }

  Ca make_ca() {
    Ca ca;
    ca.key = crypto::new_ec_key();
    ca.cert = crypto::make_certificate("uavinspect fleet CA", ca.key.get(), nullptr, ca.key.get(),
                                       validity, true);
    write("ca.key", crypto::key_pem(ca.key.get()), 0600);
    write("ca.pem", crypto::cert_pem(ca.cert.get()), 0644);
    return ca;
  }

  void make_governance(const Ca& ca) {
    const std::string xml = governance_xml();
    write("governance.xml", xml, 0644);
    write("governance.p7s", crypto::smime_sign(xml, ca.cert.get(), ca.key.get()), 0644);
  }

  void make_identity(const Ca& ca, const std::string& name) {
    make_private_dir(dir / name);
    crypto::Key key = crypto::new_ec_key();
    crypto::Cert cert =
        crypto::make_certificate(name, key.get(), ca.cert.get(), ca.key.get(), validity, false);
    const std::string xml = permissions_xml(name, crypto::subject_rfc2253(cert.get()),
                                            iso_utc(validity.from), iso_utc(validity.to));
    write(fs::path(name) / "key.pem", crypto::key_pem(key.get()), 0600);
    write(fs::path(name) / "cert.pem", crypto::cert_pem(cert.get()), 0644);
    write(fs::path(name) / "permissions.xml", xml, 0644);
    write(fs::path(name) / "permissions.p7s", crypto::smime_sign(xml, ca.cert.get(), ca.key.get()),
          0644);
  }
};

[[noreturn]] void refuse(const std::string& why) {
  throw InputError(why +
                   "; keys init does not overwrite a fleet directory that is not a valid "
                   "fleet: pass --force to replace every fleet file (a new CA)");
}

void check_options(const KeysOptions& o) {
  if (o.dir.empty()) throw InputError("keys init: DIR: expected a directory name");
  if (o.agents < 1 || o.agents > kMaxUavs) {
    throw InputError("--agents: value '" + std::to_string(o.agents) +
                     "': expected an integer in [1, " + std::to_string(kMaxUavs) + "]");
  }
  if (o.days < 1 || o.days > 36500) {
    throw InputError("--days: value '" + std::to_string(o.days) +
                     "': expected an integer in [1, 36500]");
  }
}

// The existing fleet's CA, after checking that every fleet file already there is valid.
Ca existing_ca(const fs::path& dir, const std::vector<std::string>& names, bool need_key) {
  try {
    for (const std::string& n : names) {
      std::error_code ec;
      if (fs::exists(dir / n, ec)) check_identity(dir, n);
    }
    Ca ca;
    ca.cert = crypto::read_cert(dir / "ca.pem");
    const std::string why = crypto::verify_certificate(
        ca.cert.get(), ca.cert.get(),
        std::chrono::system_clock::to_time_t(std::chrono::system_clock::now()));
    if (!why.empty())
      refuse((dir / "ca.pem").string() + ": CA certificate not valid (" + why + ")");
    if (need_key) {
      std::error_code ec;
      if (!fs::exists(dir / "ca.key", ec)) {
        refuse((dir / "ca.key").string() + ": missing: the CA key is needed to add identities");
      }
      ca.key = crypto::read_key(dir / "ca.key");
      if (!crypto::key_matches(ca.cert.get(), ca.key.get())) {
        refuse((dir / "ca.key").string() + ": not the key of " + (dir / "ca.pem").string());
      }
    }
    return ca;
  } catch (const InputError& e) {
    const std::string what = e.what();
    if (what.find("keys init does not overwrite") != std::string::npos) throw;
    refuse(what);
  }
}

}  // namespace

KeysReport keys_init(const KeysOptions& o) {
  check_options(o);
  Maker m;
  m.dir = o.dir;
  const auto from = o.valid_from.value_or(std::chrono::system_clock::now() - std::chrono::hours(1));
  m.validity.from = std::chrono::system_clock::to_time_t(from);
  m.validity.to = m.validity.from + static_cast<std::time_t>(o.days) * 86400;
  const std::vector<std::string> names = fleet_identities(o.agents);

  make_private_dir(o.dir);
  if (o.force) remove_fleet(o.dir);
  const std::vector<fs::path> present = fleet_files(o.dir);
  std::error_code ec;
  if (!fs::exists(o.dir / "ca.pem", ec)) {
    if (!present.empty()) {
      refuse((o.dir / present.front()).string() + ": a fleet file without the fleet's ca.pem");
    }
    const Ca ca = m.make_ca();
    m.make_governance(ca);
    for (const std::string& n : names) m.make_identity(ca, n);
    return m.report;
  }
  std::vector<std::string> missing;
  for (const std::string& n : names) {
    if (!fs::exists(o.dir / n, ec)) missing.push_back(n);
  }
  const Ca ca =
      existing_ca(o.dir, names, !missing.empty() || !fs::exists(o.dir / "governance.p7s"));
  if (!fs::exists(o.dir / "governance.p7s", ec)) m.make_governance(ca);
  for (const std::string& n : missing) m.make_identity(ca, n);
  // What was there was checked; what was made is checked as every process will check it (inside
  // its validity, so that a fleet made for another time checks too).
  const auto inside = std::chrono::system_clock::from_time_t(m.validity.from + 60);
  for (const std::string& n : names) check_identity(o.dir, n, inside);
  return m.report;
}

int keys_init_command(const KeysOptions& o) {
  try {
    const KeysReport r = keys_init(o);
    if (r.created.empty()) {
      std::fprintf(stderr,
                   "uavinspect keys init: %s holds a valid fleet of %d agents: nothing to do\n",
                   o.dir.c_str(), o.agents);
    } else {
      std::fprintf(stderr, "uavinspect keys init: wrote %zu files in %s:", r.created.size(),
                   o.dir.c_str());
      for (const std::string& f : r.created) std::fprintf(stderr, " %s", f.c_str());
      std::fprintf(stderr, "\n");
    }
    return 0;
  } catch (const InputError& e) {
    std::fprintf(stderr, "uavinspect: error: %s\n", e.what());
    return 2;
  }
}

}  // namespace uavinspect::runtime
