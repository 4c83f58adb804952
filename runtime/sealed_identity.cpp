#include "runtime/sealed_identity.hpp"

#include <openssl/evp.h>
#include <openssl/hmac.h>
#include <openssl/pem.h>
#include <openssl/rand.h>
#include <openssl/sha.h>
#include <openssl/x509.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "runtime/discovery.hpp"
#include "runtime/security.hpp"

namespace tdswitch::runtime {
namespace {

constexpr std::size_t kNonce = 12;
constexpr std::size_t kTag = 16;
constexpr std::size_t kMaxSealed = 1024;  // bytes of nonce, ciphertext and tag: a subject is < 200
constexpr std::string_view kKeyLabel = "tdswitch discovery identity v1";

using Bytes = std::vector<unsigned char>;

struct CipherCtx {
  EVP_CIPHER_CTX* ctx = EVP_CIPHER_CTX_new();
  ~CipherCtx() { EVP_CIPHER_CTX_free(ctx); }
};

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

std::optional<Bytes> from_hex(std::string_view hex) {
  if (hex.size() % 2 != 0) return std::nullopt;
  Bytes out(hex.size() / 2);
  for (std::size_t i = 0; i < out.size(); ++i) {
    const int hi = hex_value(hex[2 * i]), lo = hex_value(hex[2 * i + 1]);
    if (hi < 0 || lo < 0) return std::nullopt;
    out[i] = static_cast<unsigned char>(hi * 16 + lo);
  }
  return out;
}

std::string to_hex(const Bytes& bytes) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string out;
  out.reserve(2 * bytes.size());
  for (unsigned char b : bytes) {
    out += kDigits[b >> 4];
    out += kDigits[b & 15];
  }
  return out;
}

std::string read_file(const std::string& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument("--secure: missing " + what + " '" + path + "' (make the folder with tdswitch-certs)");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

const unsigned char* bytes_of(std::string_view s) { return reinterpret_cast<const unsigned char*>(s.data()); }

}  // namespace

DiscoverySecret load_discovery_secret(const std::string& key_file, const std::string& cert_file) {
  std::string hex = read_file(key_file, "discovery secret");
  while (!hex.empty() && (hex.back() == '\n' || hex.back() == '\r' || hex.back() == ' ')) hex.pop_back();
  const auto secret = from_hex(hex);
  if (!secret || secret->size() != 32)
    throw std::invalid_argument("--secure: the discovery secret '" + key_file +
                                "' is not 64 hex digits (make it with tdswitch-certs)");
  DiscoverySecret out;
  unsigned char key[EVP_MAX_MD_SIZE];
  unsigned int key_size = 0;
  if (HMAC(EVP_sha256(), secret->data(), static_cast<int>(secret->size()), bytes_of(kKeyLabel), kKeyLabel.size(), key,
           &key_size) == nullptr ||
      key_size != 32)
    throw std::runtime_error("--secure: HMAC-SHA256 failed");
  out.key.assign(reinterpret_cast<const char*>(key), key_size);

  const std::string pem = read_file(cert_file, "identity certificate");
  std::unique_ptr<BIO, decltype(&BIO_free)> bio(BIO_new_mem_buf(pem.data(), static_cast<int>(pem.size())), BIO_free);
  std::unique_ptr<X509, decltype(&X509_free)> cert(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr), X509_free);
  if (!cert) throw std::invalid_argument("--secure: '" + cert_file + "' is not a PEM certificate");
  unsigned char* der = nullptr;
  const int size = i2d_X509_NAME(X509_get_subject_name(cert.get()), &der);
  if (size <= 0) throw std::invalid_argument("--secure: '" + cert_file + "': its subject does not encode");
  out.subject_der.assign(reinterpret_cast<const char*>(der), static_cast<std::size_t>(size));
  OPENSSL_free(der);
  return out;
}

std::array<std::uint8_t, 6> guid_prefix_of_subject(std::string_view subject_der) {
  // As DDS Security's PKI-DH plugin adjusts a participant's GUID: a 1 bit, then the first 47 bits
  // of SHA-256 of the DER subject name.
  unsigned char high[SHA256_DIGEST_LENGTH];
  SHA256(bytes_of(subject_der), subject_der.size(), high);
  std::array<std::uint8_t, 6> out{};
  std::uint8_t carry = 0x80;
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i] = static_cast<std::uint8_t>(carry | (high[i] >> 1));
    carry = static_cast<std::uint8_t>(high[i] << 7);
  }
  return out;
}

