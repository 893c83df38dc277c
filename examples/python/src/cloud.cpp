// Bindings of cloud/ (paper II.C): the regions, crops, the finite filter, rigid transforms and the voxel grid.
#include <variant>

#include <feeler/cloud/filter.hpp>
#include <feeler/cloud/region.hpp>
#include <feeler/cloud/transform.hpp>
#include <feeler/cloud/voxel_grid.hpp>

#include "common.hpp"
#include "regions.hpp"

namespace feeler::python {

namespace {

template <class S>
py::tuple filtered(Filtered<S>&& f) {
  return py::make_tuple(to_numpy(std::move(f.points)), f.counts);
}

/// The Python VoxelGrid: one library grid per scalar type, so float32 and float64 clouds both reuse a table.
class PyVoxelGrid {
 public:
  struct VoxelOut {
    py::object centroids;
    py::array_t<std::uint32_t> points_per_voxel;
    FilterCounts counts;
    std::size_t out_of_range = 0;
  };

  explicit PyVoxelGrid(double leaf_size_m)
      : leaf_(leaf_size_m), f_({.leaf_size_m = static_cast<float>(leaf_size_m)}), d_({.leaf_size_m = leaf_size_m}) {}
  double leaf_size_m() const { return leaf_; }

  VoxelOut downsample(const py::handle& points, const RegionArg& region) {
    return with_cloud(points, "VoxelGrid.downsample", [&](const auto& view) {
      using S = typename std::remove_cvref_t<decltype(view)>::Scalar;
      auto& grid = this->grid<S>();
      VoxelResult<S> r;
      {
        py::gil_scoped_release release;
        std::visit([&](const auto& reg) { grid.downsample_into(view, as_scalar<S>(reg), r); }, region);
        keys_.clear();
        for (const VoxelKey& k : grid.keys()) keys_.insert(keys_.end(), {k.x, k.y, k.z});
      }
      return VoxelOut{to_numpy(std::move(r.centroids)), to_numpy(std::move(r.points_per_voxel)), r.counts,
                      r.out_of_range};
    });
  }
  /// The occupied voxels' integer keys (M, 3) of the last call, parallel to its centroids.
  py::array_t<std::int32_t> keys() const { return to_numpy(std::vector<std::int32_t>(keys_), 3); }

