#include "uavinspect/dds/security.hpp"

#include <sys/stat.h>

#include <cstdio>
#include <regex>

#include "fleet_crypto.hpp"
#include "fleet_documents.hpp"
#include "uavinspect/base/types.hpp"
#include "uavinspect/dds/participant.hpp"
#include "uavinspect/transport/messages.hpp"

namespace uavinspect::runtime {

namespace fs = std::filesystem;

std::string uav_identity(int id) { return "uav-" + std::to_string(id); }

std::optional<int> identity_speaker(const std::string& identity) {
  if (identity == kWorldIdentity) return kWorldSender;
  static const std::regex uav("uav-(0|[1-9][0-9]{0,2})");
  std::smatch m;
  if (!std::regex_match(identity, m, uav)) return std::nullopt;
  return std::stoi(m[1].str());
}

Grant grant_of(const std::string& identity) {
  using namespace topic;
  Grant g;
  if (identity == kWorldIdentity) {
    g.publish = {kState, kStatus, kClock, kTruth};
    g.subscribe = {kCommand, kAgent, kHeartbeat};
    g.write_partitions = {kWorldIdentity};
    g.read_partitions = {"uav-*"};
  } else if (identity == kLauncherIdentity) {
    g.subscribe = {kStatus, kClock, kTruth};
    g.write_partitions = {kLauncherIdentity};
    g.read_partitions = {kWorldIdentity};
  } else if (identity_speaker(identity).has_value()) {
    g.publish = {kCommand, kPosition, kBitset, kPositionQuery, kPositionReply, kAgent, kHeartbeat};
    g.subscribe = {kState, kStatus, kPosition, kBitset, kPositionQuery, kPositionReply, kAgent};
    g.write_partitions = {identity};
    g.read_partitions = {kWorldIdentity, "uav-*"};
  }
  return g;
}

namespace {

std::string xml_list(const char* outer, const char* inner, const std::vector<std::string>& items,
                     const char* indent) {
  std::string s = std::string(indent) + "<" + outer + ">";
  for (const auto& i : items) s += "<" + std::string(inner) + ">" + i + "</" + inner + ">";
  return s + "</" + outer + ">\n";
}

std::string domains() {
  return "<domains><id_range><min>0</min><max>" + std::to_string(kMaxDomain) +
         "</max></id_range></domains>";
}

}  // namespace

std::string governance_xml() {
  // Every domain id the runtime uses; nobody unauthenticated; discovery, liveliness, the RTPS
  // messages and every topic's submessages and payloads encrypted (AES-GCM), access control on.
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
         "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
         "xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/"
         "omg_shared_ca_governance.xsd\">\n"
         "  <domain_access_rules>\n"
         "    <domain_rule>\n"
         "      " +
         domains() +
         "\n"
         "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
         "      <enable_join_access_control>true</enable_join_access_control>\n"
         "      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>\n"
         "      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>\n"
         "      <rtps_protection_kind>ENCRYPT</rtps_protection_kind>\n"
         "      <topic_access_rules>\n"
         "        <topic_rule>\n"
         "          <topic_expression>*</topic_expression>\n"
         "          <enable_discovery_protection>true</enable_discovery_protection>\n"
         "          <enable_liveliness_protection>true</enable_liveliness_protection>\n"
         "          <enable_read_access_control>true</enable_read_access_control>\n"
         "          <enable_write_access_control>true</enable_write_access_control>\n"
         "          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>\n"
         "          <data_protection_kind>ENCRYPT</data_protection_kind>\n"
         "        </topic_rule>\n"
         "      </topic_access_rules>\n"
         "    </domain_rule>\n"
         "  </domain_access_rules>\n"
         "</dds>\n";
}

std::string permissions_xml(const std::string& identity, const std::string& subject,
                            const std::string& not_before, const std::string& not_after) {
  const Grant g = grant_of(identity);
  std::string rule;
  if (!g.publish.empty()) {
    rule += "        <publish>\n" + xml_list("topics", "topic", g.publish, "          ") +
            xml_list("partitions", "partition", g.write_partitions, "          ") +
            "        </publish>\n";
  }
  if (!g.subscribe.empty()) {
    rule += "        <subscribe>\n" + xml_list("topics", "topic", g.subscribe, "          ") +
            xml_list("partitions", "partition", g.read_partitions, "          ") +
            "        </subscribe>\n";
  }
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
         "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
         "xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/"
         "omg_shared_ca_permissions.xsd\">\n"
         "  <permissions>\n"
         "    <grant name=\"" +
         identity +
         "\">\n"
         "      <subject_name>" +
         subject +
         "</subject_name>\n"
         "      <validity><not_before>" +
         not_before + "</not_before><not_after>" + not_after +
         "</not_after></validity>\n"
         "      <allow_rule>\n"
         "        " +
         domains() + "\n" + rule +
         "      </allow_rule>\n"
         "      <default>DENY</default>\n"
         "    </grant>\n"
         "  </permissions>\n"
         "</dds>\n";
}

IdentityFiles identity_files(const fs::path& dir, const std::string& name) {
  const fs::path own = dir / name;
  return {dir / "ca.pem", own / "cert.pem", own / "key.pem", dir / "governance.p7s",
          own / "permissions.p7s"};
}

namespace {

void require_file(const fs::path& f, const char* what) {
  std::error_code ec;
  if (!fs::is_regular_file(f, ec)) {
    throw InputError(f.string() + ": missing: expected the " + what +
                     " of a fleet directory (make one with `uavinspect keys init DIR --agents N`)");
  }
}

// A private key that group or others may read is refused, as ssh refuses one.
void check_key_mode(const fs::path& key) {
  struct stat st {};
  if (::stat(key.c_str(), &st) != 0) return;  // missing: reported where it is required
  if ((st.st_mode & 077) != 0) {
    char mode[8];
    std::snprintf(mode, sizeof mode, "%04o", static_cast<unsigned>(st.st_mode & 07777));
    throw InputError(key.string() + ": private key readable by group or others (mode " + mode +
                     "): expected mode 0600 (chmod 600 " + key.string() + ")");
  }
}

std::string describe_invalid(X509* cert, X509* ca, const fs::path& file, const fs::path& ca_file,
                             const std::string& why) {
  if (why.find("expired") != std::string::npos) {
    return file.string() + ": certificate expired on " + crypto::not_after_text(cert) +
           ": expected a valid certificate (renew the fleet: uavinspect keys init DIR --agents N "
           "--force)";
  }
  if (why.find("not yet valid") != std::string::npos) {
    return file.string() + ": certificate not valid before " + crypto::not_before_text(cert) +
           ": expected a valid certificate (check this host's clock)";
  }
  return file.string() + ": certificate not accepted by the fleet CA " + ca_file.string() + " (" +
         why + "; issued by " + crypto::issuer_rfc2253(cert) +
         "): expected a certificate issued "
         "by " +
         crypto::subject_rfc2253(ca) + " of this fleet directory";
}

std::string between(const std::string& text, const std::string& open, const std::string& close) {
  const auto a = text.find(open);
  if (a == std::string::npos) return "";
  const auto b = text.find(close, a + open.size());
  if (b == std::string::npos) return "";
  return text.substr(a + open.size(), b - a - open.size());
}

std::time_t parse_utc(const std::string& s) {
  std::tm tm{};
  if (std::sscanf(s.c_str(), "%d-%d-%dT%d:%d:%d", &tm.tm_year, &tm.tm_mon, &tm.tm_mday, &tm.tm_hour,
                  &tm.tm_min, &tm.tm_sec) != 6) {
    return -1;
  }
  tm.tm_year -= 1900;
  tm.tm_mon -= 1;
  return timegm(&tm);
}

void check_permissions(const fs::path& file, X509* ca, X509* cert, std::time_t now) {
  const std::string text = crypto::smime_verified_text(file, ca);
  const std::string subject = crypto::subject_rfc2253(cert);
  const std::string granted = between(text, "<subject_name>", "</subject_name>");
  if (granted != subject) {
    throw InputError(file.string() + ": grants subject '" + granted + "': expected '" + subject +
                     "', the subject of this identity's certificate");
  }
  const std::string from = between(text, "<not_before>", "</not_before>");
  const std::string to = between(text, "<not_after>", "</not_after>");
  const std::time_t a = parse_utc(from), b = parse_utc(to);
  if (a < 0 || b < 0) {
    throw InputError(file.string() + ": validity '" + from + "' to '" + to +
                     "': expected YYYY-MM-DDTHH:MM:SS times");
  }
  if (now < a || now > b) {
    throw InputError(file.string() + ": permissions valid from " + from + " to " + to +
                     " UTC: expected permissions valid now (renew the fleet: uavinspect keys "
                     "init DIR --agents N --force)");
  }
}

}  // namespace

void check_identity(const fs::path& dir, const std::string& name,
                    std::chrono::system_clock::time_point now) {
  const IdentityFiles f = identity_files(dir, name);
  require_file(f.ca, "CA certificate (ca.pem)");
  require_file(f.governance, "signed governance (governance.p7s)");
  require_file(f.certificate, ("certificate of identity '" + name + "'").c_str());
  require_file(f.private_key, ("private key of identity '" + name + "'").c_str());
  require_file(f.permissions, ("signed permissions of identity '" + name + "'").c_str());
  check_key_mode(f.private_key);
  check_key_mode(dir / "ca.key");
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  const crypto::Cert ca = crypto::read_cert(f.ca);
  if (const std::string why = crypto::verify_certificate(ca.get(), ca.get(), t); !why.empty()) {
    throw InputError(describe_invalid(ca.get(), ca.get(), f.ca, f.ca, why));
  }
  const crypto::Cert cert = crypto::read_cert(f.certificate);
  if (const std::string why = crypto::verify_certificate(cert.get(), ca.get(), t); !why.empty()) {
    throw InputError(describe_invalid(cert.get(), ca.get(), f.certificate, f.ca, why));
  }
  const crypto::Key key = crypto::read_key(f.private_key);
  if (!crypto::key_matches(cert.get(), key.get())) {
    throw InputError(f.private_key.string() + ": not the private key of " + f.certificate.string() +
                     ": expected the key made with that certificate");
  }
  crypto::smime_verified_text(f.governance, ca.get());
  check_permissions(f.permissions, ca.get(), cert.get(), t);
}

std::vector<std::string> fleet_identities(int agents) {
  std::vector<std::string> out = {kWorldIdentity, kLauncherIdentity};
  for (int i = 0; i < agents; ++i) out.push_back(uav_identity(i));
  return out;
}

void check_fleet(const fs::path& dir, int agents) {
  for (const std::string& name : fleet_identities(agents)) check_identity(dir, name);
}

}  // namespace uavinspect::runtime
