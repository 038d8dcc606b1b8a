#include "svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "fingerforge/mesh_io.hpp"
#include "fingerforge/process.hpp"

namespace ff::cli {

std::string xml_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '&') o += "&amp;";
    else if (c == '"') o += "&quot;";
    else o += c;
  }
  return o;
}

namespace {

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

}  // namespace

std::string svg_plot(const std::string& title, const std::vector<Panel>& panels, int columns) {
  const int pw = 320, ph = 240, ml = 50, mr = 12, mt = 28, mb = 42, head = 34, legend = 24;
  const int cols = std::max(1, std::min<int>(columns, static_cast<int>(panels.size())));
  const int rows = static_cast<int>((panels.size() + cols - 1) / cols);
  const int W = cols * pw, H = head + rows * ph + legend;
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H << "\" viewBox=\"0 0 " << W << ' ' << H
    << "\" font-family=\"sans-serif\" font-size=\"11\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  o << "<text x=\"" << W / 2 << "\" y=\"20\" text-anchor=\"middle\" font-size=\"14\">" << xml_escape(title) << "</text>\n";
  for (std::size_t p = 0; p < panels.size(); ++p) {
    const Panel& P = panels[p];
    const int ox = static_cast<int>(p % cols) * pw, oy = head + static_cast<int>(p / cols) * ph;
    const int x0 = ox + ml, x1 = ox + pw - mr, y0 = oy + ph - mb, y1 = oy + mt;
    double xmin = 1e300, xmax = -1e300;
    for (const Series& s : P.series)
      for (double x : s.x) xmin = std::min(xmin, x), xmax = std::max(xmax, x);
    if (!(xmax > xmin)) xmin -= 1, xmax += 1;
    auto X = [&](double x) { return x0 + (x - xmin) / (xmax - xmin) * (x1 - x0); };
    auto Y = [&](double y) { return y0 - (std::clamp(y, P.y_min, P.y_max) - P.y_min) / (P.y_max - P.y_min) * (y0 - y1); };
    o << "<text x=\"" << (x0 + x1) / 2 << "\" y=\"" << oy + 18 << "\" text-anchor=\"middle\" font-size=\"12\">" << xml_escape(P.title)
      << "</text>\n";
    o << "<rect x=\"" << x0 << "\" y=\"" << y1 << "\" width=\"" << x1 - x0 << "\" height=\"" << y0 - y1
      << "\" fill=\"none\" stroke=\"#444\"/>\n";
    for (int k = 0; k <= 4; ++k) {  // grid and tick labels
      const double yv = P.y_min + (P.y_max - P.y_min) * k / 4, xv = xmin + (xmax - xmin) * k / 4;
      o << "<line x1=\"" << x0 << "\" x2=\"" << x1 << "\" y1=\"" << Y(yv) << "\" y2=\"" << Y(yv) << "\" stroke=\"#ddd\"/>";
      o << "<text x=\"" << x0 - 4 << "\" y=\"" << Y(yv) + 4 << "\" text-anchor=\"end\">" << num(yv) << "</text>";
      o << "<text x=\"" << X(xv) << "\" y=\"" << y0 + 14 << "\" text-anchor=\"middle\">" << num(xv) << "</text>\n";
    }
    o << "<text x=\"" << (x0 + x1) / 2 << "\" y=\"" << y0 + 30 << "\" text-anchor=\"middle\">" << xml_escape(P.x_label) << "</text>\n";
    o << "<text transform=\"translate(" << ox + 12 << ',' << (y0 + y1) / 2 << ") rotate(-90)\" text-anchor=\"middle\">"
      << xml_escape(P.y_label) << "</text>\n";
    for (const Series& s : P.series) {
      o << "<polyline fill=\"none\" stroke=\"" << s.colour << "\" stroke-width=\"1.6\" points=\"";
      for (std::size_t i = 0; i < s.x.size(); ++i) o << num(X(s.x[i])) << ',' << num(Y(s.y[i])) << ' ';
      o << "\"/>\n";
    }
  }
  if (!panels.empty()) {
    int lx = 10;
    for (const Series& s : panels[0].series) {
      o << "<line x1=\"" << lx << "\" x2=\"" << lx + 20 << "\" y1=\"" << H - 10 << "\" y2=\"" << H - 10 << "\" stroke=\"" << s.colour
        << "\" stroke-width=\"2\"/><text x=\"" << lx + 24 << "\" y=\"" << H - 6 << "\">" << xml_escape(s.label) << "</text>\n";
      lx += 40 + 7 * static_cast<int>(s.label.size());
    }
  }
  o << "</svg>\n";
  return o.str();
}

std::string write_svg_and_png(const std::string& path, const std::string& svg) {
  write_file_atomic(path, svg);
  if (!writes_outputs()) return "";
  const ProcessResult which = run_process({"sh", "-c", "command -v rsvg-convert"}, 10);
  if (which.exit_code != 0) return "";
  const std::filesystem::path png = std::filesystem::path(path).replace_extension(".png");
  const std::filesystem::path tmp = png.string() + ".tmp";
  const ProcessResult r = run_process({"rsvg-convert", "-o", tmp.string(), path}, 60);
  std::error_code ec;
  if (r.exit_code != 0) {
    std::filesystem::remove(tmp, ec);
    return "";
  }
  std::filesystem::rename(tmp, png, ec);
  return ec ? "" : png.string();
}

}  // namespace ff::cli