std::string common_name_of_subject(std::string_view subject_der) {
  const unsigned char* p = bytes_of(subject_der);
  std::unique_ptr<X509_NAME, decltype(&X509_NAME_free)> name(
      d2i_X509_NAME(nullptr, &p, static_cast<long>(subject_der.size())), X509_NAME_free);
  if (!name) return {};
  char cn[256];
  const int n = X509_NAME_get_text_by_NID(name.get(), NID_commonName, cn, sizeof cn);
  return n > 0 ? std::string(cn, static_cast<std::size_t>(n)) : std::string();
}

std::string seal_identity(std::string_view identity, const dds_guid_t& guid, const DiscoverySecret& secret) {
  if (secret.key.size() != 32) throw std::invalid_argument("sealing an identity: no discovery secret");
  std::string plain(identity);
  plain += '\0';
  plain += secret.subject_der;
  Bytes out(kNonce + plain.size() + kTag);
  if (RAND_bytes(out.data(), static_cast<int>(kNonce)) != 1) throw std::runtime_error("sealing an identity: RAND_bytes failed");
  CipherCtx c;
  int len = 0;
  const bool ok =
      c.ctx != nullptr && EVP_EncryptInit_ex(c.ctx, EVP_aes_256_gcm(), nullptr, nullptr, nullptr) == 1 &&
      EVP_CIPHER_CTX_ctrl(c.ctx, EVP_CTRL_GCM_SET_IVLEN, static_cast<int>(kNonce), nullptr) == 1 &&
      EVP_EncryptInit_ex(c.ctx, nullptr, nullptr, bytes_of(secret.key), out.data()) == 1 &&
      EVP_EncryptUpdate(c.ctx, nullptr, &len, guid.v, sizeof guid.v) == 1 &&
      EVP_EncryptUpdate(c.ctx, out.data() + kNonce, &len, bytes_of(plain), static_cast<int>(plain.size())) == 1 &&
      EVP_EncryptFinal_ex(c.ctx, out.data() + kNonce + len, &len) == 1 &&
      EVP_CIPHER_CTX_ctrl(c.ctx, EVP_CTRL_GCM_GET_TAG, static_cast<int>(kTag), out.data() + kNonce + plain.size()) == 1;
  if (!ok) throw std::runtime_error("sealing an identity: AES-256-GCM failed");
  return std::string(kSealedPrefix) + to_hex(out);
}

std::optional<std::string> open_identity(std::string_view user_data, const dds_guid_t& guid,
                                         const DiscoverySecret& secret) {
  if (secret.key.size() != 32 || !user_data.starts_with(kSealedPrefix)) return std::nullopt;
  const auto sealed = from_hex(user_data.substr(kSealedPrefix.size()));
  if (!sealed || sealed->size() <= kNonce + kTag || sealed->size() > kMaxSealed) return std::nullopt;
  const std::size_t n = sealed->size() - kNonce - kTag;
  Bytes plain(n);
  Bytes tag(sealed->end() - kTag, sealed->end());
  CipherCtx c;
  int len = 0;
  const bool ok =
      c.ctx != nullptr && EVP_DecryptInit_ex(c.ctx, EVP_aes_256_gcm(), nullptr, nullptr, nullptr) == 1 &&
      EVP_CIPHER_CTX_ctrl(c.ctx, EVP_CTRL_GCM_SET_IVLEN, static_cast<int>(kNonce), nullptr) == 1 &&
      EVP_DecryptInit_ex(c.ctx, nullptr, nullptr, bytes_of(secret.key), sealed->data()) == 1 &&
      EVP_DecryptUpdate(c.ctx, nullptr, &len, guid.v, sizeof guid.v) == 1 &&
      EVP_DecryptUpdate(c.ctx, plain.data(), &len, sealed->data() + kNonce, static_cast<int>(n)) == 1 &&
      EVP_CIPHER_CTX_ctrl(c.ctx, EVP_CTRL_GCM_SET_TAG, static_cast<int>(kTag), tag.data()) == 1 &&
      EVP_DecryptFinal_ex(c.ctx, plain.data() + len, &len) == 1;
  if (!ok) return std::nullopt;
  const auto zero = std::find(plain.begin(), plain.end(), '\0');
  if (zero == plain.end()) return std::nullopt;
  std::string identity(plain.begin(), zero);
  const std::string_view subject(reinterpret_cast<const char*>(&*zero) + 1, static_cast<std::size_t>(plain.end() - zero - 1));
  // The GUID must be one DDS Security gives this subject, and the role the one its CN names.
  const auto prefix = guid_prefix_of_subject(subject);
  if (std::memcmp(prefix.data(), guid.v, prefix.size()) != 0) return std::nullopt;
  const auto id = parse_identity(identity);
  if (!id) return std::nullopt;
  const std::string cn = common_name_of_subject(subject);
  if (cn.empty() || cn != identity_name(id->role)) return std::nullopt;
  return identity;
}

}  // namespace tdswitch::runtime
