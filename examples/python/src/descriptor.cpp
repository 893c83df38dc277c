// Bindings of descriptor/ (paper II.C): the paper's line histogram (fixed 16 x 14 and run-time grids), the
// recommended local geometry, their concatenation, and the layouts the memory reads.
#include <variant>

#include <feeler/descriptor/concatenation.hpp>
#include <feeler/descriptor/dynamic_line_histogram.hpp>
#include <feeler/descriptor/line_histogram.hpp>
#include <feeler/descriptor/local_geometry.hpp>
#include <feeler/descriptor/recommended.hpp>

#include "common.hpp"

namespace feeler::python {

namespace {

using PaperLineHistogram = LineHistogram<>;
using LineHistogramAndGeometry = Concatenation<PaperLineHistogram, LocalGeometry>;
using AnyView = std::variant<StridedView<float>, StridedView<double>>;

/// A line histogram's result in numpy: the descriptor, the (lines, columns) grid of counts, what was binned.
struct GridResult {
  py::array_t<float> descriptor;
  py::array_t<std::uint32_t> bins;
  DescriptorCounts counts;
  XyRect window;
};

template <class R>
GridResult grid_result(const R& r, std::size_t columns) {
  return {to_numpy(std::vector<float>(r.descriptor.begin(), r.descriptor.end())),
          to_numpy(std::vector<std::uint32_t>(r.bins.begin(), r.bins.end()), columns), r.counts, r.window};
}

/// The fewest finite points a descriptor describes: fewer give a vector that says nothing of the object (the line
/// histogram of no point, or local geometry whose every neighbourhood is too small: histograms of zeros), so the
/// bindings refuse them with a ValueError rather than return it.
template <class D>
std::size_t min_points(const D&) {
  return 1;
}
inline std::size_t min_points(const LocalGeometry& g) { return g.settings().min_neighbors; }
inline std::size_t min_points(const LineHistogramAndGeometry& c) { return min_points(std::get<1>(c.parts())); }

template <class View>
std::size_t finite_points(const View& v) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < v.size(); ++i) n += v[i].allFinite();
  return n;
}

template <class D, class View>
void check_enough_points(const D& d, const View& v, const std::string& what) {
  const std::size_t n = finite_points(v), need = min_points(d);
  if (n < need)
    value_error(what + " has " + std::to_string(n) + " finite points, fewer than the " + std::to_string(need) +
                " this descriptor describes (min_points): too small to be an object");
}

/// describe and describe_many, the same for every descriptor; the GIL is released while it computes.
template <class D, class... Extra>
void descriptor_methods(py::class_<D, Extra...>& c) {
  c.def_property_readonly("layout", &D::layout, "name, version, dimension and blocks (what the memory reads)")
      .def_property_readonly(
          "min_points", [](const D& d) { return min_points(d); },
          "describe and describe_many refuse a cloud of fewer finite points (ValueError)")
      .def(
          "describe",
          [](const D& d, const py::handle& points) {
            return with_cloud(points, "describe", [&](const auto& view) {
              check_enough_points(d, view, "describe: the cloud");
              std::vector<float> out(d.layout().dimension);
              {
                py::gil_scoped_release release;
                d.describe(view, std::span<float>(out));
              }
              return to_numpy(std::move(out));
            });
          },
          py::arg("points"),
          "The descriptor of an object's points (levelled ground frame), float32 (dimension,); ValueError for fewer "
          "than min_points finite points")
      .def(
          "describe_many",
          [](const D& d, const py::sequence& clouds) {
            std::vector<AnyView> views;  // `clouds` keeps every buffer alive while the GIL is released
            for (const py::handle& c : clouds)
              views.push_back(with_cloud(c, "describe_many", [&](const auto& v) {
                check_enough_points(d, v, "describe_many: cloud " + std::to_string(views.size()));
                return AnyView(v);
              }));
            const std::size_t dim = d.layout().dimension;
            std::vector<float> out(views.size() * dim);
            {
              py::gil_scoped_release release;
              for (std::size_t i = 0; i < views.size(); ++i)
                std::visit([&](const auto& v) { d.describe(v, std::span<float>(out).subspan(i * dim, dim)); },
                           views[i]);
            }
            return to_numpy(std::move(out), dim);
          },
          py::arg("clouds"), "One descriptor per cloud of a sequence, float32 (len(clouds), dimension)");
}

