#pragma once
// `cosim report`: one Markdown page for one or more runs (each a folder holding run.db and
// summary.json, as `cosim run` writes them): the results against the paper's, the paper's
// figures redrawn from the recordings, and how each run was made. No date, no wall time:
// the same runs give the same page.
#include <filesystem>
#include <string>
#include <vector>

namespace cosim {

/// Writes `text` to `path` (making its folder); a file that cannot be written is an error
/// naming it (std::runtime_error). For every file the cosim commands write.
void write_text(const std::filesystem::path& path, const std::string& text);

/// Where `cosim report` writes by default: report.md in the folder common to every run
/// folder (for one folder, that folder itself).
std::string default_report_path(const std::vector<std::string>& run_dirs);

/// `cosim report DIR... [--out FILE]`: writes the page to `out_file` (default_report_path
/// when empty) and its figures to figures/ beside it, printing every file written.
/// Returns 0; 2 when a run folder, its run.db or its summary.json is missing or cannot be
/// read (one line on stderr naming the file); 1 for any other failure (one line).
int write_report(const std::vector<std::string>& run_dirs, const std::string& out_file);

}  // namespace cosim
