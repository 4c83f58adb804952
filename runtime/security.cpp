#include "runtime/security.hpp"

#include <cstdlib>
#include <filesystem>
#include <stdexcept>

namespace tdswitch::runtime {
namespace {

namespace fs = std::filesystem;

constexpr const char* kDebianLibraryDir = "/usr/lib/x86_64-linux-gnu/libddsc0debian";

// A path goes into XML text inside a comma-separated list: refuse what would break either.
std::string checked_path(const fs::path& p, const std::string& what) {
  const std::string s = p.string();
  if (s.find_first_of(",<>&\"'") != std::string::npos)
    throw std::invalid_argument("--secure: the path '" + s + "' (" + what + ") contains one of , < > & \" '");
  std::error_code ec;
  if (!fs::is_regular_file(p, ec))
    throw std::invalid_argument("--secure: missing " + what + " '" + s + "' (make the folder with tdswitch-certs)");
  return s;
}

std::string library(const std::string& dir, const char* name, const char* init, const char* fini) {
  std::string xml = R"(<Library path=")";
  xml += checked_path(fs::path(dir) / name, "DDS Security plugin");
  xml += R"(" initFunction=")";
  xml += init;
  xml += R"(" finalizeFunction=")";
  xml += fini;
  xml += R"("/>)";
  return xml;
}

}  // namespace

std::string security_library_dir() {
  const char* env = std::getenv("TDSWITCH_DDS_SECURITY_LIBDIR");
  return env != nullptr && *env != '\0' ? std::string(env) : std::string(kDebianLibraryDir);
}

std::string identity_name(std::string_view role) {
  if (role.empty()) throw std::invalid_argument("--secure: empty role");
  std::string name(role);
  for (char& c : name)
    if (c == '/') c = '-';
  return name;
}

std::string security_config_xml(const std::string& dir, std::string_view identity) {
  std::error_code ec;
  const fs::path root = fs::absolute(dir, ec);
  if (ec || !fs::is_directory(root, ec))
    throw std::invalid_argument("--secure " + dir + ": not a folder (make it with tdswitch-certs)");
  const fs::path own = root / std::string(identity);
  if (!fs::is_directory(own, ec))
    throw std::invalid_argument("--secure " + dir + ": no identity '" + std::string(identity) + "' in it (expected " +
                                own.string() + "/; tdswitch-certs --agents makes one per agent)");
  const auto uri = [](const fs::path& p, const std::string& what) { return "file:" + checked_path(p, what); };
  const std::string libs = security_library_dir();
  // Appended piece by piece: one long chain of operator+ trips a false -Wrestrict in GCC 12.
  std::string xml = R"(<CycloneDDS xmlns="https://cdds.io/config"><Domain Id="any"><Security>)";
  xml += "<Authentication>";
  xml += library(libs, "libdds_security_auth.so", "init_authentication", "finalize_authentication");
  xml += "<IdentityCA>" + uri(root / "ca_cert.pem", "identity CA") + "</IdentityCA>";
  xml += "<IdentityCertificate>" + uri(own / "cert.pem", "identity certificate") + "</IdentityCertificate>";
  xml += "<PrivateKey>" + uri(own / "key.pem", "private key") + "</PrivateKey></Authentication>";
  xml += "<AccessControl>";
  xml += library(libs, "libdds_security_ac.so", "init_access_control", "finalize_access_control");
  xml += "<PermissionsCA>" + uri(root / "ca_cert.pem", "permissions CA") + "</PermissionsCA>";
  xml += "<Governance>" + uri(root / "governance.p7s", "signed governance") + "</Governance>";
  xml += "<Permissions>" + uri(own / "permissions.p7s", "signed permissions") + "</Permissions></AccessControl>";
  xml += "<Cryptographic>";
  xml += library(libs, "libdds_security_crypto.so", "init_crypto", "finalize_crypto");
  xml += "</Cryptographic></Security></Domain></CycloneDDS>";
  return xml;
}

DomainConfig with_security(DomainConfig base, const std::string& dir, std::string_view identity) {
  const std::string xml = security_config_xml(dir, identity);
  base.text += ',';
  base.text += xml;
  const fs::path own = fs::absolute(dir) / std::string(identity);
  base.discovery = load_discovery_secret(checked_path(own / "discovery.key", "discovery secret"),
                                         checked_path(own / "cert.pem", "identity certificate"));
  base.security = identity;
  base.security += " of ";
  base.security += fs::absolute(dir).string();
  return base;
}

}  // namespace tdswitch::runtime
