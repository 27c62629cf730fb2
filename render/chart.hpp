// Design note: strip charts, one column of a run's observables.csv or structure.csv against
// simulated time, for films (sim::ChartSpec).
//
// The axes are fixed for the whole film (time from 0 to the run's duration, the value over the
// chart's range), so nothing moves but the curve and the cursor.  A frame at time t draws the
// rows with t_s <= t: the past as a line, the future not at all, a cursor (a vertical line and a
// dot on the newest value) at t.  The value is shown in the unit of its name's suffix: _T in G,
// _m in mm, _J in J, _s in s; names without one are ratios or counts.  The chart is drawn on the
// CPU: its axes, ticks and titles once (ChartLayout says where every piece goes, so tests check
// that each lies whole inside the chart and off the plot), the curve segment by segment as rows
// arrive.  A chart in a film made after the run from its files (observables.csv, structure.csv)
// reads the same numbers the running film was given, so both draw the same pixels.
#pragma once

#include "render/image.hpp"
#include "render/layout.hpp"

#include <glm/glm.hpp>

#include <map>
#include <string>
#include <vector>

namespace magbeads::render {

/// One column's values against time: t[k] [s], v[k] (SI of the column).
struct Series {
  std::vector<double> t;
  std::vector<double> v;
};

/// The columns of CSV rows seen so far, by name (only those asked for).
class SeriesTable {
 public:
  /// Keeps the columns named in wanted (others are skipped).
  explicit SeriesTable(std::vector<std::string> wanted = {});
  /// Adds one CSV row (text of numbers separated by commas) of a file with that header (the
  /// names separated by commas; its column t_s is the time).  A header without t_s adds nothing.
  /// A column that two files have (B_T is in observables.csv and structure.csv) is taken from
  /// the first header that gave it, so that its series stays in time order.
  void add_row(const std::string& header, const std::string& row);
  /// Reads every row of a CSV file (header line first).  Throws std::runtime_error when the
  /// file cannot be read.
  void add_file(const std::string& path);
  /// The series of a column (empty when none was seen).
  const Series& series(const std::string& column) const;

 private:
  std::vector<std::string> wanted_;
  std::map<std::string, Series> series_;
  std::map<std::string, std::string> owner_;  // column -> the header it is taken from
  std::string header_;                        // the last header parsed
  std::vector<int> slots_;                    // for each of its columns: index into wanted_, or -1
  int time_slot_ = -1;                        // its t_s column
};

/// What a chart shows.
struct ChartStyle {
  std::string column;                       ///< the column plotted (its suffix gives the unit)
  double t0 = 0.0, t1 = 1.0;                ///< time axis [s]
  double lo = 0.0, hi = 1.0;                ///< value axis (SI of the column)
  glm::vec4 curve{0.12f, 0.37f, 0.75f, 1};  ///< curve colour
  glm::vec4 cursor{0.85f, 0.1f, 0.1f, 1};   ///< cursor colour
  glm::vec4 ink{0.0f, 0.0f, 0.0f, 1};       ///< axes and text
  glm::vec4 background{1.0f, 1.0f, 1.0f, 1};
  int font_px = 13;  ///< tick labels and titles [px]
};

/// The display unit of a column: its title ("B [G]") and the factor from SI to it (1e4 for T -> G).
struct ChartUnit {
  std::string title;
  double scale = 1.0;
};
/// The unit of a column from its name's suffix (see the design note).
ChartUnit chart_unit(const std::string& column);

/// Tick values within [lo, hi]: multiples of 1, 2 or 5 times a power of ten, about `count` of them.
std::vector<double> nice_ticks(double lo, double hi, int count);

/// Where a chart's pieces go in a width x height image.
struct ChartLayout {
  int width = 0, height = 0;
  Rect plot;                          ///< the data area; the axes are its left and bottom edges
  std::vector<TextPlacement> texts;   ///< tick labels and both titles (the value's turned upright)
  std::vector<int> x_ticks, y_ticks;  ///< tick positions [px]: columns on the time axis, rows on the value axis
};
/// Lays a chart out (see the design note): the font shrinks (to 6 px) until the titles fit.
ChartLayout layout_chart(const ChartStyle& style, int width, int height);

/// A strip chart, drawn frame after frame of one film.
class StripChart {
 public:
  StripChart(ChartStyle style, int width, int height);
  /// Draws the chart at time t into out (width x height): the rows of s with t_s <= t + 1e-9 s,
  /// the cursor at t.  Times must not go back from one call to the next.
  void draw(const Series& s, double t, Image& out);
  const ChartLayout& layout() const { return layout_; }

 private:
  double px_x(double t) const;
  double px_y(double v) const;
  ChartStyle style_;
  ChartLayout layout_;
  ChartUnit unit_;
  Image curve_;            // axes, ticks, titles and the curve so far
  std::size_t drawn_ = 0;  // rows of the series drawn into curve_
};

/// Draws an anti-aliased line (x0, y0) - (x1, y1) of `width` pixels, alpha-blended.
void draw_line(Image& img, double x0, double y0, double x1, double y1, double width, const glm::vec4& color);

}  // namespace magbeads::render
