// The segment list feeler_evaluate reads: a CSV with header path,label[,group][,environment], one labelled object
// a row.
#pragma once

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "feeler/core/label.hpp"

namespace feeler_examples {

struct Segment {
  std::string path;  ///< resolved: absolute, or relative to the CSV's folder
  feeler::Label label = feeler::Label::NotTraversable;
  std::string group;  ///< empty when the CSV has no group column
  /// The place the segment was seen in (the online protocol's unit); the group when the CSV has no environment
  /// column, empty when it has neither.
  std::string environment;
  std::size_t line = 0;
};

struct SegmentList {
  std::vector<Segment> segments;
  bool has_groups = false;
  bool has_environments = false;  ///< an environment column (else environments fall back to groups)
};

/// Parses `csv_path`. Fields are comma separated, optionally double-quoted ("a, b" and "" inside quotes);
/// blank lines are skipped. Throws std::runtime_error naming the file and line of the first bad row.
inline SegmentList read_segment_list(const std::string& csv_path) {
  std::ifstream in(csv_path);
  if (!in) throw std::runtime_error("'" + csv_path + "': cannot open the segment list");
  const auto fail = [&](std::size_t line, const std::string& what) {
    throw std::runtime_error("'" + csv_path + "', line " + std::to_string(line) + ": " + what);
  };
  const auto split = [&](const std::string& text, std::size_t line) {
    std::vector<std::string> f(1);
    bool quoted = false;
    for (std::size_t i = 0; i < text.size(); ++i) {
      const char c = text[i];
      if (quoted && c == '"' && i + 1 < text.size() && text[i + 1] == '"')
        f.back() += '"', ++i;
      else if (c == '"')
        quoted = !quoted;
      else if (c == ',' && !quoted)
        f.emplace_back();
      else if (c != '\r' || quoted)
        f.back() += c;
    }
    if (quoted) fail(line, "an unterminated quote");
    for (auto& s : f) {  // trim spaces around unquoted fields
      const auto a = s.find_first_not_of(" \t"), b = s.find_last_not_of(" \t");
      s = a == std::string::npos ? "" : s.substr(a, b - a + 1);
    }
    return f;
  };
  const std::filesystem::path folder = std::filesystem::path(csv_path).parent_path();
  SegmentList out;
  std::string text;
  std::size_t line = 0;
  int path_col = -1, label_col = -1, group_col = -1, environment_col = -1;
  std::size_t columns = 0;
  while (std::getline(in, text)) {
    ++line;
    if (text.find_first_not_of(" \t\r") == std::string::npos) continue;
    const auto f = split(text, line);
    if (path_col < 0) {  // the header
      for (std::size_t i = 0; i < f.size(); ++i) {
        if (f[i] == "path")
          path_col = static_cast<int>(i);
        else if (f[i] == "label")
          label_col = static_cast<int>(i);
        else if (f[i] == "group")
          group_col = static_cast<int>(i);
        else if (f[i] == "environment")
          environment_col = static_cast<int>(i);
      }
      if (path_col < 0 || label_col < 0)
        fail(line, "the header must name the columns path and label (and optionally group and environment)");
      columns = f.size();
      out.has_groups = group_col >= 0;
      out.has_environments = environment_col >= 0;
      continue;
    }
    if (f.size() != columns)
      fail(line, "expected " + std::to_string(columns) + " fields, got " + std::to_string(f.size()));
    Segment s;
    s.line = line;
    const std::string& p = f[static_cast<std::size_t>(path_col)];
    if (p.empty()) fail(line, "empty path");
    s.path = std::filesystem::path(p).is_absolute() ? p : (folder / p).string();
    const std::string& l = f[static_cast<std::size_t>(label_col)];
    if (l == "traversable")
      s.label = feeler::Label::Traversable;
    else if (l == "not_traversable")
      s.label = feeler::Label::NotTraversable;
    else
      fail(line, "label must be traversable or not_traversable, got '" + l + "'");
    if (group_col >= 0) {
      s.group = f[static_cast<std::size_t>(group_col)];
      if (s.group.empty()) fail(line, "empty group (leave the column out altogether for no groups)");
    }
    if (environment_col >= 0) {
      s.environment = f[static_cast<std::size_t>(environment_col)];
      if (s.environment.empty())
        fail(line, "empty environment (leave the column out altogether: environments are then the groups)");
    } else {
      s.environment = s.group;
    }
    out.segments.push_back(std::move(s));
  }
  if (path_col < 0) fail(line, "no header line");
  if (out.segments.empty()) fail(line, "no segments");
  return out;
}

}  // namespace feeler_examples
