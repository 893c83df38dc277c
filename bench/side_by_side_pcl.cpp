// feeler and its references, stage by stage, on the same inputs in one process:
// PCL 1.13 for the cloud stages, FLANN's exact kd-tree, Faiss's flat indices and a plain loop for kNN,
// a streaming read as the memory-bandwidth anchor. Before timing, every pair's outputs are checked
// (voxel counts, foreground indices, neighbour counts, kNN ids); a mismatch fails the run. Benchmarks
// are named <stage>:<input>/<implementation>; the table at the end is peer time / feeler time (CPU; the
// median with --benchmark_repetitions).
//   bench_side_by_side_pcl [--quick] [Google Benchmark flags]
// --quick: the checks in full, then short timings on the smaller memories (what CI runs).
#include <benchmark/benchmark.h>

#include <pcl/common/common.h>
#include <pcl/filters/crop_box.h>
#include <pcl/filters/filter.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/io/pcd_io.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/octree/octree_pointcloud_changedetector.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/segmentation/sac_segmentation.h>
#include <flann/flann.hpp>
#ifdef FEELER_HAVE_FAISS
#include <faiss/IndexFlat.h>
#include <omp.h>
#endif

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include <feeler/agent.hpp>
#include <feeler/calibration.hpp>
#include <feeler/cloud.hpp>
#include <feeler/descriptor.hpp>
#include <feeler/memory.hpp>

#include "../examples/pcl/feeler_pcl.hpp"
#include "kinect_frame.hpp"
#include "tip_cloud.hpp"

