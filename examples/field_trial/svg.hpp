// A small SVG plot writer for the field-trial figures: round ("nice number") ticks, the legend beside
// the plot area (never over the data, always on the canvas), equal aspect for spatial views, error bars
// and bands for the spread over seeds, and a distinct marker for the paper's values. Written by hand
// because the demo needs a few plain plots and no plotting dependency.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace field_trial {

/// Axis ticks: multiples of `step` from `first` to `last`, step = {1, 2, 2.5, 5} x 10^k.
struct Ticks {
  double step = 1, first = 0, last = 1;
  int decimals = 0;  ///< digits after the point that print every tick exactly
  std::vector<double> values() const {
    std::vector<double> v;
    const long n = std::lround((last - first) / step);
    for (long i = 0; i <= n; ++i) {
      const double x = first + double(i) * step;
      v.push_back(std::abs(x) < 1e-9 * step ? 0.0 : x);  // no "-0"
    }
    return v;
  }
  std::string label(double v) const {
    char b[32];
    std::snprintf(b, sizeof b, "%.*f", decimals, std::abs(v) < 1e-9 * step ? 0.0 : v);
    return b;
  }
};

/// The smallest nice step whose tick range [floor(lo/step), ceil(hi/step)] x step covers [lo, hi] in at most
/// `max_intervals` intervals. lo == hi is widened to one unit of its magnitude; lo > hi or non-finite throws.
inline Ticks nice_ticks(double lo, double hi, int max_intervals = 6) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || lo > hi || max_intervals < 1)
    throw std::invalid_argument("nice_ticks: need finite lo <= hi and max_intervals >= 1");
  if (lo == hi) {
    const double w = lo == 0 ? 1 : std::pow(10.0, std::floor(std::log10(std::abs(lo))));
    lo -= w, hi += w;
  }
  const double raw = (hi - lo) / max_intervals;
  int exponent = int(std::floor(std::log10(raw)));
  constexpr double kMantissas[] = {1, 2, 2.5, 5};
  const double eps = 1e-9;  // so that 0.3 / 0.1 counts as 3 intervals, not 4
  for (;; ++exponent)
    for (double m : kMantissas) {
      const double step = m * std::pow(10.0, exponent);
      const double a = std::floor(lo / step + eps), b = std::ceil(hi / step - eps);
      if (b - a > max_intervals) continue;
      Ticks t{step, a * step, b * step, 0};
      t.decimals = std::max(0, -exponent + (m == 2.5 ? 1 : 0));
      return t;
    }
}

/// Score in [0, 1] to the colour of its Table I band (cut points grey).
inline const char* score_band_colour(double s, double cutoff) {
  if (s < cutoff) return "#c7c7c7";
  return s >= 0.9 ? "#d62728" : s >= 0.7 ? "#ff7f0e" : "#1f77b4";
}

class SvgPlot {
 public:
  enum class Swatch { Point, Line, Dashed, Band, Paper };

  SvgPlot(std::string title, std::string x_label, std::string y_label)
      : title_(std::move(title)), x_label_(std::move(x_label)), y_label_(std::move(y_label)) {}

  /// The data range to show (widened to round ticks); call before drawing.
  void range(double x0, double x1, double y0, double y1) {
    x_ = nice_ticks(x0, x1), y_ = nice_ticks(y0, y1);
    if (equal_) {  // one step for both axes, so ticks read alike
      const double step = std::max(x_.step, y_.step);
      x_ = nice_ticks_with(x0, x1, step), y_ = nice_ticks_with(y0, y1, step);
    }
    if (!categories_.empty()) x_ = Ticks{1, -0.5, double(categories_.size()) - 0.5, 0};
    const double sx = double(kMaxPlotW) / (x_.last - x_.first), sy = double(kMaxPlotH) / (y_.last - y_.first);
    if (equal_)
      sx_ = sy_ = std::min(sx, sy);
    else
      sx_ = sx, sy_ = sy;
    plot_w_ = int(std::lround(sx_ * (x_.last - x_.first))), plot_h_ = int(std::lround(sy_ * (y_.last - y_.first)));
  }
  /// Spatial views: one metre is as long on both axes. Call before range().
  void equal_aspect() { equal_ = true; }
  /// Name the x ticks (categories at x = 0, 1, ...) instead of numbering them. Call before range().
  void x_categories(std::vector<std::string> names) { categories_ = std::move(names); }

