#pragma once
// ATE plot through gnuplot (Debian's gnuplot-nox): a top view (x-y) of the aligned
// estimate over the ground truth with the residuals, and the error over time.
// SVG or PNG by the file extension.
#include <filesystem>

#include "eval/ate.h"

namespace orslam {

// Throws Error when gnuplot is missing or fails, InputError for an unknown extension.
void write_ate_plot(const std::filesystem::path& output, const AteResult& ate, const std::string& title);

}  // namespace orslam
