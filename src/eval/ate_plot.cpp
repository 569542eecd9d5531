#include "eval/ate_plot.h"

#include <fstream>

#include <fmt/format.h>

#include "core/error.h"
#include "eval/gnuplot.h"

namespace orslam {

void write_ate_plot(const std::filesystem::path& output, const AteResult& ate, const std::string& title) {
  const std::string terminal = gnuplot_terminal(output, 1200, 520);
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
      terminal, gnuplot_quoted(output), title, ate.error.rmse * 1000.0, ate.error.count, gnuplot_quoted(data),
      gnuplot_quoted(data));
  try {
    run_gnuplot(script, output);
  } catch (const Error&) {
    std::filesystem::remove(data);
    throw;
  }
  std::filesystem::remove(data);
}

}  // namespace orslam
