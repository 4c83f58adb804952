#include "runtime/discovery.hpp"

#include <algorithm>
#include <cstring>
#include <cstdio>

#include "runtime/qos.hpp"

namespace tdswitch::runtime {
namespace {

constexpr std::string_view kPrefix = "tdswitch:";

bool role_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '_' ||
         c == '-' || c == '/';
}

bool valid_role(std::string_view role) {
  return !role.empty() && role.size() <= 64 && std::all_of(role.begin(), role.end(), role_char);
}

std::string checked_run(std::string run) {
  validate_run_id(run);
  return run;
}

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : ", ") + s;
  return out.empty() ? "none" : out;
}

}  // namespace

void validate_role(std::string_view role) {
  if (!valid_role(role))
    throw std::invalid_argument("role '" + std::string(role) + "': must be 1-64 characters of A-Z a-z 0-9 . _ - /");
}

std::string participant_identity(std::string_view run, std::string_view role) {
  validate_run_id(run);
  validate_role(role);
  return std::string(kPrefix) + std::string(run) + ":" + std::string(role);
}

std::optional<PeerIdentity> parse_identity(std::string_view user_data) {
  if (!user_data.starts_with(kPrefix)) return std::nullopt;
  const std::string_view rest = user_data.substr(kPrefix.size());
  const auto colon = rest.find(':');
  if (colon == std::string_view::npos) return std::nullopt;
  PeerIdentity id{std::string(rest.substr(0, colon)), std::string(rest.substr(colon + 1))};
  try {
    validate_run_id(id.run);
  } catch (const std::invalid_argument&) {
    return std::nullopt;
  }
  if (!valid_role(id.role)) return std::nullopt;
  return id;
}

std::optional<PeerIdentity> announced_identity(const dds_builtintopic_participant_t& sample,
                                               const DiscoverySecret& secret) {
  void* data = nullptr;
  size_t size = 0;
  if (sample.qos == nullptr || !dds_qget_userdata(sample.qos, &data, &size) || data == nullptr) return std::nullopt;
  const std::string user_data(static_cast<const char*>(data), size);
  dds_free(data);
  if (secret.empty()) return parse_identity(user_data);
  const auto opened = open_identity(user_data, sample.key, secret);
  return opened ? parse_identity(*opened) : std::nullopt;
}

ParticipantOptions participant_options(std::string_view run, std::string_view role, dds_domainid_t domain) {
  ParticipantOptions o;
  o.domain = domain;
  o.identity = participant_identity(run, role);
  return o;
}

DiscoveryTimeout::DiscoveryTimeout(const std::string& run, std::vector<std::string> missing,
                                   const std::vector<std::string>& present, std::chrono::nanoseconds waited)
    : std::runtime_error([&] {
        char seconds[32];
        std::snprintf(seconds, sizeof seconds, "%.1f", std::chrono::duration<double>(waited).count());
        return "discovery: run '" + run + "': no participant for " + join(missing) + " after " + seconds +
               " s (present: " + join(present) + ")";
      }()),
      missing_(std::move(missing)) {}

DiscoveryBarrier::DiscoveryBarrier(const Participant& participant, std::string run)
    : run_(checked_run(std::move(run))),
      secret_(participant.config().discovery),
      reader_(participant.handle(), DDS_BUILTIN_TOPIC_DCPSPARTICIPANT, nullptr, "the built-in DCPSParticipant topic"),
      waitset_(participant) {
  waitset_.attach(reader_, 0);
}

void DiscoveryBarrier::update() {
  reader_.take_each(
      [this](const dds_builtintopic_participant_t& sample, const dds_sample_info_t& info) {
        if (info.instance_state != DDS_IST_ALIVE) {
          roles_.erase(info.instance_handle);
          keys_.erase(info.instance_handle);
          return;
        }
        std::optional<PeerIdentity> id = announced_identity(sample, secret_);
        if (id && id->run == run_) {
          roles_[info.instance_handle] = std::move(id->role);
          keys_[info.instance_handle] = sample.key;
        } else {
          roles_.erase(info.instance_handle);  // not ours, or its user data changed
          keys_.erase(info.instance_handle);
        }
      },
      [this](const dds_sample_info_t& info) {
        if (info.instance_state != DDS_IST_ALIVE) {
          roles_.erase(info.instance_handle);
          keys_.erase(info.instance_handle);
        }
      });
}

std::optional<std::string> DiscoveryBarrier::role_of(dds_instance_handle_t participant, const dds_guid_t& key) const {
  if (const auto it = roles_.find(participant); it != roles_.end()) return it->second;
  for (const auto& [handle, k] : keys_)
    if (std::memcmp(k.v, key.v, sizeof key.v) == 0) return roles_.at(handle);
  return std::nullopt;
}

bool DiscoveryBarrier::present(std::string_view role) const {
  return std::any_of(roles_.begin(), roles_.end(), [&](const auto& kv) { return kv.second == role; });
}

std::vector<std::string> DiscoveryBarrier::present_roles() const {
  std::vector<std::string> out;
  for (const auto& [handle, role] : roles_) out.push_back(role);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::vector<std::string> DiscoveryBarrier::duplicated_roles() const {
  std::vector<std::string> all;
  for (const auto& [handle, role] : roles_) all.push_back(role);
  std::sort(all.begin(), all.end());
  std::vector<std::string> out;
  for (std::size_t i = 1; i < all.size(); ++i)
    if (all[i] == all[i - 1] && (out.empty() || out.back() != all[i])) out.push_back(all[i]);
  return out;
}

std::vector<std::string> DiscoveryBarrier::missing(std::span<const std::string> roles) const {
  std::vector<std::string> out;
  for (const auto& role : roles)
    if (!present(role)) out.push_back(role);
  return out;
}

bool DiscoveryBarrier::wait_for(std::span<const std::string> roles, std::chrono::nanoseconds timeout) {
  for (const auto& role : roles) validate_role(role);
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  for (;;) {
    update();
    auto still = missing(roles);
    if (still.empty()) return true;
    const auto elapsed = Clock::now() - start;
    if (elapsed >= timeout) throw DiscoveryTimeout(run_, std::move(still), present_roles(), elapsed);
    if (waitset_.wait(timeout - elapsed).shutdown) return false;
  }
}

}  // namespace tdswitch::runtime
