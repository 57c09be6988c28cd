#include "scoring/box_plot_svg.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "scoring/statistics.h"

namespace ihm::scoring {
namespace {

// Colour-blind safe (Okabe–Ito).
constexpr const char* kPalette[] = {"#0072B2", "#E69F00", "#009E73", "#D55E00",
                                    "#CC79A7", "#56B4E9", "#F0E442", "#000000"};

constexpr double kPanelHeight = 220, kLeft = 70, kRight = 20, kTop = 50, kGap = 70,
                 kGroupWidth = 110;

std::string Escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// Round tick step: 1, 2 or 5 × 10^k giving about five ticks.
double TickStep(double range) {
  if (range <= 0) return 1.0;
  const double raw = range / 5.0;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (raw <= m * magnitude) return m * magnitude;
  }
  return 10 * magnitude;
}

// "043_phillips_screwdriver" → {"phillips", "screwdriver"}: the name without its YCB number, in
// at most two lines that fit under one group of boxes.
std::vector<std::string> LabelLines(const std::string& object) {
  std::string name = object;
  const auto underscore = name.find('_');
  if (underscore != std::string::npos && underscore < 6) name = name.substr(underscore + 1);
  for (char& c : name) {
    if (c == '_') c = ' ';
  }
  const auto space = name.find(' ', name.size() / 3);
  if (name.size() <= 13 || space == std::string::npos) return {name};
  return {name.substr(0, space), name.substr(space + 1)};
}

std::string Num(double x) {
  std::ostringstream out;
  out.precision(4);
  out << x;
  return out.str();
}

}  // namespace

