#include "report/plot.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace mfstudy::report {
std::string PlainText(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (std::string("_^{}@&~").find(c) != std::string::npos) out += '\\';
    out += c;
  }
  return out;
}

namespace {

// gnuplot string literal in single quotes: a quote is doubled.
std::string Quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

// A file of the plot's folder as gnuplot must see it: "./" first, so that a
// name can never read as gnuplot's "<command" or "|command" pipes.
std::string Local(const std::string& file) { return Quote("./" + file); }

// Whether a PNG file ends with its IEND chunk: gnuplot exits 0 on a PNG that
// a full disk cut short.
bool IsCompletePng(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in || in.tellg() < 12) return false;
  in.seekg(-8, std::ios::end);
  char tag[4];
  in.read(tag, 4);
  return in && std::string(tag, 4) == "IEND";
}

// Runs `gnuplot SCRIPT...` in `dir` with no shell in between; returns its
// exit status and what it printed.
int RunGnuplot(const std::string& dir, const std::vector<std::string>& scripts,
               std::string* messages) {
  int out[2];
  if (pipe(out) != 0) throw std::runtime_error("cannot create a pipe");
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addchdir_np(&actions, dir.c_str());
  posix_spawn_file_actions_adddup2(&actions, out[1], 1);
  posix_spawn_file_actions_adddup2(&actions, out[1], 2);
  posix_spawn_file_actions_addclose(&actions, out[0]);
  std::vector<std::string> args;
  for (const std::string& script : scripts) args.push_back("./" + script);
  std::vector<char*> argv = {const_cast<char*>("gnuplot")};
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int spawned =
      posix_spawnp(&pid, "gnuplot", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(out[1]);
  if (spawned != 0) {
    close(out[0]);
    *messages = "cannot start gnuplot";
    return -1;
  }
  char buf[256];
  ssize_t n;
  while ((n = read(out[0], buf, sizeof buf)) > 0) messages->append(buf, n);
  close(out[0]);
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

void WritePlotFiles(const LinePlot& plot, const std::string& dir,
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
    dat.close();
    if (!dat)
      throw std::runtime_error((base / (stem + ".dat")).string() +
                               ": write failed (disk full?)");
  }
  {
    std::ofstream gp(base / (stem + ".gp"));
    // `reset`: scripts run one after another in one gnuplot (DrawPlots) do
    // not inherit each other's settings.
    gp << "reset\nset terminal pngcairo size " << plot.width_px << ","
       << plot.height_px << " enhanced font 'DejaVu Sans,15' linewidth 1.5\n"
       << "set output " << Local(stem + ".png") << "\n"
       << "set title " << Quote(PlainText(plot.title)) << "\n"
       << "set xlabel " << Quote(plot.x_label) << "\n"
       << "set ylabel " << Quote(plot.y_label) << "\n"
       << "set grid lc rgb '#dddddd'\n"
       // The key beside the data, never over it.
       << "set key outside right top box\n"
       << "set style line 1 lc rgb '#1f77b4' lw 2\n"
       << "set style line 2 lc rgb '#d62728' lw 2 dt 2\n"
       << "set style line 3 lc rgb '#2ca02c' lw 2 dt 4\n"
       << "set style line 4 lc rgb '#9467bd' lw 2 dt 5\n"
       << "set style line 5 lc rgb '#ff7f0e' lw 2\n"
       << "set style line 6 lc rgb '#8c564b' lw 2\n"
       << "set style line 7 lc rgb '#e377c2' lw 2\n"
       << "set style line 8 lc rgb '#17becf' lw 2\n"
       << (plot.log_x ? "set logscale x\nset format x '10^{%L}'\n" : "")
       << (plot.log_y ? "set logscale y\nset format y '10^{%L}'\n" : "")
       << (plot.equal_axes ? "set size ratio -1\n" : "");
    if (plot.axes_range.size() == 4) {
      gp << "set xrange [" << plot.axes_range[0] << ":" << plot.axes_range[1]
         << "]\nset yrange [" << plot.axes_range[2] << ":" << plot.axes_range[3]
         << "]\n";
    } else if (!plot.point_colors.empty()) {
      // A scatter: axes out to the next tick, no dot on the border.
      gp << "set autoscale\n";
    } else if (plot.fixed_axes.size() != 4) {
      // The data's own range with a margin above and below, so that a curve
      // or a limit line at the extreme is not drawn on the border.
      gp << "set autoscale xfix\nset autoscale yfix\n"
         << (plot.log_y || plot.log_x ? ""
             : plot.equal_axes ? "set offsets graph 0.05, graph 0.05, graph "
                                 "0.08, graph 0.08\n"
                               : "set offsets 0, 0, graph 0.08, graph 0.08\n");
    }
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
      if (plot.paired_styles > 0) {
        const int k = static_cast<int>(i);
        const int pair = k % plot.paired_styles;
        style = "lines ls " + std::to_string(pair % 8 + 1) +
                (k >= plot.paired_styles ? " dt 2" : " dt 1");
      }
      if (dots)
        style = i < plot.point_colors.size()
                    ? "points pt 7 ps 0.6 lc rgb " + Quote(plot.point_colors[i])
                    : "points pt 7 ps 0.4 lc rgb '#7f7f7f'";
      if (limit) style = "lines lc rgb '#000000' lw 1 dt 2";
      gp << (i ? ", \\\n    " : " ") << Local(stem + ".dat") << " index " << i
         << " using 1:2 with " << style << " title "
         << Quote(PlainText(plot.series[i].label));
    }
    gp << "\n";
    gp.close();
    if (!gp)
      throw std::runtime_error((base / (stem + ".gp")).string() +
                               ": cannot write");
  }
}

void DrawPlots(const std::string& dir, const std::vector<std::string>& stems) {
  namespace fs = std::filesystem;
  if (stems.empty()) return;
  std::vector<std::string> scripts;
  for (const std::string& stem : stems) scripts.push_back(stem + ".gp");
  std::string messages;
  const int rc = RunGnuplot(dir, scripts, &messages);
  for (const std::string& stem : stems) {
    if (rc != 0 || !IsCompletePng(fs::path(dir) / (stem + ".png"))) {
      throw std::runtime_error(
          "gnuplot failed on " + (fs::path(dir) / (stem + ".gp")).string() +
          (stems.size() > 1 ? " or a script after it" : "") +
          " (is gnuplot-nox installed? is the disk full?): " + messages);
    }
  }
}

void WriteLinePlot(const LinePlot& plot, const std::string& dir,
                   const std::string& stem) {
  WritePlotFiles(plot, dir, stem);
  DrawPlots(dir, {stem});
}

}  // namespace mfstudy::report
