// feeler_fleet_robot: one simulated robot of a fleet that shares its experience over MQTT (docs/fleet.md).
// It probes seeded simulated objects (paper III), learns each outcome into its journal, corrects a record when
// it gets stuck (paper II.G), publishes each acknowledged event with QoS 1, and merges what its peers publish.
//
//   feeler_fleet_robot --name NAME --journal FILE [--port P] [--seed S] [--encounters N] [--interval-ms MS]
//                      [--ack-log FILE] [--crash-at ack:N|publish:N|merge:N] [--host H] [--prefix TOPIC]
//   feeler_fleet_robot --canonical-dump FILE     # MemoryMerge's canonical text of a journal
//
// It runs until SIGTERM or SIGINT once its encounters are done ("encounters done" on stdout), merging on.
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <feeler/cloud/region.hpp>
#include <feeler/cloud/voxel_grid.hpp>
#include <feeler/core/random.hpp>
#include <feeler/descriptor/descriptor.hpp>
#include <feeler/descriptor/local_geometry.hpp>
#include <feeler/sim/depth_camera.hpp>
#include <feeler/sim/object_kind.hpp>
#include <feeler/sim/scene.hpp>

#include "crash_plan.hpp"
#include "mqtt_link.hpp"
#include "replica.hpp"

namespace {

using namespace feeler;
using namespace feeler::fleet;

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

double now_s() { return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count(); }
std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

struct Options {
  std::string name, journal, ack_log, host = "127.0.0.1", prefix = "feeler/fleet", crash_at;
  int port = 1883;
  std::uint64_t seed = 1;
  int encounters = 10;
  int interval_ms = 100;
};

// Robot names are topic levels and client ids: no MQTT wildcards or separators.
bool valid_name(const std::string& s) {
  return !s.empty() && s.size() <= 64 && std::all_of(s.begin(), s.end(), [](unsigned char c) {
    return std::isalnum(c) || c == '_' || c == '-' || c == '.';
  });
}

// The kinds the robots meet, with the antenna's verdict: flimsy canes let it through but stop the robot.
constexpr sim::ObjectKind kKinds[] = {sim::ObjectKind::Shrub,       sim::ObjectKind::Rock,
                                      sim::ObjectKind::TallPlants,  sim::ObjectKind::Wall,
                                      sim::ObjectKind::SmallShrub,  sim::ObjectKind::HorizontalLogs,
                                      sim::ObjectKind::FlimsyCanes, sim::ObjectKind::BigPlant};
bool antenna_passes(sim::ObjectKind k) { return sim::is_traversable(k) || k == sim::ObjectKind::FlimsyCanes; }

class Robot {
 public:
  explicit Robot(const Options& o)
      : o_(o),
        crash_(o.crash_at),
        replica_(o.journal, o.name, geometry_.layout()),
        link_({o.host, o.port, "feeler-" + o.name, o.prefix + "/+/records/#"},
              [this] { crash_.reached(CrashPlan::Point::Publish); }) {
    load_confirmed();
    if (!o_.ack_log.empty()) {
      ack_fd_ = ::open(o_.ack_log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
      if (ack_fd_ < 0) throw std::runtime_error("cannot open the ack log '" + o_.ack_log + "'");
    }
    confirmed_fd_ = ::open((o_.journal + ".published").c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (confirmed_fd_ < 0) throw std::runtime_error("cannot open '" + o_.journal + ".published'");
  }
  ~Robot() {
    if (ack_fd_ >= 0) ::close(ack_fd_);
    if (confirmed_fd_ >= 0) ::close(confirmed_fd_);
  }

  int run() {
    std::printf("%s: journal %s holds %zu records; %zu own events to confirm\n", o_.name.c_str(), o_.journal.c_str(),
                replica_.memory().size(), unconfirmed());
    std::fflush(stdout);
    link_.start();
    for (int i = 0; i < o_.encounters && !g_stop; ++i) {
      service(std::chrono::milliseconds(0));
      encounter(i);
      const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(o_.interval_ms);
      while (!g_stop && std::chrono::steady_clock::now() < until) service(std::chrono::milliseconds(20));
    }
    std::printf("%s: encounters done\n", o_.name.c_str());
    std::fflush(stdout);
    while (!g_stop) service(std::chrono::milliseconds(100));
    link_.stop();
    service(std::chrono::milliseconds(0));  // what arrived before the disconnect
    report();
    return 0;
  }

 private:
  // One object met, paper Fig. 3 reduced: recall, probe when unsure or novel, learn, correct when stuck.
  void encounter(int i) {
    SplitMix64 rng = SplitMix64::derived(o_.seed, static_cast<std::uint64_t>(i));
    const sim::ObjectKind kind = kKinds[rng.next() % std::size(kKinds)];
    const std::uint64_t object_seed = o_.seed * 1000 + static_cast<std::uint64_t>(i);
    const std::vector<float> d = describe(kind, object_seed);
    std::optional<RecordId> record = own_record_with(d);  // learned before a crash: the same view, not again
    Label label;
    if (record) {
      const std::optional<Record> held = replica_.memory().find(*record);
      if (!held) return;  // learned, then forgotten on purpose (feeler_memory forget): not learned again
      label = held->label;
    } else {
      const Recall r = replica_.memory().recall(d);
      const bool sure = replica_.memory().size() >= 5 && r.confidence >= 0.8f && r.novelty <= 2.0f;
      if (sure) {
        label = r.label;
        ++recalled_;
        if (label == Label::Traversable)
          for (const Neighbor& n : r.neighbors)
            if (n.label == Label::Traversable) {
              record = n.id;  // the record that would be blamed for getting stuck
              break;
            }
      } else {
        label = antenna_passes(kind) ? Label::Traversable : Label::NotTraversable;
        const FleetEvent e = replica_.learn(d, label, now_s());
        record = e.origin_id;  // this robot's records keep their id
        acknowledged(e);
      }
    }
    if (label == Label::Traversable && !sim::is_traversable(kind) && record &&
        replica_.memory().find(*record)->label == Label::Traversable)
      acknowledged(replica_.correct(*record, Label::NotTraversable, now_s()));
  }

  std::vector<float> describe(sim::ObjectKind kind, std::uint64_t seed) {
    const sim::Scene scene = sim::make_scene(kind, seed);
    const Cloud<float> frame = camera_.render(scene.world, scene.T_world_camera, seed);
    Cloud<float> object = voxels_.downsample(frame, reach_).centroids;
    for (auto& p : object) p.y() -= 0.3f;  // the ground frame: the camera is 0.3 m up
    return feeler::describe(geometry_, object);
  }

  std::optional<RecordId> own_record_with(const std::vector<float>& d) const {
    for (const auto& [id, events] : replica_.authored())
      if (id.first == o_.name && events.front().kind == JournalEvent::Kind::Add && events.front().descriptor == d)
        return id.second;
    return std::nullopt;
  }

  // The local acknowledgement is done (journalled and synced); log it, then publish.
  void acknowledged(const FleetEvent& e) {
    if (ack_fd_ >= 0) {
      const std::string line = std::string(e.kind == JournalEvent::Kind::Add ? "add" : "relabel") + ' ' + e.origin +
                               ' ' + std::to_string(e.origin_id) + ' ' + std::to_string(e.time.wall_ns) + ' ' +
                               std::to_string(e.time.counter) + ' ' + e.time.origin + '\n';
      if (::write(ack_fd_, line.data(), line.size()) != static_cast<ssize_t>(line.size()) || ::fdatasync(ack_fd_) != 0)
        throw std::runtime_error("cannot write the ack log");
    }
    crash_.reached(CrashPlan::Point::Ack);
    publish({e.origin, e.origin_id});
  }

  // The topic of a record's events by this robot carries all of them, retained: the broker keeps the latest
  // state of every (author, record) for robots that connect later.
  void publish(const Identity& id) {
    const std::vector<FleetEvent>& events = replica_.authored().at(id);
    const auto payload = encode_message(replica_.fingerprint(), events);
    const std::string topic = o_.prefix + '/' + o_.name + "/records/" + id.first + '/' + std::to_string(id.second);
    const auto mid = link_.publish(topic, payload, /*retain=*/true);
    if (!mid) return;  // not connected: published again on connect
    std::vector<EventTime>& clocks = inflight_[*mid];
    for (const FleetEvent& e : events) clocks.push_back(e.time);
    ++published_;
    published_bytes_ += payload.size();
  }

  // The outbox is the journal: every own event whose PUBACK was not recorded is published again.
  void publish_unconfirmed() {
    std::set<EventTime> flying;
    for (const auto& [mid, clocks] : inflight_) flying.insert(clocks.begin(), clocks.end());
    for (const auto& [id, events] : replica_.authored())
      for (const FleetEvent& e : events)
        if (!confirmed_.count(e.time) && !flying.count(e.time)) {
          publish(id);
          break;
        }
  }
  std::size_t unconfirmed() const {
    std::size_t n = 0;
    for (const auto& [id, events] : replica_.authored())
      for (const FleetEvent& e : events) n += !confirmed_.count(e.time);
    return n;
  }

  // Confirmations live beside the journal, unsynced: one lost only means a harmless republication.
  void load_confirmed() {
    std::ifstream in(o_.journal + ".published");
    std::int64_t wall;
    std::uint32_t counter;
    while (in >> wall >> counter) confirmed_.insert(EventTime{wall, counter, o_.name});
  }
  void confirm(int mid) {
    const auto it = inflight_.find(mid);
    if (it == inflight_.end()) return;
    std::string lines;
    for (const EventTime& t : it->second)
      if (confirmed_.insert(t).second) lines += std::to_string(t.wall_ns) + ' ' + std::to_string(t.counter) + '\n';
    inflight_.erase(it);
    if (!lines.empty() && ::write(confirmed_fd_, lines.data(), lines.size()) < 0)
      std::fprintf(stderr, "%s: cannot note a confirmation (it will be published again)\n", o_.name.c_str());
  }

  void service(std::chrono::milliseconds timeout) {
    MqttLink::Events ev = link_.take(timeout);
    for (const std::string& n : ev.notes) std::fprintf(stderr, "%s: %s\n", o_.name.c_str(), n.c_str());
    for (int mid : ev.acknowledged) confirm(mid);
    if (ev.connects > 0) publish_unconfirmed();
    for (const MqttLink::Inbound& m : ev.messages) receive(m);
  }

  void receive(const MqttLink::Inbound& m) {
    // <prefix>/<author>/records/<origin>/<origin id>: only the author's own events may come on its topic.
    const std::string head = o_.prefix + '/';
    const std::size_t end = m.topic.find('/', head.size());
    const std::string author = m.topic.compare(0, head.size(), head) == 0 && end != std::string::npos
                                   ? m.topic.substr(head.size(), end - head.size())
                                   : std::string();
    if (author == o_.name) return;  // its own echo: the journal already holds it
    crash_.reached(CrashPlan::Point::Merge);
    const DecodedMessage d = decode_message(m.payload, replica_.fingerprint(), replica_.format().dimension);
    if (!d.error.empty()) return refuse(m.topic, d.error);
    for (const FleetEvent& e : d.events)
      if (e.time.origin != author) return refuse(m.topic, "an event by '" + e.time.origin + "' on another's topic");
    for (const FleetEvent& e : d.events) {
      const Replica::MergeResult r = replica_.merge(e);
      if (r.what == Replica::Merged::Refused) refuse(m.topic, r.why);
      // learned -> merged, for live messages (a retained one may be old): both journals' syncs, the broker
      if (r.what == Replica::Merged::Applied && !m.retained)
        latencies_ms_.push_back(double(now_ns() - e.time.wall_ns) * 1e-6);
      ++(r.what == Replica::Merged::Duplicate ? duplicates_ : merged_);
    }
    received_bytes_ += m.payload.size();
    ++received_;
    retained_ += m.retained;
  }
  void refuse(const std::string& topic, const std::string& why) {
    std::fprintf(stderr, "%s: refused a message on %s: %s\n", o_.name.c_str(), topic.c_str(), why.c_str());
  }

  void report() {
    std::sort(latencies_ms_.begin(), latencies_ms_.end());
    const auto pct = [&](double q) {
      return latencies_ms_.empty() ? 0.0 : latencies_ms_[std::size_t(q * double(latencies_ms_.size() - 1))];
    };
    std::printf(
        "%s: stats records %zu recalled %zu published %zu bytes_per_message %.1f received %zu retained %zu merged %zu "
        "duplicates %zu pending %zu latency_ms_median %.2f latency_ms_p95 %.2f latency_ms_max %.2f\n",
        o_.name.c_str(), replica_.memory().size(), recalled_, published_,
        published_ ? double(published_bytes_) / double(published_) : 0.0, received_, retained_, merged_, duplicates_,
        replica_.pending(), pct(0.5), pct(0.95), pct(1.0));
    std::fflush(stdout);
  }

  Options o_;
  CrashPlan crash_;
  sim::DepthCamera camera_;
  VoxelGrid<float> voxels_{{.leaf_size_m = 0.01f}};
  const ReachAboveGround<float> reach_{{Point3<float>(0.05f, 0.1f, 0), 1.0f}, GroundPlane<float>::level(0.3f), 0.02f};
  const LocalGeometry geometry_;
  Replica replica_;
  MqttLink link_;
  std::set<EventTime> confirmed_;
  std::map<int, std::vector<EventTime>> inflight_;
  int ack_fd_ = -1, confirmed_fd_ = -1;
  std::size_t recalled_ = 0, published_ = 0, published_bytes_ = 0, received_ = 0, received_bytes_ = 0;
  std::size_t merged_ = 0, duplicates_ = 0, retained_ = 0;
  std::vector<double> latencies_ms_;
};

int usage(const std::string& why) {
  std::fprintf(stderr,
               "feeler_fleet_robot: %s\nusage: feeler_fleet_robot --name NAME --journal FILE [--port P] [--seed S] "
               "[--encounters N] [--interval-ms MS] [--ack-log FILE] [--crash-at ack:N|publish:N|merge:N] "
               "[--host H] [--prefix TOPIC]\n       feeler_fleet_robot --canonical-dump FILE\n",
               why.c_str());
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (const char* env = std::getenv("FEELER_FLEET_CRASH_AT")) o.crash_at = env;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (i + 1 >= argc) return usage(a + " needs a value");
      const std::string v = argv[++i];
      if (a == "--canonical-dump") {
        std::cout << Replica::canonical_dump(v);
        return 0;
      }
      const std::map<std::string, std::function<void()>> set = {
          {"--name", [&] { o.name = v; }},
          {"--journal", [&] { o.journal = v; }},
          {"--ack-log", [&] { o.ack_log = v; }},
          {"--host", [&] { o.host = v; }},
          {"--prefix", [&] { o.prefix = v; }},
          {"--crash-at", [&] { o.crash_at = v; }},
          {"--port", [&] { o.port = std::stoi(v); }},
          {"--seed", [&] { o.seed = std::stoull(v); }},
          {"--encounters", [&] { o.encounters = std::stoi(v); }},
          {"--interval-ms", [&] { o.interval_ms = std::stoi(v); }},
      };
      const auto it = set.find(a);
      if (it == set.end()) return usage("unknown option " + a);
      it->second();
    }
  } catch (const std::logic_error&) {
    return usage("a number is not a number");
  }
  if (!valid_name(o.name)) return usage("--name must be 1 to 64 of [A-Za-z0-9_.-] (it is a topic level)");
  if (o.journal.empty()) return usage("--journal is required");
  if (o.port < 1 || o.port > 65535 || o.encounters < 0 || o.interval_ms < 0) return usage("a value is out of range");
  std::signal(SIGTERM, on_signal);
  std::signal(SIGINT, on_signal);
  try {
    Robot robot(o);
    return robot.run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "feeler_fleet_robot %s: %s\n", o.name.c_str(), e.what());
    return 1;
  }
}
