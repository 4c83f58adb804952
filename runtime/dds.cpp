#include "runtime/dds.hpp"

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <stdexcept>

namespace tdswitch::runtime {

void throw_dds_error(dds_return_t rc, std::string_view call, std::string_view what) {
  throw std::runtime_error("dds: " + std::string(what) + ": " + std::string(call) + ": " + retcode_name(rc));
}

std::string retcode_name(dds_return_t rc) { return dds_strretcode(-rc); }

void report_dds_error(dds_return_t rc, std::string_view call, std::string_view what, bool gone_is_ok) noexcept {
  if (rc >= 0) return;
  // PRECONDITION_NOT_MET: the library itself was torn down with the last participant.
  if (gone_is_ok && (rc == DDS_RETCODE_BAD_PARAMETER || rc == DDS_RETCODE_ALREADY_DELETED ||
                     rc == DDS_RETCODE_PRECONDITION_NOT_MET))
    return;
  std::fprintf(stderr, "dds: %.*s: %.*s: %s\n", static_cast<int>(what.size()), what.data(), static_cast<int>(call.size()),
               call.data(), dds_strretcode(-rc));
}

dds_duration_t to_dds_duration(std::chrono::nanoseconds d) {
  if (d == std::chrono::nanoseconds::max()) return DDS_INFINITY;
  return d.count() < 0 ? 0 : static_cast<dds_duration_t>(d.count());
}

// ---- Qos ----------------------------------------------------------------------------------------

namespace {
dds_qos_t* new_qos() {
  dds_qos_t* q = dds_create_qos();
  if (q == nullptr) throw std::bad_alloc();
  return q;
}
}  // namespace

Qos::Qos() : qos_(new_qos()) {}
Qos::~Qos() {
  if (qos_ != nullptr) dds_delete_qos(qos_);
}
Qos::Qos(const Qos& other) : qos_(new_qos()) {
  try {
    check(dds_copy_qos(qos_, other.qos_), "dds_copy_qos", "copying a QoS");
  } catch (...) {
    dds_delete_qos(qos_);
    throw;
  }
}
Qos& Qos::operator=(const Qos& other) {
  if (this != &other) *this = Qos(other);
  return *this;
}
Qos::Qos(Qos&& other) noexcept : qos_(std::exchange(other.qos_, nullptr)) {}
Qos& Qos::operator=(Qos&& other) noexcept {
  if (this != &other) {
    if (qos_ != nullptr) dds_delete_qos(qos_);
    qos_ = std::exchange(other.qos_, nullptr);
  }
  return *this;
}

Qos Qos::of(dds_entity_t entity) {
  Qos q;
  check(dds_get_qos(entity, q.get()), "dds_get_qos", "reading the QoS of entity " + std::to_string(entity));
  return q;
}

// ---- entities -----------------------------------------------------------------------------------

Entity& Entity::operator=(Entity&& other) noexcept {
  if (this != &other) {
    reset();
    handle_ = std::exchange(other.handle_, 0);
  }
  return *this;
}

void Entity::reset() noexcept {
  if (handle_ > 0) {
    // BAD_PARAMETER / ALREADY_DELETED: it went with its parent.
    report_dds_error(dds_delete(handle_), "dds_delete", "deleting an entity", true);
  }
  handle_ = 0;
}

Participant::Participant(const ParticipantOptions& options)
    : domain_(acquire_domain(options.domain, options.config ? *options.config : default_domain_config())),
      identity_(options.identity) {
  const DiscoverySecret& secret = domain_->config().discovery;
  const bool sealed = !identity_.empty() && !secret.empty();
  Qos qos;
  if (!identity_.empty() && !sealed) {
    dds_qset_userdata(qos.get(), identity_.data(), identity_.size());
    dds_qset_entity_name(qos.get(), identity_.c_str());
  }
  const std::string what = "creating a participant in domain " + std::to_string(options.domain) +
                           (identity_.empty() ? std::string() : " as '" + identity_ + "'");
  entity_ = Entity(check(dds_create_participant(options.domain, qos.get(), nullptr), "dds_create_participant", what));
  if (sealed) {
    // Under DDS Security the identity is sealed for this participant's GUID, which exists only now
    // (the security plugin adjusts it to the certificate); until the QoS is set the participant
    // announces no user data, and no entity name ever (it would carry the run id in clear).
    dds_guid_t guid;
    check(dds_get_guid(entity_.handle(), &guid), "dds_get_guid", what);
    const std::string user_data = seal_identity(identity_, guid, secret);
    Qos update;
    dds_qset_userdata(update.get(), user_data.data(), user_data.size());
    check(dds_set_qos(entity_.handle(), update.get()), "dds_set_qos", what + ": setting its sealed identity");
  }
}

Publisher::Publisher(const Participant& participant, const Qos& qos)
    : entity_(check(dds_create_publisher(participant.handle(), qos.get(), nullptr), "dds_create_publisher", "creating a publisher")) {}

Subscriber::Subscriber(const Participant& participant, const Qos& qos)
    : entity_(check(dds_create_subscriber(participant.handle(), qos.get(), nullptr), "dds_create_subscriber", "creating a subscriber")) {}

dds_entity_t create_topic(dds_entity_t participant, const dds_topic_descriptor_t& descriptor,
                          const std::string& name, const dds_qos_t* qos) {
  return check(dds_create_topic(participant, &descriptor, name.c_str(), qos, nullptr), "dds_create_topic", "creating topic " + name);
}

dds_entity_t create_writer(dds_entity_t publisher, dds_entity_t topic, const dds_qos_t* qos, const std::string& what) {
  return check(dds_create_writer(publisher, topic, qos, nullptr), "dds_create_writer", "creating a writer of " + what);
}

dds_entity_t create_reader(dds_entity_t subscriber, dds_entity_t topic, const dds_qos_t* qos, const std::string& what) {
  return check(dds_create_reader(subscriber, topic, qos, nullptr), "dds_create_reader", "creating a reader of " + what);
}

dds_entity_t create_read_condition(dds_entity_t reader, const std::string& what) {
  return check(dds_create_readcondition(reader, DDS_ANY_STATE), "dds_create_readcondition", "creating a read condition on " + what);
}

// ---- matched-endpoint waits ---------------------------------------------------------------------

std::uint32_t matched_readers(dds_entity_t writer) {
  dds_publication_matched_status_t s;
  check(dds_get_publication_matched_status(writer, &s), "dds_get_publication_matched_status", "reading the publication-matched status");
  return s.current_count;
}

std::uint32_t matched_writers(dds_entity_t reader) {
  dds_subscription_matched_status_t s;
  check(dds_get_subscription_matched_status(reader, &s), "dds_get_subscription_matched_status", "reading the subscription-matched status");
  return s.current_count;
}

namespace {

// Waits on the entity's status condition; reading the status resets it, so a change between the
// read and the wait leaves it triggered and the wait returns at once.
bool wait_for_matched(dds_entity_t entity, std::uint32_t status_bit, std::uint32_t count,
                      std::chrono::nanoseconds timeout, std::uint32_t (*current)(dds_entity_t)) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const dds_entity_t participant = check(dds_get_participant(entity), "dds_get_participant", "finding the participant of an endpoint");
  Entity waitset(check(dds_create_waitset(participant), "dds_create_waitset", "creating a waitset for a matched-status wait"));
  std::uint32_t old_mask = 0;
  check(dds_get_status_mask(entity, &old_mask), "dds_get_status_mask", "reading a status mask");
  check(dds_set_status_mask(entity, old_mask | status_bit), "dds_set_status_mask", "setting a status mask");
  struct RestoreMask {
    dds_entity_t entity;
    std::uint32_t mask;
    ~RestoreMask() { report_dds_error(dds_set_status_mask(entity, mask), "dds_set_status_mask", "restoring a status mask"); }
  } restore{entity, old_mask};
  check(dds_waitset_attach(waitset.handle(), entity, 0), "dds_waitset_attach", "attaching an endpoint to a waitset");
  for (;;) {
    if (current(entity) >= count) return true;
    const auto elapsed = Clock::now() - start;
    if (elapsed >= timeout) return false;
    // Capped: a status condition is an optimisation here, the count is the truth.
    const auto slice = std::min<std::chrono::nanoseconds>(timeout - elapsed, std::chrono::milliseconds(100));
    check(dds_waitset_wait(waitset.handle(), nullptr, 0, to_dds_duration(slice)), "dds_waitset_wait", "waiting for matching endpoints");
  }
}

}  // namespace