LocalGeometry::Settings geometry_settings(const py::kwargs& kw) {
  LocalGeometry::Settings s;
  for (const auto& [key, value] : kw) {
    const std::string k = py::str(key);
    if (k == "radii_m")
      s.radii_m = value.cast<std::vector<float>>();
    else if (k == "leaf_fraction")
      s.leaf_fraction = value.cast<float>();
    else if (k == "min_neighbors")
      s.min_neighbors = value.cast<std::size_t>();
    else if (k == "histogram_bins")
      s.histogram_bins = value.cast<std::size_t>();
    else if (k == "height_bands_m")
      s.height_bands_m = value.cast<std::vector<float>>();
    else if (k == "roughness_window_m")
      s.roughness_window_m = value.cast<float>();
    else if (k == "roughness_band_m")
      s.roughness_band_m = value.cast<float>();
    else if (k == "roughness_leaf_m")
      s.roughness_leaf_m = value.cast<float>();
    else if (k == "rough_m")
      s.rough_m = value.cast<float>();
    else if (k == "window_height_m")
      s.window_height_m = value.cast<float>();
    else if (k == "window_half_width_m")
      s.window_half_width_m = value.cast<float>();
    else
      value_error("LocalGeometry: unknown setting '" + k + "'");
  }
  return s;
}

}  // namespace

