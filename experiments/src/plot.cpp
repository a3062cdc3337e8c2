#include "experiments/plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace experiments {

SvgFigure::Panel& SvgFigure::addPanel(std::string title, std::string xlabel, std::string ylabel) {
  panels_.push_back(Panel{std::move(title), std::move(xlabel), std::move(ylabel), {}, false, 0.0});
  return panels_.back();
}

namespace {

struct Range {
  double lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  }
  void pad() {
    if (!std::isfinite(lo)) lo = 0.0, hi = 1.0;
    if (hi - lo < 1e-9) lo -= 0.5, hi += 0.5;
    const double m = 0.05 * (hi - lo);
    lo -= m, hi += m;
  }
};

// "Nice" tick spacing: 1, 2 or 5 × 10^k, about n ticks.
double tickStep(const Range& r, int n) {
  const double raw = (r.hi - r.lo) / n, p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double f : {1.0, 2.0, 5.0, 10.0}) {
    if (f * p >= raw) return f * p;
  }
  return 10.0 * p;
}

std::string number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", std::abs(v) < 1e-12 ? 0.0 : v);
  return b;
}

std::string escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '&') o += "&amp;";
    else o += c;
  }
  return o;
}

}  // namespace

void SvgFigure::write(const std::string& path) const {
  const double left = 70, right = 20, top = 30, bottom = 45;
  auto heightOf = [&](const Panel& p) { return p.height > 0.0 ? p.height : panelHeight_; };
  double height = 0.0;
  for (const Panel& p : panels_) height += heightOf(p);
  std::ostringstream svg;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width_ << "\" height=\"" << height
      << "\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  double y0 = 0.0;  // the panel's top
  for (std::size_t k = 0; k < panels_.size(); y0 += heightOf(panels_[k]), ++k) {
    const Panel& p = panels_[k];
    const double panelHeight = heightOf(p);
    double pw = width_ - left - right, ph = panelHeight - top - bottom;
    Range rx, ry;
    for (const Series& s : p.series) {
      for (double v : s.x) rx.add(v);
      for (double v : s.y) ry.add(v);
    }
    rx.pad();
    ry.pad();
    if (p.equalAspect) {  // widen the shorter axis so one unit has the same length on both
      const double scale = std::max((rx.hi - rx.lo) / pw, (ry.hi - ry.lo) / ph);
      const double cx = 0.5 * (rx.lo + rx.hi), cy = 0.5 * (ry.lo + ry.hi);
      rx = {cx - 0.5 * scale * pw, cx + 0.5 * scale * pw};
      ry = {cy - 0.5 * scale * ph, cy + 0.5 * scale * ph};
    }
    auto X = [&](double v) { return left + (v - rx.lo) / (rx.hi - rx.lo) * pw; };
    auto Y = [&](double v) { return y0 + top + (ry.hi - v) / (ry.hi - ry.lo) * ph; };
    svg << "<text x=\"" << left << "\" y=\"" << y0 + 18 << "\" font-size=\"14\">" << escape(p.title) << "</text>\n";
    svg << "<rect x=\"" << left << "\" y=\"" << y0 + top << "\" width=\"" << pw << "\" height=\"" << ph
        << "\" fill=\"none\" stroke=\"black\"/>\n";
    for (int axis = 0; axis < 2; ++axis) {
      const Range& r = axis == 0 ? rx : ry;
      const double step = tickStep(r, axis == 0 ? 10 : 5);
      for (double v = std::ceil(r.lo / step) * step; v <= r.hi; v += step) {
        if (axis == 0) {
          svg << "<line x1=\"" << X(v) << "\" y1=\"" << y0 + top << "\" x2=\"" << X(v) << "\" y2=\"" << y0 + top + ph
              << "\" stroke=\"#ddd\"/><text x=\"" << X(v) << "\" y=\"" << y0 + top + ph + 15
              << "\" text-anchor=\"middle\">" << number(v) << "</text>\n";
        } else {
          svg << "<line x1=\"" << left << "\" y1=\"" << Y(v) << "\" x2=\"" << left + pw << "\" y2=\"" << Y(v)
              << "\" stroke=\"#ddd\"/><text x=\"" << left - 5 << "\" y=\"" << Y(v) + 4 << "\" text-anchor=\"end\">"
              << number(v) << "</text>\n";
        }
      }
    }
    svg << "<text x=\"" << left + pw / 2 << "\" y=\"" << y0 + panelHeight - 8 << "\" text-anchor=\"middle\">"
        << escape(p.xlabel) << "</text>\n<text transform=\"translate(16," << y0 + top + ph / 2
        << ") rotate(-90)\" text-anchor=\"middle\">" << escape(p.ylabel) << "</text>\n";
    double legendY = y0 + top + 14;
    for (const Series& s : p.series) {
      const std::size_t n = std::min(s.x.size(), s.y.size());
      if (s.markers) {
        for (std::size_t i = 0; i < n; ++i) {
          if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
          svg << "<circle cx=\"" << X(s.x[i]) << "\" cy=\"" << Y(s.y[i]) << "\" r=\"3\" fill=\"none\" stroke=\"" << s.color
              << "\" stroke-width=\"1.5\"/>\n";
        }
        if (!s.label.empty()) {
          svg << "<circle cx=\"" << left + pw - 177 << "\" cy=\"" << legendY - 4 << "\" r=\"3\" fill=\"none\" stroke=\""
              << s.color << "\" stroke-width=\"1.5\"/>";
        }
      } else {
        const std::string open = "<polyline fill=\"none\" stroke=\"" + s.color + "\" stroke-width=\"1.5\"" +
                                 (s.dashed ? " stroke-dasharray=\"6,4\"" : "") + " points=\"";
        const std::size_t stride = std::max<std::size_t>(1, n / 4000);  // at most ~4000 points per line
        svg << open;
        for (std::size_t i = 0; i < n; i += stride) {
          if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) {
            svg << X(s.x[i]) << ',' << Y(s.y[i]) << ' ';
          } else {
            svg << "\"/>\n" << open;  // a break in the line
          }
        }
        svg << "\"/>\n";
        if (!s.label.empty()) {
          svg << "<line x1=\"" << left + pw - 190 << "\" y1=\"" << legendY - 4 << "\" x2=\"" << left + pw - 165
              << "\" y2=\"" << legendY - 4 << "\" stroke=\"" << s.color << "\" stroke-width=\"2\""
              << (s.dashed ? " stroke-dasharray=\"6,4\"" : "") << "/>";
        }
      }
      if (s.label.empty()) continue;  // (an unlabelled series, e.g. a confidence bound: not in the legend)
      svg << "<text x=\"" << left + pw - 160 << "\" y=\"" << legendY << "\">" << escape(s.label) << "</text>\n";
      legendY += 16;
    }
  }
  svg << "</svg>\n";
  std::ofstream f(path);
  f << svg.str();
  if (!f) throw std::runtime_error("cannot write the figure '" + path + "'");
}

}  // namespace experiments
