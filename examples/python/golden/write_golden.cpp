// Writes the golden outputs the Python tests compare the bindings with: seeded input clouds and what the library
// makes of them (descriptors, recalls, a plan, a simulated frame's gist and object, whole simulated missions). Usage:
// write_golden OUT.json
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <feeler/agent/agent.hpp>
#include <feeler/agent/mission.hpp>
#include <feeler/cloud/filter.hpp>
#include <feeler/cloud/transform.hpp>
#include <feeler/cloud/voxel_grid.hpp>
#include <feeler/core/random.hpp>
#include <feeler/descriptor/line_histogram.hpp>
#include <feeler/descriptor/local_geometry.hpp>
#include <feeler/gist/gist_meter.hpp>
#include <feeler/memory/memory.hpp>
#include <feeler/planner/haptic_planner.hpp>
#include <feeler/sim/agent_setup.hpp>
#include <feeler/sim/depth_camera.hpp>
#include <feeler/sim/mission_rig.hpp>
#include <feeler/sim/scene.hpp>

namespace {

using feeler::Cloud;
using feeler::Point3;

/// A tiny JSON writer: numbers with enough digits to round-trip a float (%.9g) or a double (%.17g).
class Json {
 public:
  explicit Json(std::FILE* f) : f_(f) {}
  void key(const char* k) { std::fprintf(f_, "%s\"%s\": ", sep(), k), first_ = true; }
  void open(char c) { std::fprintf(f_, "%s%c", pending_sep(), c), first_ = true; }
  void close(char c) { std::fprintf(f_, "%c", c), first_ = false; }
  void number(double v, const char* fmt = "%.17g") {
    std::fprintf(f_, "%s", pending_sep());
    std::fprintf(f_, fmt, v);
    first_ = false;
  }
  void text(const std::string& s) { std::fprintf(f_, "%s\"%s\"", pending_sep(), s.c_str()), first_ = false; }
  template <class T>
  void numbers(const T& values, const char* fmt = "%.9g") {
    open('[');
    for (const auto& v : values) number(static_cast<double>(v), fmt);
    close(']');
  }
  void cloud(const Cloud<float>& c) {
    open('[');
    for (const auto& p : c) numbers(std::vector<float>{p.x(), p.y(), p.z()});
    close(']');
  }

