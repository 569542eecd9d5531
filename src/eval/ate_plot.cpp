#include "eval/ate_plot.h"

#include <fmt/format.h>

#include "core/error.h"
#include "eval/gnuplot.h"

namespace orslam {

void write_ate_plot(const std::filesystem::path& output, const AteResult& ate, const std::string& title) {
  const std::string terminal = gnuplot_terminal(output, 1200, 520);
  std::error_code ec;
  if (output.has_parent_path()) std::filesystem::create_directories(output.parent_path(), ec);
  if (ec) throw InputError(output, "cannot create its folder: " + ec.message());
  // The data inline (a datablock), as the other plots have it: no file beside the plot.
  std::string data = "$ate << EOD\n";
  const double t0 = ate.pairs.front().gt_timestamp;
  for (std::size_t i = 0; i < ate.pairs.size(); ++i) {
    const Eigen::Vector3d g = ate.pairs[i].gt.translation();
    const Eigen::Vector3d& e = ate.aligned_positions[i];
    data += fmt::format("{} {} {} {} {} {}\n", ate.pairs[i].gt_timestamp - t0, g.x(), g.y(), e.x(), e.y(),
                        ate.residuals[i] * 1000.0);
  }
  data += "EOD\n";
  const std::string script = fmt::format(
      "set terminal {}\nset output {}\n{}set multiplot layout 1,2 title {}\n"
      "set title 'top view'\nset xlabel 'x [m]'\nset ylabel 'y [m]'\nset size ratio -1\nset grid\n"
      "set key bottom right\n"
      "plot $ate using 2:3 with lines lw 2 lc rgb '#222222' title 'ground truth', "
      "'' using 4:5 with lines lw 1.5 lc rgb '#d62728' title 'estimate (aligned)'\n"
      "set size noratio\nset title 'translational error'\nset xlabel 'time [s]'\nset ylabel 'error [mm]'\n"
      "set key top left\n"
      "plot $ate using 1:6 with lines lw 1.5 lc rgb '#1f77b4' title 'ATE'\nunset multiplot\n",
      terminal, gnuplot_quoted(output), data,
      gnuplot_quoted(fmt::format("{} (ATE RMSE {:.2f} mm, {} poses)", title, ate.error.rmse * 1000.0, ate.error.count)));
  run_gnuplot(script, output);
}

}  // namespace orslam