  void point(double x, double y, const std::string& colour, double radius_px = 3) {
    body_ << "<circle cx='" << px(x) << "' cy='" << py(y) << "' r='" << radius_px << "' fill='" << colour << "'/>\n";
  }
  /// The paper's value: a hollow diamond, unlike any of our markers.
  void paper_point(double x, double y, const std::string& colour = "black") {
    const double cx = px(x), cy = py(y), r = 5;
    body_ << "<polygon fill='white' stroke='" << colour << "' stroke-width='1.5' points='" << cx << "," << cy - r << " "
          << cx + r << "," << cy << " " << cx << "," << cy + r << " " << cx - r << "," << cy << "'/>\n";
  }
  void line(const std::vector<std::pair<double, double>>& xy, const std::string& colour, bool dashed = false) {
    body_ << "<polyline fill='none' stroke='" << colour << "' stroke-width='1.5'"
          << (dashed ? " stroke-dasharray='6,4'" : "") << " points='";
    for (const auto& [x, y] : xy) body_ << px(x) << "," << py(y) << " ";
    body_ << "'/>\n";
  }
  /// A vertical error bar from y - e to y + e with caps.
  void error_bar(double x, double y, double e, const std::string& colour) {
    const double X = px(x), a = py(y - e), b = py(y + e);
    body_ << "<path fill='none' stroke='" << colour << "' stroke-width='1' d='M" << X << "," << a << "V" << b << "M"
          << X - 3 << "," << a << "H" << X + 3 << "M" << X - 3 << "," << b << "H" << X + 3 << "'/>\n";
  }
  /// A translucent band between lower and upper (the spread over seeds) along x.
  void band(const std::vector<double>& x, const std::vector<double>& lower, const std::vector<double>& upper,
            const std::string& colour) {
    body_ << "<polygon fill='" << colour << "' fill-opacity='0.2' stroke='none' points='";
    for (std::size_t i = 0; i < x.size(); ++i) body_ << px(x[i]) << "," << py(upper[i]) << " ";
    for (std::size_t i = x.size(); i-- > 0;) body_ << px(x[i]) << "," << py(lower[i]) << " ";
    body_ << "'/>\n";
  }
  /// A small label beside a data point, kept inside the plot area.
  void text(double x, double y, const std::string& s, const std::string& colour = "black") {
    const double X = std::min(px(x) + 4, kL + plot_w_ - text_width(s, 10)), Y = std::max(py(y) - 4, double(kT + 10));
    body_ << "<text x='" << X << "' y='" << Y << "' font-size='10' fill='" << colour << "'>" << s << "</text>\n";
  }
  void legend(const std::string& s, const std::string& colour, Swatch swatch = Swatch::Point) {
    legend_.push_back({s, colour, swatch});
  }

  bool write(const std::string& path) const {
    std::ofstream f(path);
    if (!f) return false;
    const int legend_w = legend_width(), plot_right = kL + plot_w_;
    const int w = std::max({plot_right + kGap + legend_w + kPad, int(text_width(title_, 14)) + 2 * kPad,
                            kL + int(text_width(x_label_, 12)) + kPad});
    const int h = std::max(kT + plot_h_ + kB, kT + 16 * int(legend_.size()) + kPad);
    f << "<svg xmlns='http://www.w3.org/2000/svg' width='" << w << "' height='" << h << "' viewBox='0 0 " << w << " "
      << h << "' font-family='DejaVu Sans, sans-serif'>\n"
      << "<rect width='100%' height='100%' fill='white'/>\n"
      << "<text x='" << w / 2 << "' y='20' text-anchor='middle' font-size='14'>" << title_ << "</text>\n";
    write_axes(f);
    // The data are clipped to the plot area: a fit line or an error bar never runs into the legend or the ticks.
    f << "<clipPath id='plot-area'><rect x='" << kL << "' y='" << kT << "' width='" << plot_w_ << "' height='"
      << plot_h_ << "'/></clipPath>\n<g clip-path='url(#plot-area)'>\n"
      << body_.str() << "</g>\n";
    f << "<text x='" << kL + plot_w_ / 2 << "' y='" << kT + plot_h_ + kB - 10
      << "' text-anchor='middle' font-size='12'>" << x_label_ << "</text>\n<text transform='translate(16,"
      << kT + plot_h_ / 2 << ") rotate(-90)' text-anchor='middle' font-size='12'>" << y_label_ << "</text>\n";
    for (std::size_t i = 0; i < legend_.size(); ++i) write_legend_entry(f, plot_right + kGap, kT + 16 * int(i), i);
    f << "</svg>\n";
    return bool(f);
  }

