#pragma once

#include <string>
#include <vector>

namespace mfstudy::report {

struct Series {
  std::string label;
  std::vector<double> x, y;
};

/// A 2-D line chart drawn by gnuplot (pngcairo). The data (.dat) and the
/// script (.gp) are kept beside the PNG so a user can restyle and rerun it
/// (`gnuplot NAME.gp` in that folder).
struct LinePlot {
  std::string title;  ///< plain text
  /// gnuplot enhanced text with units, e.g. "t [s]".
  std::string x_label, y_label;
  std::vector<Series> series;
  /// Per series: dots instead of a line (default: lines).
  std::vector<bool> points;
  /// The last N series drawn as thin black dashes (limit lines).
  int dashed_tail{0};
  /// N > 0: series i and i + N share a colour, the second group dashed (two
  /// runs' joints in one figure).
  int paired_styles{0};
  /// Per series drawn as dots: its colour ("#rrggbb"; default grey).
  std::vector<std::string> point_colors;
  bool log_x{false};
  bool log_y{false};
  bool equal_axes{false};  ///< 1 m is as long on both axes (paths)
  /// Fixed axes [x0, x1] × [y0, y1] and a plot area from 10 % to 90 % of the
  /// image on both axes (so a value's pixel is known, e.g. to probe it); empty:
  /// automatic.
  std::vector<double> fixed_axes;
  /// The axes' ranges [x0, x1] × [y0, y1] alone (the plot area as gnuplot
  /// lays it out); empty: the data's range with a margin.
  std::vector<double> axes_range;
  int width_px{900}, height_px{560};
};

/// Plain text for an enhanced-text label (x_label, y_label): gnuplot's
/// markup characters '_', '^', '{', '}', '@', '&', '~' escaped.
std::string PlainText(const std::string& text);

/// Writes DIR/STEM.dat and DIR/STEM.gp, a script that draws DIR/STEM.png on
/// its own (`gnuplot STEM.gp` in DIR), without running gnuplot.
/// @throws std::runtime_error if a file cannot be written.
void WritePlotFiles(const LinePlot& plot, const std::string& dir,
                    const std::string& stem);

/// Runs the scripts DIR/STEM.gp of `stems` in one gnuplot process (starting
/// gnuplot costs more than drawing a figure) and checks that every PNG is
/// complete.
/// @throws std::runtime_error if gnuplot is missing or fails.
void DrawPlots(const std::string& dir, const std::vector<std::string>& stems);

/// WritePlotFiles, then DrawPlots of that one figure.
void WriteLinePlot(const LinePlot& plot, const std::string& dir,
                   const std::string& stem);

}  // namespace mfstudy::report
