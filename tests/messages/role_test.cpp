// messages/role: the texts on the wire, parsed back to the same role; malformed ones refused by name.
#include "messages/role.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace tdswitch::msg {
namespace {

TEST(Role, TheTextsAreThoseOnTheWire) {
  EXPECT_EQ(Role::plant().to_string(), "plant");
  EXPECT_EQ(Role::controller("diana").to_string(), "controller/diana");
  EXPECT_EQ(Role::switch_unit("team").to_string(), "switch/team");
  EXPECT_EQ(Role::monitor().to_string(), "monitor");
  EXPECT_EQ(Role::launcher().to_string(), "launcher");
}

TEST(Role, ParseGivesBackTheRoleOfEachText) {
  for (const Role& r : {Role::plant(), Role::controller("diana"), Role::switch_unit("team"), Role::monitor(),
                        Role::launcher()})
    EXPECT_EQ(Role::parse(r.to_string()), r) << r.to_string();
  const Role c = Role::parse("controller/iris");
  EXPECT_EQ(c.kind(), RoleKind::kController);
  EXPECT_EQ(c.name(), "iris");
  EXPECT_NE(Role::parse("switch/iris"), c);
}

TEST(Role, FileNamesHaveADashForTheSlash) {
  EXPECT_EQ(Role::controller("diana").file_name(), "controller-diana");
  EXPECT_EQ(Role::plant().file_name(), "plant");
}

void expect_refused(const std::string& text, const std::string& part) {
  try {
    (void)Role::parse(text);
    ADD_FAILURE() << "'" << text << "' was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

TEST(Role, MalformedTextsAreRefusedSayingWhy) {
  expect_refused("controller", "no name");
  expect_refused("controller/", "no name");
  expect_refused("switch/a/b", "'/'");
  expect_refused("plant/x", "only controller/ and switch/");
  expect_refused("driver", "none of plant");
  expect_refused("", "none of plant");
  EXPECT_THROW(Role::controller(""), std::invalid_argument);
}

}  // namespace
}  // namespace tdswitch::msg
