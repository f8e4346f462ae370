#include "report/plot.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace mfstudy::report {
namespace {

// gnuplot string literal in single quotes: a quote is doubled.
std::string Quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

// Plain text inside an enhanced-mode string: '_', '^', '{', '}', '@', '&', '~'
// are markup.
std::string Plain(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (std::string("_^{}@&~").find(c) != std::string::npos) out += '\\';
    out += c;
  }
  return out;
}

std::string ShellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

}  // namespace

void WriteLinePlot(const LinePlot& plot, const std::string& dir,
                   const std::string& stem) {
  namespace fs = std::filesystem;
  const fs::path base(dir);
  {
    std::ofstream dat(base / (stem + ".dat"));
    if (!dat)
      throw std::runtime_error((base / (stem + ".dat")).string() +
                               ": cannot write");
    for (const Series& s : plot.series) {
      dat << "# " << s.label << '\n';
      char buf[64];
      for (size_t i = 0; i < s.x.size(); ++i) {
        std::snprintf(buf, sizeof buf, "%.9g %.9g\n", s.x[i], s.y[i]);
        dat << buf;
      }
      dat << "\n\n";  // gnuplot's index separator
    }
  }
  {
    std::ofstream gp(base / (stem + ".gp"));
    gp << "set terminal pngcairo size " << plot.width_px << ","
       << plot.height_px << " enhanced font 'DejaVu Sans,12' linewidth 1.5\n"
       << "set output " << Quote(stem + ".png") << "\n"
       << "set title " << Quote(Plain(plot.title)) << "\n"
       << "set xlabel " << Quote(plot.x_label) << "\n"
       << "set ylabel " << Quote(plot.y_label) << "\n"
       << "set grid lc rgb '#dddddd'\nset key top right box opaque\n"
       << "set style line 1 lc rgb '#1f77b4' lw 2\n"
       << "set style line 2 lc rgb '#d62728' lw 2 dt 2\n"
       << "set style line 3 lc rgb '#2ca02c' lw 2 dt 4\n"
       << "set style line 4 lc rgb '#9467bd' lw 2 dt 5\n"
       << "set style line 5 lc rgb '#ff7f0e' lw 2\n"
       << "set style line 6 lc rgb '#8c564b' lw 2\n"
       << "set style line 7 lc rgb '#e377c2' lw 2\n"
       << "set style line 8 lc rgb '#17becf' lw 2\n"
       << (plot.log_y ? "set logscale y\nset format y '10^{%L}'\n" : "")
       << (plot.equal_axes ? "set size ratio -1\n" : "");
    if (plot.fixed_axes.size() == 4) {
      gp << "set lmargin at screen 0.1\nset rmargin at screen 0.9\n"
         << "set bmargin at screen 0.1\nset tmargin at screen 0.9\n"
         << "set xrange [" << plot.fixed_axes[0] << ":" << plot.fixed_axes[1]
         << "]\n"
         << "set yrange [" << plot.fixed_axes[2] << ":" << plot.fixed_axes[3]
         << "]\n";
    }
    gp << "plot";
    for (size_t i = 0; i < plot.series.size(); ++i) {
      const bool dots = i < plot.points.size() && plot.points[i];
      const bool limit =
          static_cast<int>(i) >=
          static_cast<int>(plot.series.size()) - plot.dashed_tail;
      std::string style = "lines ls " + std::to_string(i % 8 + 1);
      if (dots) style = "points pt 7 ps 0.4 lc rgb '#7f7f7f'";
      if (limit) style = "lines lc rgb '#000000' lw 1 dt 2";
      gp << (i ? ", \\\n    " : " ") << Quote(stem + ".dat") << " index " << i
         << " using 1:2 with " << style << " title "
         << Quote(Plain(plot.series[i].label));
    }
    gp << "\n";
    if (!gp)
      throw std::runtime_error((base / (stem + ".gp")).string() +
                               ": cannot write");
  }
  const std::string cmd = "cd " + ShellQuote(base.string()) + " && gnuplot " +
                          ShellQuote(stem + ".gp") + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) throw std::runtime_error("cannot start gnuplot");
  std::string messages;
  char buf[256];
  while (fgets(buf, sizeof buf, pipe)) messages += buf;
  const int rc = pclose(pipe);
  if (rc != 0 || !fs::exists(base / (stem + ".png"))) {
    throw std::runtime_error("gnuplot failed on " +
                             (base / (stem + ".gp")).string() +
                             " (is gnuplot-nox installed?): " + messages);
  }
}

}  // namespace mfstudy::report
