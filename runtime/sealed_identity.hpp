#pragma once
// The discovery identity of a participant under --secure, sealed (docs/deploy.md, "What crosses the
// wire in clear").
//
// DDS Security leaves SPDP in clear, and the authentication handshake repeats the participant data:
// a plain identity "tdswitch:<run>:<role>" in USER_DATA would give every eavesdropper the run id.
// Under --secure a participant announces instead
//     tdswitch-sealed:1:<hex of nonce[12] | ciphertext | tag[16]>
// AES-256-GCM of  "tdswitch:<run>:<role>" '\0' <the DER subject of its certificate>
// with the participant's GUID (16 bytes) as associated data, under a key derived from the
// deployment's discovery secret: HMAC-SHA256(secret, "tdswitch discovery identity v1"). The secret
// is `discovery.key` (64 hex digits), which tdswitch-certs writes into every identity folder; the
// certificates travel in clear, so they are no key.
//
// A peer that holds the secret opens it and accepts the identity only when
//   - the tag checks (the sender holds the secret, the data is unchanged, and it was sealed for this
//     GUID: a copy announced under another GUID does not open);
//   - the GUID's first 48 bits are those DDS Security derives from that subject
//     (0x80 | SHA-256(DER subject) >> 1, 6 bytes): the authentication handshake of Cyclone 0.10.2
//     refuses a peer whose GUID does not match its certificate (authentication.c, validate_pdata),
//     so a GUID that authenticates is bound to the certificate of that subject;
//   - the role is the one the subject's CN names (identity_name(role) == CN: controller/diana needs
//     the certificate CN=controller-diana).
// So the role is taken from the authenticated identity. Cyclone 0.10 gives an application no other
// way to read it: the built-in DCPSParticipant sample is the GUID and the QoS only (the identity and
// permissions tokens stay in Cyclone's internal plist), dds_get_matched_*_data return the same
// built-in samples, and the handshake's credential tokens live inside the authentication plugin.
// What stays open: DCPSParticipant lists a secure peer before its handshake ends, so a participant
// that copies a genuine participant's GUID and sealed data is listed (as the genuine one, the same
// key) without ever authenticating; it matches nothing.
#include <dds/dds.h>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace tdswitch::runtime {

constexpr std::string_view kSealedPrefix = "tdswitch-sealed:1:";

// What a secure participant needs to seal and open identities (DomainConfig::discovery).
struct DiscoverySecret {
  std::string key;          // 32 bytes, derived from discovery.key (not the file's secret itself)
  std::string subject_der;  // this process's certificate subject, DER
  bool empty() const noexcept { return key.empty(); }
  bool operator==(const DiscoverySecret&) const = default;
};

// From a discovery.key file (64 hex digits) and a PEM certificate. Throws std::invalid_argument
// naming the file that is missing or malformed.
DiscoverySecret load_discovery_secret(const std::string& key_file, const std::string& cert_file);

// The first 6 bytes of the GUID prefix DDS Security gives a participant with this certificate subject.
std::array<std::uint8_t, 6> guid_prefix_of_subject(std::string_view subject_der);
// The subject's CN ("" when it has none or the DER does not parse).
std::string common_name_of_subject(std::string_view subject_der);

// `identity` ("tdswitch:<run>:<role>") sealed for the participant `guid`.
std::string seal_identity(std::string_view identity, const dds_guid_t& guid, const DiscoverySecret& secret);
// The identity inside `user_data`, when it opens with `secret` for `guid` and passes the checks above.
std::optional<std::string> open_identity(std::string_view user_data, const dds_guid_t& guid,
                                         const DiscoverySecret& secret);

}  // namespace tdswitch::runtime
