#include "eval/gnuplot.h"

#include <cstdio>

#include <fmt/format.h>

#include "core/error.h"

namespace orslam {

std::string gnuplot_terminal(const std::filesystem::path& output, int width, int height) {
  const std::string ext = output.extension().string();
  if (ext == ".svg") return fmt::format("svg size {},{} dynamic font 'Sans,11'", width, height);
  if (ext == ".png") return fmt::format("pngcairo size {},{} font 'Sans,10'", width, height);
  throw InputError(output, "plot file must end in .svg or .png");
}

std::string gnuplot_quoted(const std::filesystem::path& path) {
  std::string s = "'";
  for (char c : path.string()) {
    if (c == '\'') s += "''";
    else s += c;
  }
  return s + "'";
}

void run_gnuplot(const std::string& script, const std::filesystem::path& output) {
  std::FILE* pipe = popen("gnuplot 2>&1", "w");
  if (pipe == nullptr) throw Error("cannot start gnuplot (install the Debian package gnuplot-nox)");
  std::fputs(script.c_str(), pipe);
  const int status = pclose(pipe);
  if (status != 0) {
    throw Error(fmt::format("gnuplot failed (exit status {}) writing {}; is gnuplot-nox installed?", status,
                            output.string()));
  }
}

}  // namespace orslam
