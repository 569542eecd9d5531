#include "eval/ate_plot.h"

#include <cstdio>
#include <cstdlib>
#include <fstream>

#include <fmt/format.h>

#include "core/error.h"

namespace orslam {
namespace {

std::string gnuplot_terminal(const std::filesystem::path& output) {
  const std::string ext = output.extension().string();
  if (ext == ".svg") return "svg size 1200,520 dynamic font 'Sans,11'";
  if (ext == ".png") return "pngcairo size 1200,520 font 'Sans,10'";
  throw InputError(output, "plot file must end in .svg or .png");
}

// Quotes a path for a gnuplot string literal.
std::string quoted(const std::filesystem::path& p) {
  std::string s = "'";
  for (char c : p.string()) {
    if (c == '\'') s += "''";
    else s += c;
  }
  return s + "'";
}

}  // namespace

void write_ate_plot(const std::filesystem::path& output, const AteResult& ate, const std::string& title) {
  const std::string terminal = gnuplot_terminal(output);
  if (output.has_parent_path()) std::filesystem::create_directories(output.parent_path());
  const std::filesystem::path data = output.string() + ".dat";
  {
    std::ofstream out(data);
    if (!out) throw InputError(data, "cannot be written");
    const double t0 = ate.pairs.front().gt_timestamp;
    for (std::size_t i = 0; i < ate.pairs.size(); ++i) {
      const Eigen::Vector3d g = ate.pairs[i].gt.translation();
      const Eigen::Vector3d& e = ate.aligned_positions[i];
      out << fmt::format("{} {} {} {} {} {}\n", ate.pairs[i].gt_timestamp - t0, g.x(), g.y(), e.x(), e.y(),
                         ate.residuals[i] * 1000.0);
    }
  }
  const std::string script = fmt::format(
      "set terminal {}\nset output {}\nset multiplot layout 1,2 title \"{} (ATE RMSE {:.2f} mm, {} poses)\"\n"
      "set title 'top view'\nset xlabel 'x [m]'\nset ylabel 'y [m]'\nset size ratio -1\nset grid\n"
      "set key bottom right\n"
      "plot {} using 2:3 with lines lw 2 lc rgb '#222222' title 'ground truth', "
      "'' using 4:5 with lines lw 1.5 lc rgb '#d62728' title 'estimate (aligned)'\n"
      "set size noratio\nset title 'translational error'\nset xlabel 'time [s]'\nset ylabel 'error [mm]'\n"
      "set key top left\n"
      "plot {} using 1:6 with lines lw 1.5 lc rgb '#1f77b4' title 'ATE'\nunset multiplot\n",
      terminal, quoted(output), title, ate.error.rmse * 1000.0, ate.error.count, quoted(data), quoted(data));
  std::FILE* pipe = popen("gnuplot 2>&1", "w");
  if (pipe == nullptr) throw Error("cannot start gnuplot (install the Debian package gnuplot-nox)");
  std::fputs(script.c_str(), pipe);
  const int status = pclose(pipe);
  std::filesystem::remove(data);
  if (status != 0) {
    throw Error(fmt::format("gnuplot failed (exit status {}) writing {}; is gnuplot-nox installed?", status,
                            output.string()));
  }
}

}  // namespace orslam
