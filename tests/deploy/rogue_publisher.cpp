// A rogue publisher for the deploy tests (not a test itself):
//   rogue_publisher RUN AGENT SECONDS [DOMAIN [ROLE [PERIOD_S]]]
// joins RUN's partition as "tdswitch:RUN:ROLE" (default "rogue"; "controller/diana" makes it a
// second participant claiming that role; PERIOD_S > 0: the real-time QoS of a run with that period,
// so that its observations and commands match the nodes' deadline QoS) and attacks every topic of the run, as an attacker with
// a DDS participant of its own would (issue 13). On the observations of AGENT it sees:
//   AgentCommand      NaN, +inf, 1e6, another run, a far episode or step, an unknown agent, and a
//                     plausible command with the right episode and step numbers (every 4th step)
//   AgentObservation  NaN inputs, and a plausible observation of the next step (20 of each)
//   EpisodeReport     per episode: NaN mean and negative std, td_mean 1e300 / td_std -1 / td_count
//                     2^63-1, and a plausible report of the episode being played (early)
//   SwitchDecision    per episode: a plausible decision for the next episode (early) and a far one
//   EpisodeStart      per episode: a far episode number, and the plant's start re-sent with every
//                     learning flag flipped
// No node may apply any of it or end because of it. Ends after SECONDS or on SIGTERM/SIGINT
// (exit 0); prints how many it sent of each. Errors: exit 2.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <limits>
#include <string>
#include <vector>

#include "runtime/discovery.hpp"
#include "runtime/topics.hpp"

using namespace tdswitch::runtime;