std::string BoxPlotSvg(const BoxPlotFigure& figure) {
  const double plot_width = std::max<double>(1, figure.objects.size()) * kGroupWidth;
  const double width = kLeft + plot_width + kRight;
  const double height = kTop + figure.panels.size() * (kPanelHeight + kGap) + 20;
  std::ostringstream svg;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
      << "\" font-family=\"Helvetica, Arial, sans-serif\" font-size=\"12\">\n";
  svg << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  svg << "<text x=\"" << kLeft << "\" y=\"20\" font-size=\"15\" font-weight=\"bold\">"
      << Escape(figure.title) << "</text>\n";
  // Legend.
  double lx = kLeft;
  for (std::size_t m = 0; m < figure.methods.size(); ++m) {
    svg << "<rect x=\"" << lx << "\" y=\"30\" width=\"12\" height=\"12\" fill=\"" << kPalette[m % 8]
        << "\" fill-opacity=\"0.6\" stroke=\"" << kPalette[m % 8] << "\"/>";
    svg << "<text x=\"" << lx + 16 << "\" y=\"40\">" << Escape(figure.methods[m]) << "</text>\n";
    lx += 30 + 7.0 * figure.methods[m].size();
  }

  const double slot = kGroupWidth * 0.8 / std::max<std::size_t>(1, figure.methods.size());
  for (std::size_t p = 0; p < figure.panels.size(); ++p) {
    const BoxPlotPanel& panel = figure.panels[p];
    const double top = kTop + 20 + p * (kPanelHeight + kGap);
    const double bottom = top + kPanelHeight;
    double lo = 0.0, hi = 0.0;
    bool any = false;
    for (const auto& per_object : panel.values) {
      for (const auto& values : per_object) {
        for (double v : values) {
          lo = any ? std::min(lo, v) : std::min(0.0, v);
          hi = any ? std::max(hi, v) : v;
          any = true;
        }
      }
    }
    if (!any || hi <= lo) hi = lo + 1.0;
    const double step = TickStep(hi - lo);
    hi = std::ceil(hi / step) * step;
    lo = std::floor(lo / step) * step;
    auto y_of = [&](double v) { return bottom - (v - lo) / (hi - lo) * kPanelHeight; };

    // Axes, grid and ticks.
    for (double t = lo; t <= hi + 1e-9 * step; t += step) {
      svg << "<line x1=\"" << kLeft << "\" x2=\"" << kLeft + plot_width << "\" y1=\"" << y_of(t)
          << "\" y2=\"" << y_of(t) << "\" stroke=\"#ddd\"/>";
      svg << "<text x=\"" << kLeft - 6 << "\" y=\"" << y_of(t) + 4 << "\" text-anchor=\"end\">"
          << Num(t) << "</text>\n";
    }
    svg << "<rect x=\"" << kLeft << "\" y=\"" << top << "\" width=\"" << plot_width
        << "\" height=\"" << kPanelHeight << "\" fill=\"none\" stroke=\"#333\"/>\n";
    svg << "<text transform=\"translate(" << 16 << "," << (top + bottom) / 2
        << ") rotate(-90)\" text-anchor=\"middle\">" << Escape(panel.y_label) << "</text>\n";

    for (std::size_t o = 0; o < figure.objects.size(); ++o) {
      const double group_left = kLeft + o * kGroupWidth + kGroupWidth * 0.1;
      const auto lines = LabelLines(figure.objects[o]);
      for (std::size_t l = 0; l < lines.size(); ++l) {
        svg << "<text x=\"" << kLeft + (o + 0.5) * kGroupWidth << "\" y=\"" << bottom + 16 + 14 * l
            << "\" text-anchor=\"middle\">" << Escape(lines[l]) << "</text>\n";
      }
      for (std::size_t m = 0; m < figure.methods.size(); ++m) {
        if (o >= panel.values.size() || m >= panel.values[o].size() || panel.values[o][m].empty())
          continue;
        const BoxStats box = ComputeBox(panel.values[o][m]);
        const char* colour = kPalette[m % 8];
        const double x0 = group_left + m * slot + slot * 0.15,
                     x1 = group_left + (m + 1) * slot - slot * 0.15;
        const double xc = (x0 + x1) / 2;
        svg << "<g stroke=\"" << colour << "\" stroke-width=\"1.3\">";
        svg << "<line x1=\"" << xc << "\" x2=\"" << xc << "\" y1=\"" << y_of(box.whisker_low)
            << "\" y2=\"" << y_of(box.q1) << "\"/>";
        svg << "<line x1=\"" << xc << "\" x2=\"" << xc << "\" y1=\"" << y_of(box.q3) << "\" y2=\""
            << y_of(box.whisker_high) << "\"/>";
        for (double w : {box.whisker_low, box.whisker_high}) {
          svg << "<line x1=\"" << x0 + (x1 - x0) * 0.25 << "\" x2=\"" << x1 - (x1 - x0) * 0.25
              << "\" y1=\"" << y_of(w) << "\" y2=\"" << y_of(w) << "\"/>";
        }
        svg << "<rect x=\"" << x0 << "\" y=\"" << y_of(box.q3) << "\" width=\"" << x1 - x0
            << "\" height=\"" << std::max(0.5, y_of(box.q1) - y_of(box.q3)) << "\" fill=\""
            << colour << "\" fill-opacity=\"0.35\"/>";
        svg << "<line x1=\"" << x0 << "\" x2=\"" << x1 << "\" y1=\"" << y_of(box.median)
            << "\" y2=\"" << y_of(box.median) << "\" stroke-width=\"2.2\"/>";
        for (double v : box.outliers) {
          svg << "<circle cx=\"" << xc << "\" cy=\"" << y_of(v) << "\" r=\"2.5\" fill=\"none\"/>";
        }
        svg << "<title>" << Escape(figure.methods[m]) << ", " << Escape(figure.objects[o])
            << ": n=" << box.count << ", median " << Num(box.median) << ", Q1 " << Num(box.q1)
            << ", Q3 " << Num(box.q3) << "</title></g>\n";
      }
    }
  }
  svg << "</svg>\n";
  return svg.str();
}

}  // namespace ihm::scoring
