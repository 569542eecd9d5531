#include "report/report_figures.h"

#include <cstdlib>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "eval/ate_plot.h"
#include "eval/dice_overlay.h"
#include "eval/gnuplot.h"

namespace orslam::report {

std::string completeness_figure(const CompletenessCurve& curve, const std::filesystem::path& dir) {
  const std::string name = "completeness.svg";
  write_completeness_plot(dir / name, curve, "reconstruction completeness");
  return name;
}

std::string ate_figure(const std::string& camera, const AteResult& ate, const std::filesystem::path& dir) {
  const std::string name = camera + "_ate.svg";
  write_ate_plot(dir / name, ate, camera);
  return name;
}

std::string dice_figure(const std::string& camera, const std::vector<MaskDice>& masks, const std::filesystem::path& dir) {
  const std::string name = camera + "_dice.svg";
  // One datablock per mask kind: time (the frame's timestamp, from its file name) and DICE.
  std::string data, plot = "plot ";
  double t0 = 0.0;
  bool first = true;
  for (std::size_t k = 0; k < masks.size(); ++k) {
    data += fmt::format("$dice{} << EOD\n", k);
    for (const FrameDice& f : masks[k].dice.per_frame) {
      if (!f.dice) continue;
      const double t = std::strtod(f.frame.c_str(), nullptr);
      if (first) t0 = t, first = false;
      data += fmt::format("{} {}\n", t - t0, *f.dice);
    }
    data += "EOD\n";
    plot += fmt::format("{}$dice{} using 1:2 with linespoints pt 7 ps 0.5 title {}", k == 0 ? "" : ", ", k,
                        gnuplot_quoted(fmt::format("{} (mean {:.3f})", masks[k].kind, masks[k].dice.mean)));
  }
  if (first) throw DegenerateInputError(fmt::format("{}: no evaluated frame has a DICE", camera));
  const std::filesystem::path output = dir / name;
  const std::string script = fmt::format(
      "set terminal {}\nset output {}\n{}set title {}\nset xlabel 'time [s]'\nset ylabel 'table DICE'\n"
      "set yrange [*:1]\nset grid\nset key bottom right\n{}\n",
      gnuplot_terminal(output, 900, 420), gnuplot_quoted(output), data,
      gnuplot_quoted(fmt::format("{}: table DICE of the evaluated frames", camera)), plot);
  run_gnuplot(script, output);
  return name;
}

std::string overlay_figure(const std::string& camera, const std::string& tag, const std::string& frame,
                           const std::vector<std::filesystem::path>& mask_dirs, const std::filesystem::path& gt_dir,
                           const std::filesystem::path& image_dir, int class_id, const std::filesystem::path& dir) {
  const std::string name = fmt::format("{}_{}.jpg", camera, tag);
  const cv::Mat full = frame_overlay(mask_dirs, gt_dir / frame, image_dir, class_id);
  cv::Mat half;
  cv::resize(full, half, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
  if (!cv::imwrite((dir / name).string(), half, {cv::IMWRITE_JPEG_QUALITY, 85}))
    throw InputError(dir / name, "cannot be written");
  return name;
}

}  // namespace orslam::report
