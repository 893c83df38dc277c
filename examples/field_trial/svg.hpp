// A tiny SVG plot writer for the field-trial figures: axes, points, polylines, labels. Written by
// hand because the demo needs four plain plots and no plotting dependency.
#pragma once

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace field_trial {

class SvgPlot {
 public:
  SvgPlot(std::string title, std::string x_label, std::string y_label)
      : title_(std::move(title)), x_label_(std::move(x_label)), y_label_(std::move(y_label)) {}

  /// Data range; call before drawing.
  void range(double x0, double x1, double y0, double y1) {
    x0_ = x0, x1_ = x1 > x0 ? x1 : x0 + 1, y0_ = y0, y1_ = y1 > y0 ? y1 : y0 + 1;
  }
  void point(double x, double y, const std::string& colour, double radius_px = 3) {
    body_ << "<circle cx='" << px(x) << "' cy='" << py(y) << "' r='" << radius_px << "' fill='" << colour << "'/>\n";
  }
  void line(const std::vector<std::pair<double, double>>& xy, const std::string& colour, bool dashed = false) {
    body_ << "<polyline fill='none' stroke='" << colour << "' stroke-width='1.5'"
          << (dashed ? " stroke-dasharray='6,4'" : "") << " points='";
    for (const auto& [x, y] : xy) body_ << px(x) << "," << py(y) << " ";
    body_ << "'/>\n";
  }
  void text(double x, double y, const std::string& s, const std::string& colour = "black") {
    body_ << "<text x='" << px(x) + 4 << "' y='" << py(y) - 4 << "' font-size='11' fill='" << colour << "'>" << s
          << "</text>\n";
  }
  void legend(const std::string& s, const std::string& colour) { legend_.emplace_back(s, colour); }

  bool write(const std::string& path) const {
    std::ofstream f(path);
    if (!f) return false;
    f << "<svg xmlns='http://www.w3.org/2000/svg' width='" << kW << "' height='" << kH << "'>\n"
      << "<rect width='100%' height='100%' fill='white'/>\n"
      << "<text x='" << kW / 2 << "' y='20' text-anchor='middle' font-size='14'>" << title_ << "</text>\n"
      << "<rect x='" << kL << "' y='" << kT << "' width='" << kW - kL - kR << "' height='" << kH - kT - kB
      << "' fill='none' stroke='black'/>\n";
    for (int i = 0; i <= 4; ++i) {  // ticks
      const double x = x0_ + (x1_ - x0_) * i / 4, y = y0_ + (y1_ - y0_) * i / 4;
      f << "<text x='" << px(x) << "' y='" << kH - kB + 15 << "' text-anchor='middle' font-size='10'>" << fmt(x)
        << "</text>\n<text x='" << kL - 5 << "' y='" << py(y) + 3 << "' text-anchor='end' font-size='10'>" << fmt(y)
        << "</text>\n";
    }
    f << "<text x='" << kW / 2 << "' y='" << kH - 8 << "' text-anchor='middle' font-size='12'>" << x_label_
      << "</text>\n<text transform='translate(14," << kH / 2 << ") rotate(-90)' text-anchor='middle' font-size='12'>"
      << y_label_ << "</text>\n"
      << body_.str();
    for (std::size_t i = 0; i < legend_.size(); ++i)
      f << "<text x='" << kW - kR - 150 << "' y='" << kT + 15 + 14 * i << "' font-size='11' fill='" << legend_[i].second
        << "'>" << legend_[i].first << "</text>\n";
    f << "</svg>\n";
    return bool(f);
  }

 private:
  static constexpr int kW = 640, kH = 420, kL = 60, kR = 20, kT = 30, kB = 45;
  double px(double x) const { return kL + (x - x0_) / (x1_ - x0_) * (kW - kL - kR); }
  double py(double y) const { return kH - kB - (y - y0_) / (y1_ - y0_) * (kH - kT - kB); }
  static std::string fmt(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.3g", v);
    return b;
  }

  std::string title_, x_label_, y_label_;
  double x0_ = 0, x1_ = 1, y0_ = 0, y1_ = 1;
  std::ostringstream body_;
  std::vector<std::pair<std::string, std::string>> legend_;
};

/// Score in [0, 1] to a blue (low) .. red (high) colour.
inline std::string score_colour(double s) {
  s = std::clamp(s, 0.0, 1.0);
  char b[16];
  std::snprintf(b, sizeof b, "#%02x%02x%02x", int(255 * s), int(80 * (1 - std::abs(2 * s - 1))), int(255 * (1 - s)));
  return b;
}

}  // namespace field_trial
