#pragma once
// The plots' common part: gnuplot (Debian's gnuplot-nox) fed a script through a pipe,
// SVG or PNG by the output file's extension.
#include <filesystem>
#include <string>

namespace orslam {

// The `set terminal` argument for the output's extension (.svg or .png) at this size in
// pixels; InputError naming the file for any other extension.
std::string gnuplot_terminal(const std::filesystem::path& output, int width, int height);
// A path or text as a gnuplot string literal (single-quoted, quotes doubled).
std::string gnuplot_quoted(const std::filesystem::path& path);
// Runs the script; Error naming the output when gnuplot is missing or fails.
void run_gnuplot(const std::string& script, const std::filesystem::path& output);

}  // namespace orslam
