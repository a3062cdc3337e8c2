#pragma once
// Line plots written straight to SVG (no plotting dependency): a figure of stacked panels sharing x.
#include <string>
#include <vector>

namespace experiments {

/// A figure of panels stacked vertically; each panel has its own y axis and legend. Axis ranges come
/// from the data (with 5 % margin) unless `equalAspect` (top views: one metre is as long on both axes).
class SvgFigure {
 public:
  /// A line through the points (broken where a coordinate is not finite), or markers at them; an empty
  /// label keeps it out of the legend.
  struct Series {
    std::string label, color;
    std::vector<double> x, y;
    bool dashed = false;
    bool markers = false;  ///< circles at the points instead of a line
  };
  struct Panel {
    std::string title, xlabel, ylabel;
    std::vector<Series> series;
    bool equalAspect = false;
    double height = 0.0;  ///< px; 0: the figure's panel height
  };

  explicit SvgFigure(double width = 900, double panelHeight = 260) : width_(width), panelHeight_(panelHeight) {}
  /// A new panel below the others (the reference holds until the next addPanel: use panel(i) then).
  Panel& addPanel(std::string title, std::string xlabel, std::string ylabel);
  Panel& panel(std::size_t i) { return panels_.at(i); }
  /// Writes the figure; throws std::runtime_error naming the file if it cannot be written.
  void write(const std::string& path) const;

 private:
  double width_, panelHeight_;
  std::vector<Panel> panels_;
};

}  // namespace experiments
