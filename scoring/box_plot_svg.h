#pragma once
// Box plots as SVG in the style of the paper's Fig. 7: stacked panels (one per metric), objects
// along x, one coloured box per method within each object, a legend of methods.
#include <string>
#include <vector>

namespace ihm::scoring {

struct BoxPlotPanel {
  std::string y_label;  // e.g. "Position error (cm)"
  // values[object][method] = the trials' values (may be empty)
  std::vector<std::vector<std::vector<double>>> values;
};

struct BoxPlotFigure {
  std::string title;
  std::vector<std::string> objects;
  std::vector<std::string> methods;
  std::vector<BoxPlotPanel> panels;
};

// A standalone SVG document.
std::string BoxPlotSvg(const BoxPlotFigure& figure);

}  // namespace ihm::scoring
