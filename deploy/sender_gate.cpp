#include "deploy/sender_gate.hpp"

namespace tdswitch::deploy {

const SenderGate::Seen* SenderGate::find(dds_entity_t reader, dds_instance_handle_t publication) {
  for (const auto& s : seen_)
    if (s.publication == publication) return &s;
  const auto writer = runtime::writer_participant(reader, publication);
  if (!writer) return nullptr;  // no longer matched: nothing to bind it to
  auto role = barrier_.role_of(writer->handle, writer->key);
  if (!role) {
    barrier_.update();  // endpoint discovery may overtake the participant's own sample here
    role = barrier_.role_of(writer->handle, writer->key);
  }
  if (!role) {
    // Not cached: its participant may still be on its way to the barrier. A flood of strangers
    // costs a lookup each, which only the flood pays for.
    stranger_ = {publication, writer->handle, ""};
    return &stranger_;
  }
  seen_.push_back({publication, writer->handle, std::move(*role)});
  return &seen_.back();
}

bool SenderGate::accept(dds_entity_t reader, dds_instance_handle_t publication, std::string_view role,
                        DropCounters& drops) {
  const Seen* s = find(reader, publication);
  if (s == nullptr || s->role != role) {
    ++drops.foreign_writer;
    drops.add_foreign_role(s == nullptr || s->role.empty() ? std::string("(no role of this run)") : s->role);
    return false;
  }
  for (const auto& b : bound_)
    if (b.role == role) {
      if (b.participant == s->participant) return true;
      ++drops.foreign_writer;
      drops.add_foreign_role(s->role + " (a second participant)");
      return false;
    }
  bound_.push_back({std::string(role), s->participant});
  return true;
}

}  // namespace tdswitch::deploy
