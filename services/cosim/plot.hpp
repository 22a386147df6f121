#pragma once
// `cosim plot`: the paper's Figures 2-8 drawn from recordings (run.db) with gnuplot.
// The data (table vehicle_state) and one gnuplot script per figure are written beside the
// images, so every figure can be redrawn or restyled by hand: `cd DIR && gnuplot X.gp`.
#include <stdexcept>
#include <string>
#include <vector>

namespace cosim {

/// A figure that could not be drawn for a reason other than its input: gnuplot missing or
/// failing, a file that cannot be written. what() is one line.
class PlotError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One image written by draw_figures.
struct Figure {
  std::string png_path;  ///< the image (out_dir / name)
  std::string title;     ///< what it shows and the paper figure it corresponds to
  int run_index = -1;    ///< index into db_paths of its run; -1 for a chart of every run
};

/// What draw_figures wrote.
struct PlotOutput {
  std::vector<Figure> figures;     ///< in the order drawn: per run motion, forces; then all
  std::vector<std::string> files;  ///< every file written: data, scripts, images
};

/// Draws into out_dir, for each recording, <scenario>_motion.png (distance, velocity and
/// acceleration against time: the paper's Fig. 2/4/6) and <scenario>_forces.png (tractive,
/// rolling, grade and inertia force against time: Fig. 3/5/7); for all recordings together
/// tractive_vs_velocity.png (Fig. 8) and, with several, motion_comparison.png; for each
/// component table of a recording (any table but the paper's four: a battery's, a
/// controller's, a second motor's) <scenario>_<topic>.png, its outputs against time, one
/// panel each with its unit (at most 8 a figure: the rest in <scenario>_<topic>_2.png ...). Writes
/// data/<scenario>.dat and <image>.gp beside them. A scenario name given twice gets "-2"...
/// Throws RecordingError for a recording that cannot be read, PlotError otherwise.
PlotOutput draw_figures(const std::vector<std::string>& db_paths, const std::string& out_dir);

/// Runs gnuplot on `script` (a file in `dir`) in `dir`. Throws PlotError when gnuplot is
/// missing or fails (naming the script and its log).
void run_gnuplot_script(const std::string& dir, const std::string& script);
/// A number as gnuplot and data files read it, whatever the locale.
std::string gnuplot_number(double value);

/// `cosim plot RUN.db... --out DIR`: draw_figures, printing every file written, one a line.
/// Returns 0; 2 when a recording cannot be read (one line on stderr naming the file); 1 for
/// any other failure, such as gnuplot missing (one line on stderr).
int plot_recordings(const std::vector<std::string>& db_paths, const std::string& out_dir);

}  // namespace cosim
