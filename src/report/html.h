#pragma once
// The few pieces of HTML the run report (run_report.h) is made of.
#include <string>
#include <string_view>
#include <vector>

namespace orslam::report {

// Text with &, <, > and " escaped for an HTML element or attribute.
std::string escape_html(std::string_view text);

// A table: the header row and the rows, each cell plain text (escaped when rendered).
struct HtmlTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::string render() const;
};

}  // namespace orslam::report