bool wait_for_matched_readers(dds_entity_t writer, std::uint32_t count, std::chrono::nanoseconds timeout) {
  return wait_for_matched(writer, DDS_PUBLICATION_MATCHED_STATUS, count, timeout, &matched_readers);
}

bool wait_for_matched_writers(dds_entity_t reader, std::uint32_t count, std::chrono::nanoseconds timeout) {
  return wait_for_matched(reader, DDS_SUBSCRIPTION_MATCHED_STATUS, count, timeout, &matched_writers);
}

std::optional<WriterParticipant> writer_participant(dds_entity_t reader, dds_instance_handle_t publication) {
  dds_builtintopic_endpoint_t* e = dds_get_matched_publication_data(reader, publication);
  if (e == nullptr) return std::nullopt;
  WriterParticipant p{e->participant_instance_handle, e->participant_key};
  dds_builtintopic_free_endpoint(e);
  return p;
}

// ---- conditions and waitsets ----------------------------------------------------------------------

GuardCondition::GuardCondition(const Participant& participant)
    : entity_(check(dds_create_guardcondition(participant.handle()), "dds_create_guardcondition", "creating a guard condition")) {}

void GuardCondition::set(bool triggered) {
  check(dds_set_guardcondition(entity_.handle(), triggered), "dds_set_guardcondition", "setting a guard condition");
}

