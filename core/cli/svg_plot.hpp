// Small SVG line plots for reports (alignment rates against offset, design convergence):
// one or more panels side by side, each with its own x axis, y from 0 to the panel's ymax.
#pragma once
#include <string>
#include <vector>

namespace ff::cli {

struct Series {
  std::string label, colour;
  std::vector<double> x, y;
};

struct Panel {
  std::string title, x_label, y_label;
  double y_min = 0, y_max = 100;
  std::vector<Series> series;
};

/// Text for SVG or HTML: < > & and " as entities.
std::string xml_escape(const std::string& s);

/// The SVG document of the panels laid out in a grid of `columns`.
std::string svg_plot(const std::string& title, const std::vector<Panel>& panels, int columns = 3);

/// Writes `svg` to path (atomically) and, where rsvg-convert is installed, a PNG beside it.
/// Returns the PNG path or "" when none was made.
std::string write_svg_and_png(const std::string& path, const std::string& svg);

}  // namespace ff::cli