 private:
  template <class S>
  VoxelGrid<S>& grid() {
    if constexpr (std::same_as<S, float>)
      return f_;
    else
      return d_;
  }
  double leaf_;
  VoxelGrid<float> f_;
  VoxelGrid<double> d_;
  std::vector<std::int32_t> keys_;
};

}  // namespace

void bind_regions(py::module_& m) {
  py::class_<Everywhere>(m, "Everywhere", "The region that keeps every finite point").def(py::init<>());
  py::class_<Sphere<float>>(m, "Sphere", "Closed ball: |p - center| <= radius_m")
      .def(py::init([](const py::handle& center, float radius_m) {
             return Sphere<float>{to_point<float>(center, "Sphere.center"), radius_m};
           }),
           py::arg("center") = py::make_tuple(0, 0, 0), py::arg("radius_m") = 1.0f)
      .def_property(
          "center", [](const Sphere<float>& s) { return point_array(s.center); },
          [](Sphere<float>& s, const py::handle& p) { s.center = to_point<float>(p, "Sphere.center"); })
      .def_readwrite("radius_m", &Sphere<float>::radius_m)
      .def("contains", [](const Sphere<float>& s, const py::handle& p) { return s.contains(to_point<float>(p, "p")); });
  py::class_<Box<float>>(m, "Box", "Closed axis-aligned box: min <= p <= max per axis")
      .def(py::init([](const py::handle& min, const py::handle& max) {
             return Box<float>{to_point<float>(min, "Box.min"), to_point<float>(max, "Box.max")};
           }),
           py::arg("min") = py::make_tuple(-1, -1, -1), py::arg("max") = py::make_tuple(1, 1, 1))
      .def_property(
          "min", [](const Box<float>& b) { return point_array(b.min); },
          [](Box<float>& b, const py::handle& p) { b.min = to_point<float>(p, "Box.min"); })
      .def_property(
          "max", [](const Box<float>& b) { return point_array(b.max); },
          [](Box<float>& b, const py::handle& p) { b.max = to_point<float>(p, "Box.max"); })
      .def("contains", [](const Box<float>& b, const py::handle& p) { return b.contains(to_point<float>(p, "p")); });
  py::class_<GroundPlane<float>>(m, "GroundPlane", "Ground plane: height of p = up . p + offset_m")
      .def(py::init([](const py::handle& up, float offset_m) {
             return GroundPlane<float>{to_point<float>(up, "GroundPlane.up"), offset_m};
           }),
           py::arg("up") = py::make_tuple(0, -1, 0), py::arg("offset_m") = 0.3f)
      .def_static("level", &GroundPlane<float>::level, py::arg("ground_y_m"),
                  "The level plane y = ground_y_m of a camera frame with y down")
      .def_property(
          "up", [](const GroundPlane<float>& g) { return point_array(g.up); },
          [](GroundPlane<float>& g, const py::handle& p) { g.up = to_point<float>(p, "GroundPlane.up"); })
      .def_readwrite("offset_m", &GroundPlane<float>::offset_m)
      .def("height",
           [](const GroundPlane<float>& g, const py::handle& p) { return g.height(to_point<float>(p, "p")); });
  py::class_<ReachAboveGround<float>>(m, "ReachAboveGround",
                                      "The agent's crop: inside the antenna's reach, above the ground plus clearance")
      .def(py::init([](const Sphere<float>& reach, const GroundPlane<float>& ground, float clearance) {
             return ReachAboveGround<float>{reach, ground, clearance};
           }),
           py::arg("reach") = Sphere<float>{}, py::arg("ground") = GroundPlane<float>{},
           py::arg("ground_clearance_m") = 0.02f)
      .def_readwrite("reach", &ReachAboveGround<float>::reach)
      .def_readwrite("ground", &ReachAboveGround<float>::ground)
      .def_readwrite("ground_clearance_m", &ReachAboveGround<float>::ground_clearance_m)
      .def("contains",
           [](const ReachAboveGround<float>& r, const py::handle& p) { return r.contains(to_point<float>(p, "p")); });
}

void bind_cloud(py::module_& m) {
  bind_regions(m);

  m.def(
      "crop",
      [](const py::handle& points, const RegionArg& region) {
        return with_cloud(points, "crop", [&](const auto& view) {
          using S = typename std::remove_cvref_t<decltype(view)>::Scalar;
          Filtered<S> f;
          {
            py::gil_scoped_release release;
            f = std::visit([&](const auto& reg) { return feeler::crop(view, as_scalar<S>(reg)); }, region);
          }
          return filtered(std::move(f));
        });
      },
      py::arg("points"), py::arg("region") = Everywhere{},
      "(points, counts): the finite points inside `region`, in input order, as a new (K, 3) array");
  m.def(
      "crop_indices",
      [](const py::handle& points, const RegionArg& region) {
        return with_cloud(points, "crop_indices", [&](const auto& view) {
          using S = typename std::remove_cvref_t<decltype(view)>::Scalar;
          FilteredIndices f;
          {
            py::gil_scoped_release release;
            f = std::visit([&](const auto& reg) { return feeler::crop_indices(view, as_scalar<S>(reg)); }, region);
          }
          return py::make_tuple(to_numpy(std::move(f.indices)), f.counts);
        });
      },
      py::arg("points"), py::arg("region") = Everywhere{},
      "(indices, counts): uint32 indices of the finite points inside `region`, ascending");
  m.def(
      "finite",
      [](const py::handle& points) {
        return with_cloud(points, "finite", [&](const auto& view) { return filtered(feeler::finite(view)); });
      },
      py::arg("points"), "(points, counts): the finite points, in input order");
  m.def(
      "transform",
      [](const py::handle& points, const py::array_t<double, py::array::c_style | py::array::forcecast>& T) {
        if (T.ndim() != 2 || T.shape(0) != 4 || T.shape(1) != 4) value_error("transform: T must be a 4 x 4 matrix");
        Eigen::Matrix4d M;
        for (int r = 0; r < 4; ++r)
          for (int c = 0; c < 4; ++c) M(r, c) = T.at(r, c);
        return with_cloud(points, "transform", [&](const auto& view) {
          using S = typename std::remove_cvref_t<decltype(view)>::Scalar;
          Isometry3<S> iso;
          iso.matrix() = M.cast<S>();
          return filtered(feeler::transform(view, iso));
        });
      },
      py::arg("points"), py::arg("T_to_from"),
      "(points, counts): T_to_from (4 x 4, rigid) applied to the finite points");

  py::class_<PyVoxelGrid::VoxelOut>(m, "VoxelResult", "One centroid per occupied voxel (paper II.C)")
      .def_readonly("centroids", &PyVoxelGrid::VoxelOut::centroids, "(M, 3), in order of first occupancy")
      .def_readonly("points_per_voxel", &PyVoxelGrid::VoxelOut::points_per_voxel, "uint32 (M,), parallel")
      .def_readonly("counts", &PyVoxelGrid::VoxelOut::counts)
      .def_readonly("out_of_range", &PyVoxelGrid::VoxelOut::out_of_range);
  py::class_<PyVoxelGrid>(m, "VoxelGrid", "Reusable voxel grid (paper II.C: 1 cm leaves); keep one per pipeline")
      .def(py::init<double>(), py::arg("leaf_size_m") = 0.01)
      .def_property_readonly("leaf_size_m", &PyVoxelGrid::leaf_size_m)
      .def("downsample", &PyVoxelGrid::downsample, py::arg("points"), py::arg("region") = Everywhere{},
           "Centroids of the voxels holding finite points inside `region` (dtype of the input)")
      .def("keys", &PyVoxelGrid::keys, "int32 (M, 3) voxel indices of the last downsample, parallel to centroids");
}

}  // namespace feeler::python