void bind_descriptor(py::module_& m) {
  py::class_<DescriptorBlock>(m, "DescriptorBlock", "A named range of a descriptor's values a metric weights as one")
      .def_readonly("name", &DescriptorBlock::name)
      .def_readonly("offset", &DescriptorBlock::offset)
      .def_readonly("size", &DescriptorBlock::size)
      .def_readonly("weight", &DescriptorBlock::weight)
      .def_readonly("nominal_scale", &DescriptorBlock::nominal_scale);
  py::class_<DescriptorLayout>(m, "DescriptorLayout", "What a descriptor is: name, version, dimension, blocks")
      .def_static("plain", &DescriptorLayout::plain, py::arg("dimension"), py::arg("name") = "plain",
                  py::arg("version") = "v1", "One block 'values' over `dimension` values")
      .def_readonly("name", &DescriptorLayout::name)
      .def_readonly("version", &DescriptorLayout::version)
      .def_readonly("dimension", &DescriptorLayout::dimension)
      .def_readonly("blocks", &DescriptorLayout::blocks)
      .def("id", &DescriptorLayout::id, "The complete name a memory and a journal check")
      .def("__repr__", [](const DescriptorLayout& l) { return "DescriptorLayout(" + l.id() + ")"; });

  py::class_<DescriptorCounts>(m, "DescriptorCounts", "input == used + non_finite + outside_window")
      .def_readonly("input", &DescriptorCounts::input)
      .def_readonly("used", &DescriptorCounts::used)
      .def_readonly("non_finite", &DescriptorCounts::non_finite)
      .def_readonly("outside_window", &DescriptorCounts::outside_window);
  py::class_<XyRect>(m, "XyRect", "The camera-frame xy rectangle a grid covered (y down)")
      .def_readonly("x_min_m", &XyRect::x_min_m)
      .def_readonly("x_max_m", &XyRect::x_max_m)
      .def_readonly("y_min_m", &XyRect::y_min_m)
      .def_readonly("y_max_m", &XyRect::y_max_m);
  py::class_<GridResult>(m, "LineHistogramResult", "A line histogram and the grid behind it")
      .def_readonly("descriptor", &GridResult::descriptor, "float32 (4 * lines,): N, W, P, rho blocks, top line first")
      .def_readonly("bins", &GridResult::bins, "uint32 (lines, columns): line 0 is the top (smallest y)")
      .def_readonly("counts", &GridResult::counts)
      .def_readonly("window", &GridResult::window);

  py::class_<PaperLineHistogram> lh(m, "LineHistogram", "The paper's descriptor: 16 x 14 line histogram (II.C)");
  lh.def(py::init<>())
      .def_property_readonly_static("columns", [](py::object) { return PaperLineHistogram::kColumns; })
      .def_property_readonly_static("lines", [](py::object) { return PaperLineHistogram::kLines; })
      .def(
          "compute",
          [](const PaperLineHistogram& d, const py::handle& points) {
            return with_cloud(points, "LineHistogram.compute", [&](const auto& view) {
              PaperLineHistogram::Result r;
              {
                py::gil_scoped_release release;
                r = d.compute(view);
              }
              return grid_result(r, PaperLineHistogram::kColumns);
            });
          },
          py::arg("points"));
  descriptor_methods(lh);

  using Dynamic = DynamicLineHistogram<>;
  py::class_<Dynamic> dlh(m, "DynamicLineHistogram", "The line histogram with its grid chosen at run time");
  dlh.def(
         py::init([](std::size_t columns, std::size_t lines) { return Dynamic({.columns = columns, .lines = lines}); }),
         py::arg("columns") = 16, py::arg("lines") = 14)
      .def_property_readonly("columns", [](const Dynamic& d) { return d.settings().columns; })
      .def_property_readonly("lines", [](const Dynamic& d) { return d.settings().lines; })
      .def(
          "compute",
          [](const Dynamic& d, const py::handle& points) {
            return with_cloud(points, "DynamicLineHistogram.compute", [&](const auto& view) {
              Dynamic::Result r;
              {
                py::gil_scoped_release release;
                r = d.compute(view);
              }
              return grid_result(r, r.columns);
            });
          },
          py::arg("points"));
  descriptor_methods(dlh);

  py::class_<LocalGeometry::Result>(m, "LocalGeometryResult", "The local-geometry descriptor and what went into it")
      .def_property_readonly("values",
                             [](const LocalGeometry::Result& r) { return to_numpy(std::vector<float>(r.values)); })
      .def_readonly("points", &LocalGeometry::Result::points)
      .def_readonly("queries", &LocalGeometry::Result::queries)
      .def_readonly("sparse", &LocalGeometry::Result::sparse);
  py::class_<LocalGeometry> lg(m, "LocalGeometry",
                               "The recommended descriptor: eigenvalue features at two radii, extent, shape, height "
                               "profile, depth spread. Keyword arguments override LocalGeometry::Settings fields.");
  lg.def(py::init([](const py::kwargs& kw) { return LocalGeometry(geometry_settings(kw)); }))
      .def_property_readonly("radii_m", [](const LocalGeometry& d) { return d.settings().radii_m; })
      .def(
          "compute",
          [](const LocalGeometry& d, const py::handle& points) {
            return with_cloud(points, "LocalGeometry.compute", [&](const auto& view) {
              py::gil_scoped_release release;
              return d.compute(view);
            });
          },
          py::arg("points"));
  descriptor_methods(lg);
  m.attr("RecommendedDescriptor") = m.attr("LocalGeometry");
  m.attr("RECOMMENDED_DESCRIPTOR_NAME") = kRecommendedDescriptorName;

  py::class_<LineHistogramAndGeometry> cat(m, "Concatenation",
                                           "The paper's line histogram and the local geometry side by side; each "
                                           "part weighs `weights[i]` of a weighted distance");
  cat.def(py::init([](const PaperLineHistogram& a, const LocalGeometry& b, std::array<float, 2> weights) {
            return LineHistogramAndGeometry(weights, a, b);
          }),
          py::arg("line_histogram") = PaperLineHistogram{}, py::arg("local_geometry") = LocalGeometry{},
          py::arg("weights") = std::array<float, 2>{0.5f, 0.5f});
  descriptor_methods(cat);
}

}  // namespace feeler::python
