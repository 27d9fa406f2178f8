#include "tasksync/runtime/link_health.hpp"

#include <algorithm>
#include <cmath>

namespace tasksync {

const char* to_string(LinkState state) {
  switch (state) {
    case LinkState::kWaiting: return "waiting";
    case LinkState::kLive: return "live";
    case LinkState::kSilent: return "silent";
    case LinkState::kDropped: return "dropped";
  }
  return "?";
}

const char* to_string(LinkEvent::Kind kind) {
  switch (kind) {
    case LinkEvent::Kind::kDeadlineMissed: return "deadline_missed";
    case LinkEvent::Kind::kRecovered: return "recovered";
    case LinkEvent::Kind::kDropped: return "dropped";
    case LinkEvent::Kind::kReadmitted: return "readmitted";
  }
  return "?";
}

const char* to_string(DropCause cause) {
  switch (cause) {
    case DropCause::kNone: return "none";
    case DropCause::kLiveliness: return "liveliness_lost";
    case DropCause::kStale: return "stale";
    case DropCause::kPeer: return "peer_dropped";
  }
  return "?";
}

LinkHealth::LinkHealth(const FailurePolicy& policy, double dt, bool joining)
    : policy_(policy),
      dt_(dt),
      ramp_(dt / policy.fade),
      state_(joining ? LinkState::kDropped : LinkState::kWaiting),
      hears_(!joining) {
  policy_.check(dt);
}

void LinkHealth::log(double t, LinkEvent::Kind kind, DropCause cause) {
  if (event_total_ < kMaxEvents) events_[event_total_] = {kind, t, cause};
  ++event_total_;
  ++counts_[static_cast<int>(kind)];
}

double LinkHealth::update(double t, double staleness, bool alive, bool heard) {
  const bool arrived = !std::isnan(staleness);
  const bool fresh = arrived && staleness <= policy_.deadline;
  advance(t, staleness, fresh, alive, heard);
  // A neighbour is told it is heard unless this side has dropped it and hears nothing fresh:
  // so a drop is mirrored, a passing deadline miss is not, and two dropped sides that both
  // receive fresh data again learn it from each other.
  hears_ = state_ != LinkState::kDropped || fresh;
  return weight_;
}

void LinkHealth::advance(double t, double staleness, bool fresh, bool alive, bool heard) {
  switch (state_) {
    case LinkState::kWaiting:
      // The first sample starts the edge at full weight: the paper's setting at t = 0.
      if (!std::isnan(staleness)) {
        state_ = LinkState::kLive;
        weight_ = 1.0;
      }
      return;
    case LinkState::kLive:
    case LinkState::kSilent: {
      DropCause cause = DropCause::kNone;
      if (!alive) cause = DropCause::kLiveliness;
      else if (!heard) cause = DropCause::kPeer;
      else if (staleness > policy_.drop_after) cause = DropCause::kStale;
      if (cause != DropCause::kNone) {
        state_ = LinkState::kDropped;
        weight_ = 0.0;
        ready_since_ = -1.0;
        log(t, LinkEvent::Kind::kDropped, cause);
        return;
      }
      if (state_ == LinkState::kLive && !fresh) {
        state_ = LinkState::kSilent;
        log(t, LinkEvent::Kind::kDeadlineMissed);
      } else if (state_ == LinkState::kSilent && fresh) {
        state_ = LinkState::kLive;
        log(t, LinkEvent::Kind::kRecovered);
      }
      weight_ = std::clamp(weight_ + (state_ == LinkState::kLive ? ramp_ : -ramp_), 0.0, 1.0);
      return;
    }
    case LinkState::kDropped:
      dropped_seconds_ += dt_;
      if (!(fresh && alive && heard)) {
        ready_since_ = -1.0;
      } else if (ready_since_ < 0.0) {
        ready_since_ = t;
      } else if (t - ready_since_ >= policy_.readmit_after - 1e-9) {
        state_ = LinkState::kLive;
        log(t, LinkEvent::Kind::kReadmitted);
      }
      return;
  }
}

}  // namespace tasksync