 private:
  struct Entry {
    std::string text, colour;
    Swatch swatch;
  };
  // Margins: left holds the y ticks and label, bottom the x ticks and label; the legend sits right of the plot.
  static constexpr int kMaxPlotW = 480, kMaxPlotH = 320, kL = 64, kT = 34, kB = 46, kGap = 16, kPad = 10;
  static constexpr int kSwatchW = 22;

  static Ticks nice_ticks_with(double lo, double hi, double step) {
    Ticks t{step, std::floor(lo / step + 1e-9) * step, std::ceil(hi / step - 1e-9) * step, 0};
    if (t.last <= t.first) t.last = t.first + step;
    t.decimals = nice_ticks(0, step, 1).decimals;
    return t;
  }
  /// Width of a string in px at `size` (DejaVu Sans averages about 0.6 em per character; a little more is safe).
  static double text_width(const std::string& s, double size) { return 0.62 * size * double(s.size()); }
  int legend_width() const {
    double w = 0;
    for (const Entry& e : legend_) w = std::max(w, text_width(e.text, 11));
    return legend_.empty() ? 0 : kSwatchW + 6 + int(std::ceil(w));
  }
  double px(double x) const { return kL + (x - x_.first) * sx_; }
  double py(double y) const { return kT + plot_h_ - (y - y_.first) * sy_; }

  void write_axes(std::ofstream& f) const {
    f << "<rect x='" << kL << "' y='" << kT << "' width='" << plot_w_ << "' height='" << plot_h_
      << "' fill='none' stroke='black'/>\n";
    const int bottom = kT + plot_h_;
    if (categories_.empty()) {
      for (double x : x_.values())
        f << "<path stroke='black' d='M" << px(x) << "," << bottom << "v4'/><text x='" << px(x) << "' y='"
          << bottom + 16 << "' text-anchor='middle' font-size='10'>" << x_.label(x) << "</text>\n";
    } else {
      for (std::size_t i = 0; i < categories_.size(); ++i)
        f << "<text x='" << px(double(i)) << "' y='" << bottom + 16 << "' text-anchor='middle' font-size='10'>"
          << categories_[i] << "</text>\n";
    }
    for (double y : y_.values())
      f << "<path stroke='#e0e0e0' d='M" << kL << "," << py(y) << "h" << plot_w_ << "'/><text x='" << kL - 6 << "' y='"
        << py(y) + 3.5 << "' text-anchor='end' font-size='10'>" << y_.label(y) << "</text>\n";
  }
  void write_legend_entry(std::ofstream& f, int x, int y, std::size_t i) const {
    const Entry& e = legend_[i];
    const int cy = y + 8;
    switch (e.swatch) {
      case Swatch::Point:
        f << "<circle cx='" << x + kSwatchW / 2 << "' cy='" << cy << "' r='3.5' fill='" << e.colour << "'/>";
        break;
      case Swatch::Line:
      case Swatch::Dashed:
        f << "<path stroke='" << e.colour << "' stroke-width='1.5'"
          << (e.swatch == Swatch::Dashed ? " stroke-dasharray='6,4'" : "") << " d='M" << x << "," << cy << "h"
          << kSwatchW << "'/>";
        break;
      case Swatch::Band:
        f << "<rect x='" << x << "' y='" << cy - 5 << "' width='" << kSwatchW << "' height='10' fill='" << e.colour
          << "' fill-opacity='0.2'/>";
        break;
      case Swatch::Paper:
        f << "<polygon fill='white' stroke='" << e.colour << "' stroke-width='1.5' points='" << x + 11 << "," << cy - 5
          << " " << x + 16 << "," << cy << " " << x + 11 << "," << cy + 5 << " " << x + 6 << "," << cy << "'/>";
        break;
    }
    f << "<text x='" << x + kSwatchW + 6 << "' y='" << cy + 4 << "' font-size='11'>" << e.text << "</text>\n";
  }

  std::string title_, x_label_, y_label_;
  Ticks x_ = nice_ticks(0, 1), y_ = nice_ticks(0, 1);
  bool equal_ = false;
  double sx_ = kMaxPlotW, sy_ = kMaxPlotH;
  int plot_w_ = kMaxPlotW, plot_h_ = kMaxPlotH;
  std::vector<std::string> categories_;
  std::ostringstream body_;
  std::vector<Entry> legend_;
};

}  // namespace field_trial