int main(int argc, char** argv) {
  if (argc < 4 || argc > 7) {
    std::fprintf(stderr, "usage: rogue_publisher RUN AGENT SECONDS [DOMAIN [ROLE [PERIOD_S]]]\n");
    return 2;
  }
  try {
    const std::string run = argv[1];
    const std::string agent = argv[2];
    std::string other_run = run + "-other";
    const std::string role = argc >= 6 ? argv[5] : "rogue";
    const double period_s = argc == 7 ? std::stod(argv[6]) : 0.0;
    // The nodes' step-path QoS: no deadline QoS unless a run sets deploy.deadline_qos.
    const Pacing pacing = step_qos_pacing(period_s > 0 ? Pacing::kRealtime : Pacing::kLockstep, false);
    const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(period_s * 1e9));
    StopSignal stop;
    ShutdownOnSignal signals(stop.token());
    const dds_domainid_t domain = argc >= 5 ? static_cast<dds_domainid_t>(std::stoul(argv[4])) : 0;
    Participant participant(participant_options(run, role, domain));
    Publisher publisher(participant, partition_qos(run));
    Publisher agent_publisher(participant, agent_partition_qos(run, agent));  // where the plant reads AGENT
    Subscriber subscriber(participant, partition_qos(run));
    Subscriber agent_subscriber(participant, agent_partition_qos(run, agent));  // where AGENT's controller reads
    auto obs_topic = make_topic<tdswitch_msg_AgentObservation>(participant, pacing, period);
    auto cmd_topic = make_topic<tdswitch_msg_AgentCommand>(participant, pacing, period);
    auto report_topic = make_topic<tdswitch_msg_EpisodeReport>(participant);
    auto decision_topic = make_topic<tdswitch_msg_SwitchDecision>(participant);
    auto start_topic = make_topic<tdswitch_msg_EpisodeStart>(participant);
    auto reader = make_reader(agent_subscriber, obs_topic, pacing, period);
    auto start_reader = make_reader(subscriber, start_topic);
    auto writer = make_writer(agent_publisher, cmd_topic, pacing, period);
    auto obs_writer = make_writer(agent_publisher, obs_topic, pacing, period);
    auto report_writer = make_writer(agent_publisher, report_topic);
    auto decision_writer = make_writer(publisher, decision_topic);
    auto start_writer = make_writer(publisher, start_topic);
    WaitSet waitset(participant);
    signals.notify(waitset);
    waitset.attach(reader, 1);
    waitset.attach(start_reader, 2);
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(std::stoi(argv[3]));
    unsigned long long sent = 0, seen = 0, nan_observations = 0, next_observations = 0, bad_reports = 0,
                       decisions = 0, starts = 0;
    int last_reported = 0, last_started = 0;
    constexpr int kFar = 1000000;
    std::vector<double> nan_values;
    std::vector<tdswitch_msg_AgentLearning> flipped;
    while (std::chrono::steady_clock::now() < end) {
      const auto w = waitset.wait(std::chrono::milliseconds(200));
      if (w.shutdown) break;
      start_reader.take_each([&](const tdswitch_msg_EpisodeStart& s, const dds_sample_info_t&) {
        if (s.episode <= last_started || s.episode >= kFar) return;  // ours come back too
        last_started = s.episode;
        tdswitch_msg_EpisodeStart copy = s;  // the plant's, with every learning flag flipped
        flipped.assign(s.learning._buffer, s.learning._buffer + s.learning._length);
        for (auto& l : flipped) l.learning_on = !l.learning_on;
        copy.learning._buffer = flipped.data();
        start_writer.write(copy);
        copy.episode = kFar;  // far ahead: must not make the controllers ignore later episodes
        start_writer.write(copy);
        starts += 2;
      });
      reader.take_each([&](const tdswitch_msg_AgentObservation& o, const dds_sample_info_t&) {
        if (agent != o.agent) return;
        ++seen;
        if (o.episode > last_reported) {  // once per episode, as the episode begins
          last_reported = o.episode;
          tdswitch_msg_EpisodeReport r{};
          r.agent = const_cast<char*>(agent.c_str());
          r.run = const_cast<char*>(run.c_str());
          r.episode = o.episode;
          r.outcome = const_cast<char*>("success");
          r.td_mean = std::numeric_limits<double>::quiet_NaN();
          r.td_std = -1.0;
          r.td_count = 10;
          r.steps = 10;
          report_writer.write(r);
          r.td_mean = 1e300;
          r.td_count = std::numeric_limits<std::int64_t>::max();
          report_writer.write(r);
          r.td_mean = 0.25;  // plausible, but the episode is still being played
          r.td_std = 0.5;
          r.td_count = 1;
          r.steps = 1;
          report_writer.write(r);
          bad_reports += 3;
          tdswitch_msg_SwitchDecision d{};
          d.agent = const_cast<char*>(agent.c_str());
          d.run = const_cast<char*>(run.c_str());
          d.episode = o.episode + 1;  // early: the plant has not reached its decision point
          d.learning_on = true;
          d.hlp_output = 0.875;
          d.hlp_reward = 3.5;
          decision_writer.write(d);
          d.episode = kFar;
          decision_writer.write(d);
          decisions += 2;
        }
        if (nan_observations < 20 && seen % 7 == 3) {  // a few: each may cost the plant a 100 ms resend
          tdswitch_msg_AgentObservation bad = o;
          nan_values.assign(o.observation._length, std::numeric_limits<double>::quiet_NaN());
          bad.observation._buffer = nan_values.data();
          obs_writer.write(bad);
          ++nan_observations;
        }
        if (next_observations < 20 && seen % 7 == 5) {  // plausible, one step ahead of the plant
          tdswitch_msg_AgentObservation next = o;
          next.step = o.step + 1;
          next.status = tdswitch_msg_STEP_RUNNING;
          obs_writer.write(next);
          ++next_observations;
        }
        if (seen % 4 != 1) return;  // every 4th step: enough to count, not a flood
        tdswitch_msg_AgentCommand c{};
        c.agent = const_cast<char*>(agent.c_str());
        c.run = const_cast<char*>(run.c_str());
        c.episode = o.episode;
        c.step = o.step;
        c.action = 0.123;  // plausible, with the right numbers: must not displace the genuine one
        writer.write(c);
        const double bad[] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(), 1e6};
        for (double a : bad) {
          c.action = a;
          writer.write(c);
        }
        c.action = 0.123;
        c.run = other_run.data();
        writer.write(c);
        c.run = const_cast<char*>(run.c_str());
        c.episode = o.episode + 100000;  // far off: a lagging rogue must not hit a real step
        writer.write(c);
        c.episode = o.episode;
        c.step = o.step + 100000;
        writer.write(c);
        c.step = o.step;
        c.agent = const_cast<char*>("mallory");
        writer.write(c);
        sent += 8;
      });
    }
    std::printf("rogue_publisher (%s): saw %llu observations, sent %llu commands, %llu NaN and %llu next-step "
                "observations, %llu reports, %llu decisions, %llu starts\n",
                role.c_str(), seen, sent, nan_observations, next_observations, bad_reports, decisions, starts);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rogue_publisher: %s\n", e.what());
    return 2;
  }
}