bool GuardCondition::triggered() const {
  bool t = false;
  check(dds_read_guardcondition(entity_.handle(), &t), "dds_read_guardcondition", "reading a guard condition");
  return t;
}

bool GuardCondition::take() {
  bool t = false;
  check(dds_take_guardcondition(entity_.handle(), &t), "dds_take_guardcondition", "taking a guard condition");
  return t;
}

WaitSet::WaitSet(const Participant& participant)
    : entity_(check(dds_create_waitset(participant.handle()), "dds_create_waitset", "creating a waitset")),
      shutdown_(check(dds_create_guardcondition(participant.handle()), "dds_create_guardcondition", "creating a shutdown guard")) {
  attach(shutdown_.handle(), kShutdownToken);
}

void WaitSet::attach(dds_entity_t entity, dds_attach_t token) {
  check(dds_waitset_attach(entity_.handle(), entity, token), "dds_waitset_attach", "attaching to a waitset");
}

void WaitSet::detach(dds_entity_t entity) {
  check(dds_waitset_detach(entity_.handle(), entity), "dds_waitset_detach", "detaching from a waitset");
}

WaitResult WaitSet::wait(std::chrono::nanoseconds timeout) {
  const dds_return_t n = check(
      dds_waitset_wait(entity_.handle(), triggered_.data(), triggered_.size(), to_dds_duration(timeout)), "dds_waitset_wait",
      "waiting on a waitset");
  const std::size_t returned = std::min(static_cast<std::size_t>(n), triggered_.size());
  WaitResult result;
  std::size_t kept = 0;
  for (std::size_t i = 0; i < returned; ++i) {
    if (triggered_[i] == kShutdownToken)
      result.shutdown = true;
    else
      triggered_[kept++] = triggered_[i];
  }
  // More triggered than the array holds: the guard may be among those not returned.
  if (static_cast<std::size_t>(n) > triggered_.size() && !result.shutdown) result.shutdown = shutdown_requested();
  result.triggered = std::span<const dds_attach_t>(triggered_.data(), kept);
  return result;
}

void WaitSet::request_shutdown() {
  check(dds_set_guardcondition(shutdown_.handle(), true), "dds_set_guardcondition", "requesting shutdown");
}

bool WaitSet::shutdown_requested() const {
  bool t = false;
  check(dds_read_guardcondition(shutdown_.handle(), &t), "dds_read_guardcondition", "reading the shutdown guard");
  return t;
}

// ---- signals ------------------------------------------------------------------------------------

ShutdownOnSignal::ShutdownOnSignal(StopToken stop) : stop_(stop), on_stop_(stop_, [this] { set_guards(); }) {}

void ShutdownOnSignal::notify(const WaitSet& waitset) {
  const std::lock_guard lock(mutex_);
  guards_.push_back(waitset.shutdown_guard());
  if (stop_.stop_requested())
    check(dds_set_guardcondition(waitset.shutdown_guard(), true), "dds_set_guardcondition", "requesting shutdown on a stop");
}

void ShutdownOnSignal::set_guards() {
  const std::lock_guard lock(mutex_);
  // On the stop signal's watcher thread: nothing to throw to. A waitset already gone is skipped.
  for (const dds_entity_t guard : guards_)
    report_dds_error(dds_set_guardcondition(guard, true), "dds_set_guardcondition", "requesting shutdown on a stop", true);
}

// ---- Listener ------------------------------------------------------------------------------------

Listener::Listener(std::function<void()> on_data) : on_data_(std::move(on_data)) {
  listener_ = dds_create_listener(this);
  if (listener_ == nullptr) throw std::runtime_error("dds: creating a listener: out of resources");
  dds_lset_data_available(listener_, &Listener::on_data_available);
}

Listener::~Listener() {
  for (const dds_entity_t r : readers_)
    report_dds_error(dds_set_listener(r, nullptr), "dds_set_listener", "unsetting a listener", true);  // gone: skipped
  dds_delete_listener(listener_);
}

void Listener::attach(dds_entity_t reader) {
  check(dds_set_listener(reader, listener_), "dds_set_listener", "setting a data-available listener on reader " + std::to_string(reader));
  readers_.push_back(reader);
}

void Listener::detach_all() {
  while (!readers_.empty()) {
    const dds_entity_t r = readers_.back();
    readers_.pop_back();
    check(dds_set_listener(r, nullptr), "dds_set_listener", "unsetting the listener of reader " + std::to_string(r));
  }
}

std::optional<std::string> Listener::error() const {
  std::lock_guard lock(mutex_);
  if (error_.empty()) return std::nullopt;
  return error_;
}

void Listener::on_data_available(dds_entity_t, void* self) {
  auto* l = static_cast<Listener*>(self);
  try {
    l->on_data_();
  } catch (const std::exception& e) {
    std::lock_guard lock(l->mutex_);
    if (l->error_.empty()) l->error_ = e.what();
  } catch (...) {
    std::lock_guard lock(l->mutex_);
    if (l->error_.empty()) l->error_ = "unknown exception in a listener";
  }
}

}  // namespace tdswitch::runtime