 private:
  const char* sep() { return first_ ? "" : ", "; }
  const char* pending_sep() {
    const char* s = first_ ? "" : ", ";
    first_ = false;
    return s;
  }
  std::FILE* f_;
  bool first_ = true;
};

/// Seeded objects: a blob (bush-like), a flat face (wall-like), a thin vertical pole, each about 400 points in
/// the levelled ground frame (heights are -y, ground at y = 0).
Cloud<float> seeded_object(int kind, std::uint64_t seed) {
  feeler::SplitMix64 rng(seed * 7919 + static_cast<std::uint64_t>(kind));
  Cloud<float> c;
  for (int i = 0; i < 400; ++i) {
    const float u = rng.uniformf(), v = rng.uniformf(), w = rng.uniformf();
    if (kind == 0)
      c.push_back({0.4f * (u - 0.5f), -0.5f * v, 0.7f + 0.3f * w});
    else if (kind == 1)
      c.push_back({0.8f * (u - 0.5f), -0.6f * v, 0.8f + 0.005f * w});
    else
      c.push_back({0.03f * (u - 0.5f), -0.9f * v, 0.9f + 0.03f * w});
  }
  return c;
}

/// The mission runner's clock in the golden missions: one second per reading (the Python test's clock too).
struct StepClock {
  double t = 0;
  double now_s() { return t += 1; }
};

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUT.json\n", argv[0]);
    return 2;
  }
  std::FILE* f = std::fopen(argv[1], "w");
  if (!f) {
    std::perror(argv[1]);
    return 1;
  }
  Json j(f);
  j.open('{');

  // Descriptors of the seeded objects, and two memories of them (the robot's and the paper's).
  const feeler::LineHistogram<> line_histogram;
  const feeler::LocalGeometry geometry;
  std::vector<Cloud<float>> objects;
  std::vector<int> labels;  // 1 traversable (blob), 0 not (face, pole)
  for (std::uint64_t seed = 1; seed <= 6; ++seed)
    for (int kind = 0; kind < 3; ++kind) objects.push_back(seeded_object(kind, seed)), labels.push_back(kind == 0);
  j.key("objects");
  j.open('[');
  for (const auto& o : objects) j.cloud(o);
  j.close(']');
  j.key("labels");
  j.numbers(labels, "%.0f");
  std::vector<std::vector<float>> lh, lg;
  for (const auto& o : objects)
    lh.push_back(feeler::describe(line_histogram, o)), lg.push_back(feeler::describe(geometry, o));
  j.key("line_histogram");
  j.open('[');
  for (const auto& d : lh) j.numbers(d);
  j.close(']');
  j.key("local_geometry");
  j.open('[');
  for (const auto& d : lg) j.numbers(d);
  j.close(']');

  // Records: the first 15 objects; queries: the last 3.
  auto recalls = [&](auto& memory, const std::vector<std::vector<float>>& ds, const char* name) {
    for (std::size_t i = 0; i < 15; ++i)
      memory.add(ds[i], labels[i] ? feeler::Label::Traversable : feeler::Label::NotTraversable, double(i));
    j.key(name);
    j.open('[');
    for (std::size_t q = 15; q < ds.size(); ++q) {
      const feeler::Recall r = memory.recall(ds[q]);
      j.open('{');
      j.key("label"), j.number(static_cast<double>(r.label), "%.0f");
      j.key("confidence"), j.number(r.confidence, "%.9g");
      j.key("novelty"), j.number(std::isfinite(r.novelty) ? r.novelty : -1.0, "%.9g");
      std::vector<double> ids, distances;
      for (const auto& n : r.neighbors) ids.push_back(double(n.id)), distances.push_back(n.distance);
      j.key("ids"), j.numbers(ids, "%.0f");
      j.key("distances"), j.numbers(distances);
      j.close('}');
    }
    j.close(']');
  };
  feeler::Memory<> robot(geometry.layout());
  recalls(robot, lg, "recall_memory");
  feeler::PaperMemory<> paper(line_histogram.layout());
  recalls(paper, lh, "recall_paper_memory");

  // A plan for the face, moved into the antenna frame of the simulated robot (the camera frame's ground is
  // 0.3 m below; the ground frame's is y = 0).
  Cloud<float> face_A;
  const auto T_AC = feeler::sim::T_antenna_camera();
  for (const auto& p : objects[1]) face_A.push_back(T_AC * Point3<float>(p.x(), p.y() + 0.3f, p.z()));
  const auto plan = feeler::sim::haptic_planner().plan(face_A, 0.5f);
  j.key("plan_input");
  j.cloud(face_A);
  j.key("plan");
  j.open('{');
  std::vector<double> idx, scores, pos, joints;
  for (const auto& t : plan.targets) {
    idx.push_back(t.index), scores.push_back(t.score);
    pos.insert(pos.end(), {t.position_A.x(), t.position_A.y(), t.position_A.z()});
    joints.insert(joints.end(), {t.joints.pan_rad, t.joints.tilt_rad, t.joints.extension_m});
  }
  j.key("cutoff"), j.number(plan.cutoff, "%.9g");
  j.key("indices"), j.numbers(idx, "%.0f");
  j.key("scores"), j.numbers(scores);
  j.key("positions_A"), j.numbers(pos);
  j.key("joints"), j.numbers(joints, "%.17g");
  j.close('}');

  // A simulated encounter: the frame's gist, and the object the agent's crop and voxel grid keep.
  j.key("scenes");
  j.open('[');
  const feeler::sim::DepthCamera camera;
  feeler::GistMeter<float> meter;
  feeler::VoxelGrid<float> voxels;
  const feeler::ReachAboveGround<float> reach{
      {Point3<float>(0.05f, 0.1f, 0), 1.0f}, feeler::GroundPlane<float>::level(0.3f), 0.02f};
  for (const auto& [kind, seed] : {std::pair{feeler::sim::ObjectKind::Shrub, 3}, {feeler::sim::ObjectKind::Rock, 4}}) {
    const auto scene = feeler::sim::make_scene(kind, seed);
    const Cloud<float> frame = camera.render(scene.world, scene.T_world_camera, seed);
    const auto g = meter.measure(frame);
    const auto object = voxels.downsample(frame, reach);
    Cloud<float> ground = object.centroids;
    for (auto& p : ground) p.y() -= 0.3f;
    double sum = 0;
    for (const auto& p : frame)
      if (p.allFinite()) sum += double(p.x()) + double(p.y()) + double(p.z());
    j.open('{');
    j.key("kind"), j.number(static_cast<double>(kind), "%.0f");
    j.key("seed"), j.number(seed, "%.0f");
    j.key("finite_sum"), j.number(sum);
    j.key("gist"), j.number(g.value);
    j.key("voxel_count"), j.number(double(g.voxel_count), "%.0f");
    j.key("point_count"), j.number(double(g.point_count), "%.0f");
    j.key("object_voxels"), j.number(double(object.centroids.size()), "%.0f");
    j.key("local_geometry"), j.numbers(feeler::describe(geometry, ground));
    j.close('}');
  }
  j.close(']');

  // Whole missions of the simulated robot, one agent through them in order (the later ones recall the earlier):
  // what the Python loop, with the same seeds and a clock of one second per reading, must repeat.
  j.key("missions");
  j.open('{');
  const feeler::sim::DepthCamera small(
      {.width_px = 320, .height_px = 240, .fx_px = 262.5, .fy_px = 262.5, .cx_px = 159.5, .cy_px = 119.5});
  j.key("camera"), j.numbers(std::vector<double>{320, 240, 262.5, 262.5, 159.5, 119.5});
  j.key("goal_m"), j.number(2.0);
  j.key("runs");
  j.open('[');
  const feeler::RecommendedDescriptor descriptor;
  feeler::Agent<> agent(feeler::sim::agent_settings(), descriptor, feeler::Memory<>(descriptor.layout()),
                        feeler::sim::haptic_planner());
  feeler::MissionRunner<StepClock> runner({.goal_m = 2.0});
  using K = feeler::sim::ObjectKind;
  using B = feeler::sim::Backdrop;
  const struct {
    K kind;
    std::uint64_t seed;
    B backdrop;
  } runs[] = {{K::ShrubPatch, 1, B::Open},
              {K::Rock, 3, B::Open},
              {K::ShrubPatch, 3, B::Wall},
              {K::FlimsyCanes, 2, B::Open},
              {K::ShrubPatch, 2, B::Open}};
  for (const auto& run : runs) {
    const auto scene = feeler::sim::make_scene(run.kind, run.seed, run.backdrop);
    feeler::sim::MissionRig rig(scene.world, small, {}, run.seed);
    const feeler::MissionReport r = runner.run(agent, rig.base(), rig.camera(), rig.antenna());
    j.open('{');
    j.key("kind"), j.number(static_cast<double>(run.kind), "%.0f");
    j.key("seed"), j.number(double(run.seed), "%.0f");
    j.key("backdrop"), j.number(static_cast<double>(run.backdrop), "%.0f");
    j.key("outcome"), j.number(static_cast<double>(r.outcome), "%.0f");
    j.key("steps"), j.number(double(r.steps), "%.0f");
    j.key("assessments"), j.number(double(r.assessments), "%.0f");
    j.key("probe_moves"), j.number(double(r.probe_moves), "%.0f");
    j.key("measured_m"), j.number(r.measured_m);
    std::vector<double> kinds, actions, labels, moves, measured, differences;
    for (const feeler::MissionEvent& e : r.trace) {
      kinds.push_back(double(e.kind)), actions.push_back(double(e.action)), labels.push_back(double(e.label));
      moves.push_back(double(e.probe_moves)), measured.push_back(e.measured_m);
      differences.push_back(e.traverse.difference);
    }
    j.key("event_kinds"), j.numbers(kinds, "%.0f");
    j.key("actions"), j.numbers(actions, "%.0f");
    j.key("labels"), j.numbers(labels, "%.0f");
    j.key("event_probe_moves"), j.numbers(moves, "%.0f");
    j.key("event_measured_m"), j.numbers(measured, "%.17g");
    j.key("gist_differences"), j.numbers(differences, "%.17g");
    j.close('}');
  }
  j.close(']');
  j.key("memory_size"), j.number(double(agent.memory().size()), "%.0f");
  j.close('}');
  j.close('}');
  std::fprintf(f, "\n");
  return std::fclose(f) == 0 ? 0 : 1;
}
