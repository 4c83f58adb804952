// RunMembership: a role claimed twice is refused also when the peers are discovered before the
// claimant (discovery has no order), as long as the claimant shows up within kClaimSettle of the
// node's start (settle_claims).
#include "deploy/run_membership.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "runtime/test_support.hpp"

namespace tdswitch::deploy {
namespace {

using namespace std::chrono_literals;

TEST(RunMembership, AClaimantFoundAfterThePeersIsStillRefused) {
  const std::string run = runtime::testing::unique_run_id();
  runtime::Participant plant(runtime::participant_options(run, "plant"));
  runtime::ShutdownOnSignal signals{runtime::StopToken{}};  // no stop in this test
  RunMembership member(run, "controller/diana", 0);
  std::optional<runtime::Participant> claimant;
  std::thread late([&] {
    std::this_thread::sleep_for(300ms);  // the plant is found long before
    claimant.emplace(runtime::participant_options(run, "controller/diana"));
  });
  const std::vector<std::string> peers{"plant"};
  bool found_plant = false;
  std::string refused;
  try {
    found_plant = member.wait_for(signals, peers, 5s);  // the plant is there, the claimant not yet
    member.settle_claims(peers);
  } catch (const std::runtime_error& e) {
    refused = e.what();
  }
  late.join();
  EXPECT_TRUE(found_plant);
  EXPECT_NE(refused.find("more than one participant claims controller/diana"), std::string::npos)
      << "settle_claims did not refuse controller/diana claimed twice: '" << refused << "'";
}

TEST(RunMembership, WithoutAClaimantTheWaitEndsAfterTheSettle) {
  const std::string run = runtime::testing::unique_run_id();
  runtime::Participant plant(runtime::participant_options(run, "plant"));
  runtime::ShutdownOnSignal signals{runtime::StopToken{}};  // no stop in this test
  const auto start = std::chrono::steady_clock::now();
  RunMembership member(run, "controller/diana", 0);
  const std::vector<std::string> peers{"plant"};
  EXPECT_TRUE(member.wait_for(signals, peers, 5s));
  EXPECT_TRUE(member.settle_claims(peers));
  EXPECT_GE(std::chrono::steady_clock::now() - start, RunMembership::kClaimSettle);
  EXPECT_NO_THROW(member.refuse_claimed_twice(peers));
  runtime::Participant claimant(runtime::participant_options(run, "plant"));
  const auto end = std::chrono::steady_clock::now() + 5s;  // in-process discovery: at once, but bounded
  bool refused = false;
  while (!refused && std::chrono::steady_clock::now() < end) {
    try {
      member.refuse_claimed_twice(peers);
      std::this_thread::sleep_for(10ms);
    } catch (const std::runtime_error& e) {
      refused = std::string(e.what()).find("claims plant") != std::string::npos;
    }
  }
  EXPECT_TRUE(refused) << "a second plant was not refused";
}

}  // namespace
}  // namespace tdswitch::deploy