namespace {

using CloudXyz = pcl::PointCloud<pcl::PointXYZ>;
using feeler::Cloud;
constexpr float kLeaf = 0.01f;  // paper II.C
constexpr float kReach = 1.0f;  // paper II: the antenna reaches 1 m
bool g_quick = false;

// ---- inputs ----------------------------------------------------------------------------------------

std::filesystem::path shared_dir() {
  if (const char* env = std::getenv("FEELER_SHARED_DIR")) return env;
  return std::filesystem::path(__FILE__).parent_path() / ".." / ".." / "shared";
}

struct Frame {
  std::string name;
  CloudXyz::Ptr cloud;
};

/// The synthetic frame, and the two real Kinect frames when ../shared holds them.
const std::vector<Frame>& frames() {
  static const std::vector<Frame> all = [] {
    std::vector<Frame> out;
    auto synthetic = std::make_shared<CloudXyz>(feeler::pcl_adapter::to_pcl(feeler::bench::kinect_frame(1)));
    synthetic->width = 640, synthetic->height = 480, synthetic->is_dense = false;
    out.push_back({"synthetic", synthetic});
    for (const char* name : {"kinect_milk_cartoon", "kinect_grabber_frame"}) {
      auto f = std::make_shared<CloudXyz>();
      const auto path = shared_dir() / "data" / "rgbd" / (std::string(name) + ".pcd");
      if (std::filesystem::exists(path) && pcl::io::loadPCDFile(path.string(), *f) == 0)
        out.push_back({name, f});
      else
        std::fprintf(stderr, "side_by_side: %s not found (set FEELER_SHARED_DIR): its rows are skipped\n",
                     path.string().c_str());
    }
    return out;
  }();
  return all;
}

// ---- the PCL side of each cloud stage ----------------------------------------------------------------

/// removeNaN + CropBox (the reach's bounding box) + the reach's sphere by hand (PCL has no sphere
/// crop) + VoxelGrid: what a PCL user wires for the front end. `remove_nan = false` leaves the copy out:
/// CropBox and VoxelGrid skip the non-finite points of a cloud that is not dense themselves (the fastest
/// composite, the `pcl_lean` rows).
struct PclFrontEnd {
  pcl::CropBox<pcl::PointXYZ> box;
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  CloudXyz::Ptr finite{new CloudXyz}, boxed{new CloudXyz}, ball{new CloudXyz};
  CloudXyz voxels;
  pcl::Indices kept;
  bool remove_nan = true;
  explicit PclFrontEnd(float max_y = kReach, bool remove_nan_first = true) : remove_nan(remove_nan_first) {
    box.setMin(Eigen::Vector4f(-kReach, -kReach, -kReach, 1));
    box.setMax(Eigen::Vector4f(kReach, max_y, kReach, 1));
    grid.setLeafSize(kLeaf, kLeaf, kLeaf);
  }
  const CloudXyz& run(const CloudXyz::Ptr& frame, float min_up_y = std::numeric_limits<float>::infinity()) {
    if (remove_nan) pcl::removeNaNFromPointCloud(*frame, *finite, kept);
    box.setInputCloud(remove_nan ? finite : frame);
    box.filter(*boxed);
    ball->clear();
    for (const auto& p : boxed->points)  // the sphere, and the ground cut y < min_up_y (agent row)
      if (p.x * p.x + p.y * p.y + p.z * p.z <= kReach * kReach && p.y < min_up_y) ball->push_back(p);
    grid.setInputCloud(ball);
    grid.filter(voxels);
    return voxels;
  }
};

/// A box crop alone (no sphere): CropBox + VoxelGrid, PCL's shortest front end; feeler crops with Box.
struct PclFrontEndBox {
  pcl::CropBox<pcl::PointXYZ> box;
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  CloudXyz::Ptr boxed{new CloudXyz};
  CloudXyz voxels;
  PclFrontEndBox() {
    box.setMin(Eigen::Vector4f(-kReach, -kReach, -kReach, 1));
    box.setMax(Eigen::Vector4f(kReach, kReach, kReach, 1));
    grid.setLeafSize(kLeaf, kLeaf, kLeaf);
  }
  const CloudXyz& run(const CloudXyz::Ptr& frame) {
    box.setInputCloud(frame);
    box.filter(*boxed);
    grid.setInputCloud(boxed);
    grid.filter(voxels);
    return voxels;
  }
};
const feeler::Box<float> kReachBox{feeler::Point3<float>::Constant(-kReach), feeler::Point3<float>::Constant(kReach)};

/// removeNaN + VoxelGrid over the whole frame: PCL's way to count the gist's voxels.
struct PclGist {
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  CloudXyz::Ptr finite{new CloudXyz};
  CloudXyz voxels;
  pcl::Indices kept;
  PclGist() { grid.setLeafSize(kLeaf, kLeaf, kLeaf); }
  std::size_t run(const CloudXyz::Ptr& frame) {
    pcl::removeNaNFromPointCloud(*frame, *finite, kept);
    grid.setInputCloud(finite);
    grid.filter(voxels);
    return voxels.size();
  }
};

/// VoxelGrid straight on the frame (it skips the non-finite points itself).
struct PclGistLean {
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  CloudXyz voxels;
  PclGistLean() { grid.setLeafSize(kLeaf, kLeaf, kLeaf); }
  std::size_t run(const CloudXyz::Ptr& frame) {
    grid.setInputCloud(frame);
    grid.filter(voxels);
    return voxels.size();
  }
};

struct PclForeground {
  std::vector<int> indices;
  Eigen::Vector3d origin;  ///< the octree's corner: its keys are floor((p - origin) / leaf), in double
};

/// The thesis's change detector at 1 cm, new voxels with >= 3 points. Its bounding box starts on a
/// multiple of the leaf, so its voxels are feeler's (floor(x / leaf)) but for rounding at the faces.
PclForeground pcl_foreground(const CloudXyz::Ptr& background, const CloudXyz::Ptr& frame) {
  pcl::octree::OctreePointCloudChangeDetector<pcl::PointXYZ> octree(kLeaf);
  Eigen::Vector4f lo, hi, lo2, hi2;
  pcl::getMinMax3D(*background, lo, hi);
  pcl::getMinMax3D(*frame, lo2, hi2);
  lo = lo.cwiseMin(lo2), hi = hi.cwiseMax(hi2);
  // The octree centres its box in a cube of leaf x 2^depth: give it that cube, with its corner on a
  // multiple of the leaf, so nothing moves.
  const double leaf = kLeaf;
  auto corner = [&](float v) { return std::floor(double(v) / leaf) * leaf - leaf; };
  const double x0 = corner(lo.x()), y0 = corner(lo.y()), z0 = corner(lo.z());
  const double extent = std::max({hi.x() - x0, hi.y() - y0, hi.z() - z0}) + leaf;
  const double side = leaf * std::exp2(std::ceil(std::log2(extent / leaf)));
  octree.defineBoundingBox(x0, y0, z0, x0 + side, y0 + side, z0 + side);
  octree.setInputCloud(background);
  octree.addPointsFromInputCloud();
  octree.switchBuffers();
  octree.setInputCloud(frame);
  octree.addPointsFromInputCloud();
  PclForeground out{{}, {x0, y0, z0}};
  octree.getPointIndicesFromNewVoxels(out.indices, 3);
  return out;
}

/// Whether the two foregrounds differ only in voxels holding a point that feeler's key (floor(p x
/// (1 / leaf)) in float, VoxelGrid's and PCL VoxelGrid's formula) and the octree's key (in double from
/// its corner) put on two sides of a face: the two partitions differ there, by rounding.
bool differ_only_at_faces(const std::vector<std::uint32_t>& ours, const PclForeground& theirs, const CloudXyz& bg,
                          const CloudXyz& fr) {
  using Key = std::tuple<std::int64_t, std::int64_t, std::int64_t>;
  const float inverse_leaf = 1.0f / kLeaf;
  auto feeler_key = [&](const pcl::PointXYZ& p) {
    const auto k = feeler::voxel_key(feeler::Point3<float>(p.x, p.y, p.z), inverse_leaf);
    return Key{k->x, k->y, k->z};
  };
  auto octree_key = [&](const pcl::PointXYZ& p) {  // in feeler's numbering: the corner is a multiple of the leaf
    auto axis = [&](float v, double o) {
      return std::int64_t(std::floor((double(v) - o) / double(kLeaf))) + std::llround(o / double(kLeaf));
    };
    return Key{axis(p.x, theirs.origin.x()), axis(p.y, theirs.origin.y()), axis(p.z, theirs.origin.z())};
  };
  std::set<Key> on_faces;
  for (const CloudXyz* c : {&bg, &fr})
    for (const auto& p : c->points)
      if (feeler_key(p) != octree_key(p)) on_faces.insert(feeler_key(p)), on_faces.insert(octree_key(p));
  std::vector<std::size_t> a(ours.begin(), ours.end()), b(theirs.indices.begin(), theirs.indices.end()), diff;
  std::sort(a.begin(), a.end()), std::sort(b.begin(), b.end());
  std::set_symmetric_difference(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(diff));
  return std::all_of(diff.begin(), diff.end(), [&](std::size_t i) {
    return on_faces.count(feeler_key(fr.points[i])) || on_faces.count(octree_key(fr.points[i]));
  });
}

// The sphere RANSAC both sides run: one configuration, given to each in its own terms.
constexpr double kInlierBand = 0.005;  // 5 mm: Kinect noise at 1 m
constexpr float kRadiusMin = 0.005f, kRadiusMax = 0.25f;
constexpr double kConfidence = 0.99;  // PCL's default probability
constexpr int kMaxHypotheses = 1000;  // PCL's default cap

feeler::Ransac feeler_ransac() {
  return feeler::Ransac(
      {.inlier_threshold = kInlierBand, .confidence = kConfidence, .max_iterations = std::size_t(kMaxHypotheses)});
}
feeler::SphereModel<float>::Settings feeler_sphere() {
  return {.radius_min_m = kRadiusMin, .radius_max_m = kRadiusMax};
}

void configure_pcl_sphere(pcl::SACSegmentation<pcl::PointXYZ>& seg, const CloudXyz::Ptr& cloud) {
  seg.setModelType(pcl::SACMODEL_SPHERE), seg.setMethodType(pcl::SAC_RANSAC);
  seg.setDistanceThreshold(kInlierBand), seg.setRadiusLimits(kRadiusMin, kRadiusMax), seg.setProbability(kConfidence);
  seg.setMaxIterations(kMaxHypotheses), seg.setOptimizeCoefficients(true), seg.setInputCloud(cloud);
}

feeler::BackgroundModel<float>::Settings pcl_like_background() {
  // No depth filter, no border rule: exactly the octree's rule.
  return {.leaf_size_m = kLeaf, .max_depth_m = std::nullopt, .min_points_per_voxel = 3, .reject_border_voxels = false};
}

// ---- kNN -------------------------------------------------------------------------------------------

constexpr std::size_t kDim = 56;  // the paper's line histogram
constexpr std::size_t kK = 5;

feeler::DescriptorLayout knn_layout() {
  feeler::DescriptorLayout l{"side_by_side", "v1", kDim, {}};
  for (std::size_t b = 0; b < 4; ++b) l.blocks.push_back({"b" + std::to_string(b), b * 14, 14, 0.25f, 0.1f});
  return l;
}

struct Records {
  std::vector<float> values;  // n x kDim
  std::vector<std::vector<float>> queries;
  std::size_t n = 0;
};

const Records& records(std::size_t n) {
  static std::map<std::size_t, Records> cache;
  Records& r = cache[n];
  if (r.n == 0) {
    feeler::SplitMix64 rng{n};
    r.n = n;
    r.values.resize(n * kDim);
    for (float& v : r.values) v = rng.uniformf();
    for (int q = 0; q < 16; ++q) {
      std::vector<float> query(kDim);
      for (float& v : query) v = rng.uniformf();
      r.queries.push_back(std::move(query));
    }
  }
  return r;
}

/// One streaming read of n floats, the bandwidth anchor: 32 independent sums (eight SSE registers), so
/// the loads bound it, not the adds' latency (one sum of 8 lanes runs at half the speed of the loads).
float stream_read(const float* a, std::size_t n) {
  float acc[32] = {};
  std::size_t i = 0;
  for (; i + 32 <= n; i += 32)
    for (std::size_t j = 0; j < 32; ++j) acc[j] += a[i + j];
  float sum = 0;
  for (float v : acc) sum += v;
  for (; i < n; ++i) sum += a[i];
  return sum;
}

std::vector<feeler::Label> alternating_labels(std::size_t n) {
  std::vector<feeler::Label> labels(n);
  for (std::size_t i = 0; i < n; ++i) labels[i] = i % 2 ? feeler::Label::Traversable : feeler::Label::NotTraversable;
  return labels;
}

template <class Metric>
struct FeelerKnn {
  feeler::Memory<Metric> memory;
  feeler::Recall recall;
  feeler::RecordId first = 0;
  explicit FeelerKnn(const Records& r)
      : memory(typename feeler::Memory<Metric>::Settings{.layout = knn_layout(), .k = kK}) {
    first = memory.add_many(r.values, alternating_labels(r.n), 0.0).front().id;
  }
  std::vector<std::size_t> ids(const std::vector<float>& q) {
    memory.recall_into(q, recall);
    std::vector<std::size_t> out;
    for (const auto& nb : recall.neighbors) out.push_back(static_cast<std::size_t>(nb.id - first));
    return out;
  }
};

/// The plain loop: eight accumulators per record, then the k smallest.
template <bool L2>
std::vector<std::size_t> plain_knn(const Records& r, const float* q, std::vector<std::pair<float, std::size_t>>& best) {
  best.assign(kK, {std::numeric_limits<float>::infinity(), 0});
  for (std::size_t i = 0; i < r.n; ++i) {
    const float* x = r.values.data() + i * kDim;
    float acc[8] = {};
    for (std::size_t j = 0; j < kDim; j += 8)
      for (std::size_t l = 0; l < 8; ++l) {
        const float d = q[j + l] - x[j + l];
        acc[l] += L2 ? d * d : std::fabs(d);
      }
    const float d = ((acc[0] + acc[1]) + (acc[2] + acc[3])) + ((acc[4] + acc[5]) + (acc[6] + acc[7]));
    if (d < best.back().first) {
      best.back() = {d, i};
      std::sort(best.begin(), best.end());
    }
  }
  std::vector<std::size_t> out;
  for (const auto& b : best) out.push_back(b.second);
  return out;
}

template <class Distance>
struct FlannKnn {
  flann::Matrix<float> data;
  flann::Index<Distance> index;
  std::vector<std::size_t> ids_buf = std::vector<std::size_t>(kK);
  std::vector<float> dist_buf = std::vector<float>(kK);
  explicit FlannKnn(const Records& r)
      : data(const_cast<float*>(r.values.data()), r.n, kDim), index(data, flann::KDTreeSingleIndexParams(10)) {
    index.buildIndex();
  }
  std::vector<std::size_t> ids(const float* q) {
    flann::Matrix<float> query(const_cast<float*>(q), 1, kDim);
    flann::Matrix<std::size_t> idx(ids_buf.data(), 1, kK);
    flann::Matrix<float> dist(dist_buf.data(), 1, kK);
    index.knnSearch(query, idx, dist, kK, flann::SearchParams(flann::FLANN_CHECKS_UNLIMITED, 0.0f, true));
    return ids_buf;
  }
};

#ifdef FEELER_HAVE_FAISS
struct FaissKnn {
  std::unique_ptr<faiss::IndexFlat> index;
  std::vector<float> d = std::vector<float>(kK);
  std::vector<std::int64_t> i = std::vector<std::int64_t>(kK);
  FaissKnn(const Records& r, bool l2)
      : index(l2 ? std::make_unique<faiss::IndexFlatL2>(kDim)
                 : std::make_unique<faiss::IndexFlat>(kDim, faiss::METRIC_L1)) {
    index->add(static_cast<std::int64_t>(r.n), r.values.data());
  }
  std::vector<std::size_t> ids(const float* q) {
    index->search(1, q, kK, d.data(), reinterpret_cast<faiss::Index::idx_t*>(i.data()));
    return {i.begin(), i.end()};
  }
};
#endif

// ---- the whole frame -------------------------------------------------------------------------------

/// A driver the whole-frame rows never reach (the memory is trusted): assess needs one.
struct UnusedDriver {
  feeler::MoveResult move_to(const feeler::JointTarget&) { return feeler::MoveResult::fault("not probing here"); }
};

using WholeFrameAgent = feeler::FixedThresholdAgent<feeler::LineHistogram<>, feeler::PaperMemory<>>;

/// The paper's agent (line histogram, weighted L1, 1 - d) over 10,000 records, trusting every recall:
/// assess is the frame, the descriptor, the recall and the gist, without a probe.
WholeFrameAgent whole_frame_agent() {
  feeler::AgentSettings s;
  s.skip_confidence = 0;
  s.max_novelty = std::numeric_limits<float>::infinity();
  // The real frames are table tops, which the scene check rightly refuses to act on from memory (no ground where
  // the settings put it); the stage compared here is the path from memory, so the check is off.
  s.scene_check.enabled = false;
  const feeler::LineHistogram<> histogram;
  feeler::PaperMemory<> memory(histogram.layout());
  const Records& r = records(10000);
  memory.add_many(r.values, alternating_labels(r.n), 0.0);
  return WholeFrameAgent(s, histogram, std::move(memory));  // the agent checks the filled memory's layout
}

/// The same by hand from PCL: front end and gist through PCL filters, feeler's descriptor on PCL's
/// centroids (PCL has no line histogram), recall through FLANN's kd-tree on weight-scaled records.
struct PclComposite {
  PclFrontEnd front{feeler::AgentSettings{}.ground_y_m - feeler::AgentSettings{}.ground_clearance_m};
  PclGist gist;
  feeler::LineHistogram<> histogram;
  std::vector<float> weights, scaled, values = std::vector<float>(kDim), query = std::vector<float>(kDim);
  Cloud<float> ground;
  std::unique_ptr<FlannKnn<flann::L1<float>>> knn;
  Records scaled_records;
  struct Result {
    std::size_t object_voxels, frame_voxels;
    std::vector<std::size_t> ids;
  };
  explicit PclComposite(const WholeFrameAgent& agent) {
    const auto w = agent.memory().metric().per_value_weights();
    weights.assign(w.begin(), w.end());
    const Records& r = records(10000);
    scaled_records.n = r.n;
    scaled_records.values = r.values;
    for (std::size_t i = 0; i < r.values.size(); ++i) scaled_records.values[i] *= weights[i % kDim];
    knn = std::make_unique<FlannKnn<flann::L1<float>>>(scaled_records);
  }
  Result run(const CloudXyz::Ptr& frame) {
    Result out;
    const float ground_y = feeler::AgentSettings{}.ground_y_m;
    const float min_up = ground_y - feeler::AgentSettings{}.ground_clearance_m;
    const CloudXyz& voxels = front.run(frame, min_up);
    out.object_voxels = voxels.size();
    ground.clear();
    for (const auto& p : voxels.points) ground.push_back({p.x, p.y - ground_y, p.z});
    histogram.describe(ground, std::span<float>(values));
    for (std::size_t i = 0; i < kDim; ++i) query[i] = values[i] * weights[i];
    out.ids = knn->ids(query.data());
    out.frame_voxels = gist.run(frame);
    return out;
  }
};

// ---- checks ----------------------------------------------------------------------------------------

int g_failures = 0;

void check(bool ok, const std::string& what) {
  std::printf("  %-6s %s\n", ok ? "agree" : "DIFFER", what.c_str());
  g_failures += !ok;
}

template <class A, class B>
bool same_set(A a, B b) {
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  return std::equal(a.begin(), a.end(), b.begin(), b.end(),
                    [](auto x, auto y) { return std::size_t(x) == std::size_t(y); });
}

std::vector<std::size_t> knn_sizes() {
  if (g_quick) return {1000, 10000};
  return {1000, 10000, 100000, 1000000};
}

feeler::Cloud<float> object_of(const Frame& f) {
  return feeler::voxel_downsample(feeler::crop(*f.cloud, feeler::Sphere<float>{{0, 0, 0}, kReach}).points, kLeaf)
      .centroids;
}

void check_outputs() {
  std::printf("Output checks (feeler against each reference, same inputs):\n");
  for (const Frame& f : frames()) {
    PclFrontEnd pcl_front;
    const std::size_t pcl_voxels = pcl_front.run(f.cloud).size();
    feeler::VoxelGrid<float> grid({.leaf_size_m = kLeaf});
    const auto ours = grid.downsample(*f.cloud, feeler::Sphere<float>{{0, 0, 0}, kReach});
    check(ours.centroids.size() == pcl_voxels && ours.counts.kept == pcl_front.ball->size(),
          "front_end:" + f.name + ": " + std::to_string(ours.centroids.size()) + " voxels of " +
              std::to_string(ours.counts.kept) + " points, PCL " + std::to_string(pcl_voxels) + " of " +
              std::to_string(pcl_front.ball->size()));

    PclFrontEnd pcl_lean(kReach, false);
    const std::size_t lean_voxels = pcl_lean.run(f.cloud).size();
    check(lean_voxels == pcl_voxels && pcl_lean.ball->size() == pcl_front.ball->size(),
          "front_end:" + f.name + ": PCL without removeNaN: " + std::to_string(lean_voxels) + " voxels of " +
              std::to_string(pcl_lean.ball->size()) + " points");

    PclFrontEndBox pcl_box;
    const std::size_t box_voxels = pcl_box.run(f.cloud).size();
    const auto ours_box = grid.downsample(*f.cloud, kReachBox);
    check(ours_box.centroids.size() == box_voxels && ours_box.counts.kept == pcl_box.boxed->size(),
          "front_end_box:" + f.name + ": " + std::to_string(ours_box.centroids.size()) + " voxels of " +
              std::to_string(ours_box.counts.kept) + " points, PCL " + std::to_string(box_voxels) + " of " +
              std::to_string(pcl_box.boxed->size()));

    PclGist pcl_gist;
    const std::size_t pcl_count = pcl_gist.run(f.cloud);
    const feeler::Gist g = feeler::GistMeter<float>().measure(*f.cloud);
    check(g.voxel_count == pcl_count && g.point_count == pcl_gist.finite->size(),
          "gist:" + f.name + ": " + std::to_string(g.voxel_count) + " voxels, PCL " + std::to_string(pcl_count));
    check(PclGistLean().run(f.cloud) == pcl_count, "gist:" + f.name + ": PCL without removeNaN agrees");

    const Cloud<float> object = object_of(f);
    const auto counts = feeler::radius_neighbor_counts(object, 0.05f);
    pcl::KdTreeFLANN<pcl::PointXYZ> tree;
    auto pcl_object = std::make_shared<CloudXyz>(feeler::pcl_adapter::to_pcl(object));
    tree.setInputCloud(pcl_object);
    pcl::Indices idx;
    std::vector<float> d2;
    bool same = true;
    for (std::size_t i = 0; i < object.size(); ++i)
      same = same && counts.counts[i] == std::uint32_t(tree.radiusSearch(pcl_object->points[i], 0.05, idx, d2));
    check(same, "neighbour_counts:" + f.name + ": 5 cm counts of " + std::to_string(object.size()) + " voxels");
  }
  {
    // Background = frame 1 of the synthetic sensor, frame = frame 2 (other noise): the noise is the foreground.
    for (const bool cropped : {true, false}) {
      Cloud<float> bg = feeler::bench::kinect_frame(1), fr = feeler::bench::kinect_frame(2);
      if (cropped) {
        bg = feeler::crop(bg, feeler::Sphere<float>{{0, 0, 0}, kReach}).points;
        fr = feeler::crop(fr, feeler::Sphere<float>{{0, 0, 0}, kReach}).points;
      } else {
        bg = feeler::finite(bg).points, fr = feeler::finite(fr).points;
      }
      auto pbg = std::make_shared<CloudXyz>(feeler::pcl_adapter::to_pcl(bg));
      auto pfr = std::make_shared<CloudXyz>(feeler::pcl_adapter::to_pcl(fr));
      const PclForeground theirs = pcl_foreground(pbg, pfr);
      feeler::BackgroundModel<float> model(pcl_like_background());
      model.learn(*pbg);
      const auto ours = model.foreground(*pfr);
      const bool same = same_set(ours.indices, theirs.indices);
      check(same || differ_only_at_faces(ours.indices, theirs, *pbg, *pfr),
            std::string("background:") + (cropped ? "cropped" : "full_frame") + ": " +
                std::to_string(ours.indices.size()) + " foreground points, PCL " +
                std::to_string(theirs.indices.size()) +
                (same ? ", the same indices" : ", differing only in voxels where the two key formulas round apart"));
    }
  }
  for (std::size_t n : knn_sizes()) {
    const Records& r = records(n);
    FeelerKnn<feeler::L1> ours(r);
    FlannKnn<flann::L1<float>> flann_l1(r);
    FeelerKnn<feeler::L2> ours_l2(r);
    FlannKnn<flann::L2<float>> flann_l2(r);
    std::vector<std::pair<float, std::size_t>> scratch;
    bool l1 = true, l2 = true;
#ifdef FEELER_HAVE_FAISS
    FaissKnn faiss_l1(r, false), faiss_l2(r, true);
#endif
    for (const auto& q : r.queries) {
      const auto want = ours.ids(q);
      l1 = l1 && same_set(want, plain_knn<false>(r, q.data(), scratch)) && same_set(want, flann_l1.ids(q.data()));
      const auto want2 = ours_l2.ids(q);
      l2 = l2 && same_set(want2, plain_knn<true>(r, q.data(), scratch)) && same_set(want2, flann_l2.ids(q.data()));
#ifdef FEELER_HAVE_FAISS
      l1 = l1 && same_set(want, faiss_l1.ids(q.data()));
      l2 = l2 && same_set(want2, faiss_l2.ids(q.data()));
#endif
    }
    const char* peers =
#ifdef FEELER_HAVE_FAISS
        "plain, FLANN, Faiss";
#else
        "plain, FLANN (Faiss not found)";
#endif
    check(l1, "knn_l1:" + std::to_string(n) + ": the 5 nearest ids of 16 queries, " + peers);
    check(l2, "knn_l2:" + std::to_string(n) + ": the 5 nearest ids of 16 queries, " + peers);
  }
  {
    WholeFrameAgent agent = whole_frame_agent();
    PclComposite composite(agent);
    UnusedDriver driver;
    for (const Frame& f : frames()) {
      const auto d = agent.assess(*f.cloud, driver);
      const auto theirs = composite.run(f.cloud);
      std::vector<std::size_t> ids;
      for (const auto& nb : d.recall.neighbors)
        ids.push_back(static_cast<std::size_t>(nb.id - agent.memory().store().id(0)));
      check(d.action == feeler::Action::FromMemory && d.voxels == theirs.object_voxels &&
                d.gist.voxel_count == theirs.frame_voxels && same_set(ids, theirs.ids),
            "whole_frame:" + f.name + ": " + std::to_string(d.voxels) + " object voxels, " +
                std::to_string(d.gist.voxel_count) + " frame voxels, 5 ids; PCL composite " +
                std::to_string(theirs.object_voxels) + ", " + std::to_string(theirs.frame_voxels));
    }
  }
  {
    const feeler::Ransac ransac = feeler_ransac();
    double worst_ours = 0, worst_pcl = 0;
    for (std::uint64_t seed = 1; seed <= 50; ++seed) {
      auto cloud = std::make_shared<CloudXyz>(feeler::pcl_adapter::to_pcl(feeler::bench::tip_cloud(seed)));
      const auto ours = feeler::find_sphere(*cloud, feeler_sphere(), ransac, seed);
      pcl::SACSegmentation<pcl::PointXYZ> seg;
      configure_pcl_sphere(seg, cloud);
      pcl::PointIndices inliers;
      pcl::ModelCoefficients c;
      seg.segment(inliers, c);
      const Eigen::Vector3d truth = feeler::bench::kTip;
      worst_ours = std::max(worst_ours, ours.found() ? (ours.model->center.cast<double>() - truth).norm() : 1.0);
      worst_pcl = c.values.size() == 4
                      ? std::max(worst_pcl, (Eigen::Vector3d(c.values[0], c.values[1], c.values[2]) - truth).norm())
                      : 1.0;
    }
    check(worst_ours <= 0.001 && worst_pcl <= 0.005, "sphere_ransac:tip: worst centre error over 50 seeds " +
                                                         std::to_string(worst_ours * 1e3) + " mm, PCL " +
                                                         std::to_string(worst_pcl * 1e3) + " mm");
  }
}

// ---- timings ---------------------------------------------------------------------------------------

void reg(const std::string& name, std::function<void(benchmark::State&)> f) {
  benchmark::RegisterBenchmark(name.c_str(), [f](benchmark::State& s) { f(s); })->Unit(benchmark::kMicrosecond);
}

void register_all() {
  for (const Frame& f : frames()) {
    const CloudXyz::Ptr frame = f.cloud;
    reg("front_end:" + f.name + "/feeler", [frame](benchmark::State& s) {
      feeler::VoxelGrid<float> grid({.leaf_size_m = kLeaf});
      feeler::VoxelResult<float> out;
      for (auto _ : s) grid.downsample_into(*frame, feeler::Sphere<float>{{0, 0, 0}, kReach}, out);
    });
    reg("front_end:" + f.name + "/pcl", [frame](benchmark::State& s) {
      PclFrontEnd pcl;
      for (auto _ : s) benchmark::DoNotOptimize(pcl.run(frame).size());
    });
    reg("front_end:" + f.name + "/pcl_lean", [frame](benchmark::State& s) {
      PclFrontEnd pcl(kReach, false);
      for (auto _ : s) benchmark::DoNotOptimize(pcl.run(frame).size());
    });
    reg("front_end_box:" + f.name + "/feeler", [frame](benchmark::State& s) {
      feeler::VoxelGrid<float> grid({.leaf_size_m = kLeaf});
      feeler::VoxelResult<float> out;
      for (auto _ : s) grid.downsample_into(*frame, kReachBox, out);
    });
    reg("front_end_box:" + f.name + "/pcl", [frame](benchmark::State& s) {
      PclFrontEndBox pcl;
      for (auto _ : s) benchmark::DoNotOptimize(pcl.run(frame).size());
    });
    reg("gist:" + f.name + "/feeler", [frame](benchmark::State& s) {
      feeler::GistMeter<float> meter;
      for (auto _ : s) benchmark::DoNotOptimize(meter.measure(*frame).voxel_count);
    });
    reg("gist:" + f.name + "/pcl", [frame](benchmark::State& s) {
      PclGist pcl;
      for (auto _ : s) benchmark::DoNotOptimize(pcl.run(frame));
    });
    reg("gist:" + f.name + "/pcl_lean", [frame](benchmark::State& s) {
      PclGistLean pcl;
      for (auto _ : s) benchmark::DoNotOptimize(pcl.run(frame));
    });
    const auto object = std::make_shared<Cloud<float>>(object_of(f));
    reg("neighbour_counts:" + f.name + "/feeler", [object](benchmark::State& s) {
      for (auto _ : s) benchmark::DoNotOptimize(feeler::radius_neighbor_counts(*object, 0.05f).counts.data());
    });
    reg("neighbour_counts:" + f.name + "/pcl", [object](benchmark::State& s) {
      pcl::KdTreeFLANN<pcl::PointXYZ> tree;
      auto cloud = std::make_shared<CloudXyz>(feeler::pcl_adapter::to_pcl(*object));
      pcl::Indices idx;
      std::vector<float> d2;
      for (auto _ : s) {
        tree.setInputCloud(cloud);  // building the tree is part of the stage, as in feeler's grid
        std::size_t total = 0;
        for (const auto& p : cloud->points) total += static_cast<std::size_t>(tree.radiusSearch(p, 0.05, idx, d2));
        benchmark::DoNotOptimize(total);
      }
    });
  }
  for (const bool cropped : {true, false}) {
    const std::string name = std::string("background:") + (cropped ? "cropped" : "full_frame");
    auto bg = std::make_shared<CloudXyz>(), fr = std::make_shared<CloudXyz>();
    Cloud<float> b = feeler::bench::kinect_frame(1), f = feeler::bench::kinect_frame(2);
    const feeler::Sphere<float> reach{{0, 0, 0}, kReach};
    *bg = feeler::pcl_adapter::to_pcl(cropped ? feeler::crop(b, reach).points : feeler::finite(b).points);
    *fr = feeler::pcl_adapter::to_pcl(cropped ? feeler::crop(f, reach).points : feeler::finite(f).points);
    reg(name + "/feeler", [bg, fr](benchmark::State& s) {
      feeler::BackgroundModel<float> model(pcl_like_background());
      feeler::Foreground<float> out;
      for (auto _ : s) {
        model.learn(*bg);
        model.foreground_into(*fr, out);
      }
    });
    reg(name + "/pcl", [bg, fr](benchmark::State& s) {
      for (auto _ : s) benchmark::DoNotOptimize(pcl_foreground(bg, fr).indices.size());
    });
  }
  {
    const auto tip = std::make_shared<CloudXyz>(feeler::pcl_adapter::to_pcl(feeler::bench::tip_cloud()));
    reg("sphere_ransac:tip/feeler", [tip](benchmark::State& s) {
      const feeler::Ransac ransac = feeler_ransac();
      std::uint64_t seed = 0;
      for (auto _ : s) benchmark::DoNotOptimize(feeler::find_sphere(*tip, feeler_sphere(), ransac, ++seed).model);
    });
    reg("sphere_ransac:tip/pcl", [tip](benchmark::State& s) {
      pcl::SACSegmentation<pcl::PointXYZ> seg;
      configure_pcl_sphere(seg, tip);
      pcl::PointIndices inliers;
      pcl::ModelCoefficients c;
      for (auto _ : s) seg.segment(inliers, c);
    });
  }
  for (std::size_t n : knn_sizes()) {
    const Records* r = &records(n);
    for (const bool l2 : {false, true}) {
      const std::string stage = std::string(l2 ? "knn_l2:" : "knn_l1:") + std::to_string(n);
      reg(stage + "/feeler", [r, l2](benchmark::State& s) {
        std::size_t q = 0;
        if (l2) {
          FeelerKnn<feeler::L2> m(*r);
          for (auto _ : s) m.memory.recall_into(r->queries[q++ % r->queries.size()], m.recall);
        } else {
          FeelerKnn<feeler::L1> m(*r);
          for (auto _ : s) m.memory.recall_into(r->queries[q++ % r->queries.size()], m.recall);
        }
      });
      reg(stage + "/plain", [r, l2](benchmark::State& s) {
        std::vector<std::pair<float, std::size_t>> scratch;
        std::size_t q = 0;
        for (auto _ : s) {
          const float* query = r->queries[q++ % r->queries.size()].data();
          benchmark::DoNotOptimize(l2 ? plain_knn<true>(*r, query, scratch) : plain_knn<false>(*r, query, scratch));
        }
      });
      reg(stage + "/flann", [r, l2](benchmark::State& s) {
        std::size_t q = 0;
        if (l2) {
          FlannKnn<flann::L2<float>> index(*r);
          for (auto _ : s) benchmark::DoNotOptimize(index.ids(r->queries[q++ % r->queries.size()].data()));
        } else {
          FlannKnn<flann::L1<float>> index(*r);
          for (auto _ : s) benchmark::DoNotOptimize(index.ids(r->queries[q++ % r->queries.size()].data()));
        }
      });
#ifdef FEELER_HAVE_FAISS
      reg(stage + "/faiss", [r, l2](benchmark::State& s) {
        FaissKnn index(*r, l2);
        std::size_t q = 0;
        for (auto _ : s) benchmark::DoNotOptimize(index.ids(r->queries[q++ % r->queries.size()].data()));
      });
#endif
      reg(stage + "/read", [r](benchmark::State& s) {  // the bandwidth anchor: one streaming read of the records
        for (auto _ : s) benchmark::DoNotOptimize(stream_read(r->values.data(), r->values.size()));
      });
    }
  }
  for (const Frame& f : frames()) {
    const CloudXyz::Ptr frame = f.cloud;
    reg("whole_frame:" + f.name + "/feeler", [frame](benchmark::State& s) {
      WholeFrameAgent agent = whole_frame_agent();
      UnusedDriver driver;
      for (auto _ : s) benchmark::DoNotOptimize(agent.assess(*frame, driver).recall.label);
    });
    reg("whole_frame:" + f.name + "/pcl", [frame](benchmark::State& s) {
      WholeFrameAgent agent = whole_frame_agent();
      PclComposite composite(agent);
      for (auto _ : s) benchmark::DoNotOptimize(composite.run(frame).ids);
    });
    // The probe planning a frame adds when the recall is unsure, reported apart (no peer).
    reg("probe_plan:" + f.name + "/feeler", [frame](benchmark::State& s) {
      WholeFrameAgent agent = whole_frame_agent();
      const Cloud<float> object = agent.look(*frame).object.centroids;
      for (auto _ : s) benchmark::DoNotOptimize(agent.planner().plan(object, agent.settings().T_antenna_camera, 0.5f));
    });
  }
}

/// Collects CPU time per benchmark for the ratio table, and prints as the console does.
class TableReporter : public benchmark::ConsoleReporter {
 public:
  std::map<std::string, std::map<std::string, double>> us;  // stage -> implementation -> CPU us
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {  // with repetitions, the median; otherwise the one run
      const bool median = r.run_type == Run::RT_Aggregate && r.aggregate_name == "median";
      if (r.error_occurred || (r.run_type == Run::RT_Aggregate && !median)) continue;
      const std::string name = r.run_name.str();
      const auto slash = name.rfind('/');
      us[name.substr(0, slash)][name.substr(slash + 1)] = r.GetAdjustedCPUTime();
    }
  }
  void print_table() const {
    std::printf("\n| stage:input | feeler (us) | peer (us) | ratio peer/feeler |\n|---|---|---|---|\n");
    for (const auto& [stage, impl] : us) {
      const auto ours = impl.find("feeler");
      if (ours == impl.end()) continue;
      bool any = false;
      for (const auto& [peer, t] : impl) {
        if (peer == "feeler") continue;
        std::printf("| %s | %.1f | %s %.1f | %.2fx |\n", stage.c_str(), ours->second, peer.c_str(), t,
                    t / ours->second);
        any = true;
      }
      if (!any) std::printf("| %s | %.1f | | |\n", stage.c_str(), ours->second);
    }
  }
};

}  // namespace

int main(int argc, char** argv) {
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    if (std::string(argv[i]) == "--quick")
      g_quick = true;
    else
      args.push_back(argv[i]);
  }
  static char min_time[] = "--benchmark_min_time=0.01";
  if (g_quick) args.push_back(min_time);
#ifdef FEELER_HAVE_FAISS
  omp_set_num_threads(1);  // one-core figures, as every other row
#endif
  check_outputs();
  if (g_failures) {
    std::fprintf(stderr, "side_by_side: %d output check(s) differ: no timings\n", g_failures);
    return 1;
  }
  int n = static_cast<int>(args.size());
  benchmark::Initialize(&n, args.data());
  register_all();
  TableReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  reporter.print_table();
  return 0;
}
