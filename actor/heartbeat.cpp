#include "actor/heartbeat.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <random>

namespace copo::learner {

using Clock = std::chrono::steady_clock;

uint64_t new_incarnation() {
  std::random_device rd;
  return (uint64_t(rd()) << 32) ^ rd() ^ uint64_t(::getpid());
}

std::string host_name() {
  char buf[256] = {};
  if (::gethostname(buf, sizeof buf - 1) != 0) return "";
  return buf;
}

HeartbeatPublisher::HeartbeatPublisher(eprosima::fastdds::dds::DataWriter* writer,
                                       const wire::Heartbeat& base,
                                       std::chrono::milliseconds period)
    : writer_(writer), period_(period), state_(base) {
  state_.schema_version(wire::kSchemaVersion);
  if (state_.host().empty()) state_.host(host_name().substr(0, 64));
  if (state_.pid() == 0) state_.pid(static_cast<uint32_t>(::getpid()));
  thread_ = std::thread([this] { loop(); });
}

HeartbeatPublisher::~HeartbeatPublisher() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stopping_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void HeartbeatPublisher::send(bool finished) {
  wire::Heartbeat h;
  {
    std::lock_guard<std::mutex> lock(state_mu_);
    h = state_;
  }
  h.finished(finished);
  writer_->write(&h);  // best effort: the next one replaces a lost one
}

void HeartbeatPublisher::loop() {
  std::unique_lock<std::mutex> lock(mu_);
  while (!stopping_) {
    lock.unlock();
    send(false);
    lock.lock();
    cv_.wait_for(lock, period_, [&] { return stopping_; });
  }
}

void HeartbeatPublisher::finish() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stopping_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
  for (int i = 0; i < 5; ++i) {
    send(true);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

void PeerMonitor::on_data_available(eprosima::fastdds::dds::DataReader* reader) {
  eprosima::fastdds::dds::SampleInfo info;
  wire::Heartbeat h;
  while (reader->take_next_sample(&h, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    std::lock_guard<std::mutex> lock(mu_);
    if (h.schema_version() != wire::kSchemaVersion || h.run_id() != run_id_ ||
        h.config_digest() != digest_ || (h.role() != wire::ACTOR && h.role() != wire::LEARNER)) {
      ++foreign_;
      continue;
    }
    PeerStatus& p = peers_[{static_cast<int>(h.role()), static_cast<long>(h.id())}];
    p.role = h.role();
    p.id = h.id();
    p.last_heard = Clock::now();
    p.last = h;
    if (h.role() == wire::LEARNER && h.finished()) learner_finished_ = true;
  }
}

int PeerMonitor::alive(wire::Role role, std::chrono::milliseconds timeout) const {
  return static_cast<int>(alive_ids(role, timeout).size());
}

std::set<long> PeerMonitor::alive_ids(wire::Role role, std::chrono::milliseconds timeout) const {
  std::lock_guard<std::mutex> lock(mu_);
  const auto now = Clock::now();
  std::set<long> ids;
  for (const auto& [key, p] : peers_)
    if (p.role == role && now - p.last_heard <= timeout) ids.insert(p.id);
  return ids;
}

bool PeerMonitor::learner_finished() const {
  std::lock_guard<std::mutex> lock(mu_);
  return learner_finished_;
}

long PeerMonitor::foreign() const {
  std::lock_guard<std::mutex> lock(mu_);
  return foreign_;
}

std::vector<PeerStatus> PeerMonitor::peers() const {
  std::lock_guard<std::mutex> lock(mu_);
  std::vector<PeerStatus> out;
  for (const auto& [key, p] : peers_) out.push_back(p);
  return out;
}

double PeerMonitor::actor_busy_fraction(std::chrono::milliseconds timeout) const {
  std::lock_guard<std::mutex> lock(mu_);
  const auto now = Clock::now();
  double sum = 0;
  int n = 0;
  for (const auto& [key, p] : peers_) {
    if (p.role != wire::ACTOR || now - p.last_heard > timeout) continue;
    const double f = p.last.busy_fraction();
    sum += std::isfinite(f) ? std::clamp(f, 0.0, 1.0) : 0.0;
    ++n;
  }
  return n > 0 ? sum / n : 0.0;
}

std::vector<std::string> PeerMonitor::changes(std::chrono::milliseconds timeout) {
  std::lock_guard<std::mutex> lock(mu_);
  const auto now = Clock::now();
  std::vector<std::string> out;
  for (auto& [key, p] : peers_) {
    const bool alive = now - p.last_heard <= timeout;
    if (alive == p.alive) continue;
    p.alive = alive;
    const std::string who =
        (p.role == wire::LEARNER ? std::string("learner") : "actor " + std::to_string(p.id));
    if (alive) {
      out.push_back(who + " up");
    } else {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.1f",
                    std::chrono::duration<double>(now - p.last_heard).count());
      out.push_back(who + " gone: no heartbeat for " + buf + " s");
    }
  }
  return out;
}

}  // namespace copo::learner
