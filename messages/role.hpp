#pragma once
// A process's role in a deployed run: "plant", "controller/<agent>", "switch/<unit>" (an agent, or
// "team"), "monitor", "launcher". Its text is what goes on the wire (the participant's identity in
// USER_DATA, LoopStats' role, the sender checks) and names the node's files (OUT/nodes/<role>.json,
// its checkpoints, its log): the same strings everywhere, made and read in one place. No DDS.
#include <algorithm>
#include <stdexcept>
#include <string>
#include <string_view>

namespace tdswitch::msg {

enum class RoleKind { kPlant, kController, kSwitch, kMonitor, kLauncher };

class Role {
 public:
  static Role plant() { return Role(RoleKind::kPlant); }
  static Role controller(std::string agent) { return named(RoleKind::kController, std::move(agent)); }
  static Role switch_unit(std::string unit) { return named(RoleKind::kSwitch, std::move(unit)); }
  static Role monitor() { return Role(RoleKind::kMonitor); }
  static Role launcher() { return Role(RoleKind::kLauncher); }

  // The role a text names; std::invalid_argument saying what is wrong otherwise.
  static Role parse(std::string_view text) {
    const auto slash = text.find('/');
    const std::string_view head = text.substr(0, slash);
    const std::string name = slash == std::string_view::npos ? std::string() : std::string(text.substr(slash + 1));
    if (head == "controller" || head == "switch") {
      if (slash == std::string_view::npos) throw malformed(text, "gives no name after '" + std::string(head) + "/'");
      return head == "controller" ? controller(name) : switch_unit(name);
    }
    if (slash != std::string_view::npos) throw malformed(text, "only controller/ and switch/ take a name");
    if (head == "plant") return plant();
    if (head == "monitor") return monitor();
    if (head == "launcher") return launcher();
    throw malformed(text, "is none of plant, controller/<agent>, switch/<unit>, monitor, launcher");
  }

  RoleKind kind() const { return kind_; }
  const std::string& name() const { return name_; }  // the agent or unit; empty for the others

  std::string to_string() const {
    switch (kind_) {
      case RoleKind::kPlant: return "plant";
      case RoleKind::kController: return "controller/" + name_;
      case RoleKind::kSwitch: return "switch/" + name_;
      case RoleKind::kMonitor: return "monitor";
      case RoleKind::kLauncher: return "launcher";
    }
    return {};
  }
  // As a file or folder name: "/" as "-" (controller-diana).
  std::string file_name() const {
    std::string text = to_string();
    if (const auto slash = text.find('/'); slash != std::string::npos) text[slash] = '-';
    return text;
  }

  bool operator==(const Role&) const = default;

 private:
  explicit Role(RoleKind kind) : kind_(kind) {}
  Role(RoleKind kind, std::string name) : kind_(kind), name_(std::move(name)) {}
  static Role named(RoleKind kind, std::string name) {
    const char* head = kind == RoleKind::kController ? "controller/" : "switch/";
    if (name.empty()) throw malformed(head, "gives no name");
    if (std::find(name.begin(), name.end(), '/') != name.end()) throw malformed(head + name, "has a '/' in its name");
    return Role(kind, std::move(name));
  }
  static std::invalid_argument malformed(std::string_view text, const std::string& why) {
    return std::invalid_argument("role '" + std::string(text) + "' " + why);
  }
  RoleKind kind_;
  std::string name_;
};

}  // namespace tdswitch::msg
