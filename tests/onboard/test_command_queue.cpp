// CommandQueue: one command in flight, re-sent with confirmation++ after the timeout, at most
// `attempts` sends; TEMPORARILY_REJECTED retried after the delay; IN_PROGRESS waits; every
// command ends as exactly one result; ACKs for other commands are ignored.
#include <act/onboard/command_queue.hpp>

#include "check.hpp"

using namespace act::onboard;
namespace mav = act::mavlink;

namespace {
mav::CommandLong cmd(mav::MavCmd c) {
  mav::CommandLong x;
  x.command = mav::raw(c);
  return x;
}
mav::CommandAck ack(mav::MavCmd c, mav::MavResult r) {
  mav::CommandAck a;
  a.command = mav::raw(c);
  a.result = static_cast<std::uint8_t>(r);
  return a;
}
}  // namespace

int main() {
  mav::CommandLong out;
  CommandResult res;
  // ---- no ACK: re-sent every 0.5 s with confirmation 0, 1, 2, ...; timed_out after 5 sends.
  {
    CommandQueue q;
    ACT_CHECK(q.push(cmd(mav::MavCmd::component_arm_disarm), 7));
    int sends = 0;
    for (int ms = 0; ms <= 4000; ms += 10) {
      if (q.due(ms * 1e-3, out)) {
        ACT_CHECK(out.confirmation == sends);
        ++sends;
      }
    }
    ACT_CHECK(sends == 5);
    ACT_CHECK(q.pop_result(res) && res.outcome == CommandOutcome::timed_out && res.tag == 7 && res.sends == 5);
    ACT_CHECK(q.empty() && !q.pop_result(res));
  }
  // ---- one in flight: the second waits for the first's ACK; a foreign ACK changes nothing.
  {
    CommandQueue q;
    q.push(cmd(mav::MavCmd::set_message_interval));
    q.push(cmd(mav::MavCmd::request_message));
    ACT_CHECK(q.due(0.0, out) && out.command == 511);
    ACT_CHECK(!q.due(0.1, out));
    ACT_CHECK(!q.on_ack(ack(mav::MavCmd::nav_land, mav::MavResult::accepted), 0.1));
    ACT_CHECK(q.on_ack(ack(mav::MavCmd::set_message_interval, mav::MavResult::accepted), 0.1));
    ACT_CHECK(q.due(0.1, out) && out.command == 512);
    ACT_CHECK(q.on_ack(ack(mav::MavCmd::request_message, mav::MavResult::denied), 0.2));
    ACT_CHECK(q.pop_result(res) && res.outcome == CommandOutcome::accepted && res.command == 511);
    ACT_CHECK(q.pop_result(res) && res.outcome == CommandOutcome::refused && res.result == mav::MavResult::denied);
  }
  // ---- TEMPORARILY_REJECTED: re-sent after retry_delay_s, then accepted; busy after too many.
  {
    CommandQueue q;
    q.push(cmd(mav::MavCmd::do_set_mode));
    ACT_CHECK(q.due(0.0, out));
    q.on_ack(ack(mav::MavCmd::do_set_mode, mav::MavResult::temporarily_rejected), 0.05);
    ACT_CHECK(!q.due(0.3, out));
    ACT_CHECK(q.due(0.56, out) && out.confirmation == 0);
    q.on_ack(ack(mav::MavCmd::do_set_mode, mav::MavResult::accepted), 0.6);
    ACT_CHECK(q.pop_result(res) && res.outcome == CommandOutcome::accepted && res.sends == 2);
    CommandQueueParams p;
    p.temporary_retries = 2;
    CommandQueue b(p);
    b.push(cmd(mav::MavCmd::do_set_mode));
    double t = 0;
    int n = 0;
    while (!b.empty() && t < 10) {
      if (b.due(t, out)) {
        ++n;
        b.on_ack(ack(mav::MavCmd::do_set_mode, mav::MavResult::temporarily_rejected), t);
      }
      t += 0.01;
    }
    ACT_CHECK(n == 3);
    ACT_CHECK(b.pop_result(res) && res.outcome == CommandOutcome::busy);
  }
  // ---- IN_PROGRESS: no re-send, the final ACK ends it; too long: timed_out.
  {
    CommandQueue q;
    q.push(cmd(mav::MavCmd::nav_takeoff));
    ACT_CHECK(q.due(0.0, out));
    q.on_ack(ack(mav::MavCmd::nav_takeoff, mav::MavResult::in_progress), 0.1);
    ACT_CHECK(!q.due(2.0, out));
    q.on_ack(ack(mav::MavCmd::nav_takeoff, mav::MavResult::accepted), 3.0);
    ACT_CHECK(q.pop_result(res) && res.outcome == CommandOutcome::accepted);
    q.push(cmd(mav::MavCmd::nav_takeoff));
    q.due(0.0, out);
    q.on_ack(ack(mav::MavCmd::nav_takeoff, mav::MavResult::in_progress), 0.1);
    ACT_CHECK(!q.due(11.0, out));
    ACT_CHECK(q.pop_result(res) && res.outcome == CommandOutcome::timed_out);
  }
  // ---- clear() cancels; a full queue refuses.
  {
    CommandQueue q;
    for (std::size_t i = 0; i < CommandQueue::capacity; ++i) ACT_CHECK(q.push(cmd(mav::MavCmd::request_message)));
    ACT_CHECK(!q.push(cmd(mav::MavCmd::nav_land)));
    q.clear(1.0);
    ACT_CHECK(q.empty());
    int cancelled = 0;
    while (q.pop_result(res)) cancelled += res.outcome == CommandOutcome::cancelled;
    ACT_CHECK(cancelled == static_cast<int>(CommandQueue::capacity));
  }
  {
    CommandQueueParams p;
    p.attempts = 0;
    ACT_CHECK_THROWS(CommandQueue{p}, act::InvalidParameter, "attempts");
  }
  return act::test::finish();
}
