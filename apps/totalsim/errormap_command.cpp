// `totalsim errormap`: the paper's Fig. 5 (Monte Carlo error maps of ToTal over a grid), for any
// beacon layout, noise level and encoder resolution. CSV grids, PNG heat maps drawn by gnuplot
// from generated scripts, and a report. The contract (files, columns, exit codes) is in kFooter.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "core/process.hpp"
#include "apps/totalsim/command.hpp"
#include "apps/totalsim/progress.hpp"
#include "scenarios/run_output.hpp"
#include "localization/error_map.hpp"
#include "core/geometry.hpp"
#include "localization/total.hpp"
#include "core/validation.hpp"

extern char** environ;

namespace totalsim::app {
namespace {

namespace fs = std::filesystem;
using localization::BeaconTriplet;
using localization::BearingNoise;
using localization::ErrorMap;
using localization::ErrorMapOptions;
using localization::ErrorStats;

constexpr const char* kPrefix = "totalsim errormap";

constexpr const char* kFooter = R"(WHAT IS COMPUTED
  At every grid point the robot stands at heading 0; its exact bearings get fresh noise in each
  of --trials repetitions and go through ToTal (TotalSolver::SolveBatch, default options). Over
  the trials whose status is ok (degenerate or invalid trials are only counted, ok_fraction):
    pos_std_m           standard deviation (n-1) of the Euclidean position error d (eq. 29):
                        the paper's "standard deviation of the position error"
    pos_rms_m           sqrt(mean(d^2)): the size of the position error, bias included
    heading_std_b1_deg  std of the heading error (eq. 30) of the paper's estimate from B1
    heading_std_deg     std of the heading error of our estimate (TotalOptions default:
                        circular mean over B1, B2, B3). ToTal fits the three bearings exactly,
                        so every beacon gives the same heading and the two maps agree to
                        rounding, except within a few grid steps of the critic circle, where
                        noise can put the solution on the other arc (headings then differ by pi)
    mean_inv_abs_d      mean of the reliability measure 1/|D| (1/m^2)
    ok_fraction         fraction of the trials that were ok
  Heading errors are wrapped to (-180, 180] deg. A point with fewer than 2 ok trials, or on a
  beacon, gets nan in every column but ok_fraction; it is left out of the plots and the report.

NOISE (--noise)
  gaussian   each bearing + N(0, sigma^2), sigma from --sigma-deg (the paper's model)
  quantized  an encoder of --encoder-ticks ticks per turn: bearings rounded to multiples of
             q = 360/ticks deg, with an encoder phase U[0, q) redrawn every trial (else every
             trial would be the same); --sigma-deg is not used
  both       Gaussian noise, then the encoder
  Default: gaussian, or both when --encoder-ticks is given.
  Random numbers are reproducible: the same --seed gives the same bits, whatever --threads.

OUTPUT (in --out DIR, created if needed; each file written to a temporary name, then renamed)
  <case>.csv                one per (beacons, sigma): header
                            x,y,pos_std_m,pos_rms_m,heading_std_b1_deg,heading_std_deg,
                            mean_inv_abs_d,ok_fraction
                            then one row per grid point, y outer and x inner (x fastest)
  <case>_<map>_eq.png       heat map, histogram-equalized (as the paper shows them); the colour
                            bar is labelled with the original values at quantiles
  <case>_<map>_log.png      the same on a logarithmic colour scale
                            <map> is pos_std, heading_std_b1, heading_std or inv_abs_d
  fig5_eq.png, fig5_log.png the paper's Fig. 5 layout: rows pos_std, heading_std_b1,
                            inv_abs_d; one column per case
  gnuplot/                  the generated scripts and their data (rerun: gnuplot FILE.gp)
  report.md, report.json    per case: Spearman rank correlation of mean 1/|D| with pos_std
                            (and pos_rms) over the grid, ok fractions, ranges, timings; report.json
                            also lists "files", every file this errormap writes
  <case> is <beacons>_sigma<S>deg, <beacons>_ticks<N> or <beacons>_sigma<S>deg_ticks<N>;
  <beacons> is config1, config2, or custom<k> for the k-th numeric --beacons.
  PNGs need gnuplot (Debian: gnuplot-nox) on PATH; without it the CSVs and the report are
  written, stderr says the PNGs were skipped, and the exit status is still 0.

EXIT STATUS
  0  done   1  gnuplot failed on a script (its log is named, its first lines shown)
  2  usage error or bad value (the message names the option and its allowed range), DIR not
     writable, or DIR holding a file errormap would replace but did not write (report.json
     lists the files of the errormap that wrote them)
  A job expected to take more than a minute prints an estimate first (stderr); a bar is drawn
  on a terminal.

EXAMPLES
  totalsim errormap --out fig5                      the whole of Fig. 5 (4 cases)
  totalsim errormap --out quick --step 0.1 --trials 200 --beacons config1 --sigma-deg 0.1
  totalsim errormap --out enc --beacons config1 --encoder-ticks 4096 --noise quantized
  totalsim errormap --out mine --beacons=-1,0,1,0,0,2 --area=-3,3,-3,3
  A value that starts with '-' must be written --option=-1,...)";

/// A usage error: the message names the option, the value and the allowed range.
struct UsageError {
  std::string message;
};

std::string Short3(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", v);
  return buffer;
}

std::string Shortest(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", v);
  return buffer;
}

/// Splits "a,b,c" into exactly `count` finite numbers, or throws UsageError naming the option.
std::vector<double> ParseList(const std::string& option, const std::string& text,
                              std::size_t count) {
  std::vector<double> values;
  std::stringstream stream(text);
  std::string field;
  while (std::getline(stream, field, ',')) {
    char* end = nullptr;
    const double v = std::strtod(field.c_str(), &end);
    const bool blank_tail = end != field.c_str() &&
                            std::all_of(static_cast<const char*>(end), field.c_str() + field.size(),
                                        [](char c) { return c == ' ' || c == '\t'; });
    if (!blank_tail || !std::isfinite(v)) {
      throw UsageError{option + ": \"" + field + "\" in \"" + text + "\" is not a finite number"};
    }
    values.push_back(v);
  }
  if (!text.empty() && text.back() == ',') values.push_back(std::nan(""));  // caught below
  if (values.size() != count ||
      std::any_of(values.begin(), values.end(), [](double v) { return !std::isfinite(v); })) {
    throw UsageError{option + ": expected " + std::to_string(count) +
                     " comma-separated numbers, got \"" + text + "\""};
  }
  return values;
}

/// Turns a ValidationError into a UsageError that names the CLI option.
template <typename F>
void CheckOption(const std::string& option, F&& check) {
  try {
    check();
  } catch (const ValidationError& e) {
    throw UsageError{option + ": " + e.Detail()};
  }
}

struct Layout {
  std::string name;   ///< config1, config2, custom<k>
  std::string title;  ///< for plot titles
  BeaconTriplet p_WBi;
};

Layout NamedLayout(int config) {
  if (config == 1) return {"config1", "Config. 1 (triangle)", localization::PaperConfiguration(1)};
  return {"config2", "Config. 2 (collinear)", localization::PaperConfiguration(2)};
}

/// One map to compute: a beacon layout and a noise setting.
struct Case {
  Layout layout;
  ErrorMapOptions options;
  double sigma_deg = 0.0;
  std::string stem;
  std::string title;
};

/// The CLI's values, as parsed by CLI11, before validation.
struct Args {
  std::string out_dir;
  std::vector<std::string> beacons;
  std::string area = "-2,2,-2,2";
  double step_m = 0.02;
  std::vector<double> sigma_deg;
  int trials = 1000;
  std::uint64_t seed = 1;
  int threads = 0;
  std::optional<std::int64_t> encoder_ticks;
  std::string noise;
  bool no_plots = false;
};

std::vector<Case> BuildCases(const Args& args) {
  std::vector<Layout> layouts;
  const std::vector<std::string> specs =
      args.beacons.empty() ? std::vector<std::string>{"config1", "config2"} : args.beacons;
  int custom = 0;
  for (const std::string& spec : specs) {
    if (spec == "config1" || spec == "1" || spec == "triangle") {
      layouts.push_back(NamedLayout(1));
    } else if (spec == "config2" || spec == "2" || spec == "line") {
      layouts.push_back(NamedLayout(2));
    } else {
      std::vector<double> v;
      try {
        v = ParseList("--beacons", spec, 6);
      } catch (const UsageError& e) {
        throw UsageError{e.message + "; expected config1, config2 or X1,Y1,X2,Y2,X3,Y3 (m)"};
      }
      ++custom;
      Layout layout{
          "custom" + std::to_string(custom),
          "Custom beacons " + std::to_string(custom),
          {Eigen::Vector2d(v[0], v[1]), Eigen::Vector2d(v[2], v[3]), Eigen::Vector2d(v[4], v[5])}};
      for (int b = 0; b < 3; ++b) {
        if (layout.p_WBi[b] == layout.p_WBi[(b + 1) % 3]) {
          throw UsageError{"--beacons: \"" + spec + "\": two beacons coincide; expected config1, " +
                           "config2 or X1,Y1,X2,Y2,X3,Y3 with three distinct beacons"};
        }
      }
      layouts.push_back(layout);
    }
  }

  const std::vector<double> area = ParseList("--area", args.area, 4);
  ErrorMapOptions base;
  base.grid = {area[0], area[1], area[2], area[3], args.step_m};
  for (const double v : area) {
    CheckOption("--area", [&] { RequireInRange("XMIN,XMAX,YMIN,YMAX", v, -1e4, 1e4); });
  }
  if (!(area[0] < area[1]) || !(area[2] < area[3])) {
    throw UsageError{"--area: \"" + args.area +
                     "\": expected XMIN < XMAX and YMIN < YMAX, each in [-10000, 10000] m"};
  }
  CheckOption("--step", [&] { base.grid.Validate(); });
  CheckOption("--trials", [&] { RequireInRange("trials", args.trials, 2, 1e6); });
  CheckOption("--threads", [&] { RequireInRange("threads", args.threads, 0, 256); });
  base.trials = args.trials;
  base.seed = args.seed;
  base.threads = args.threads;

  if (!args.noise.empty() && args.noise != "gaussian" && args.noise != "quantized" &&
      args.noise != "both") {
    throw UsageError{"--noise: \"" + args.noise + "\" is not one of gaussian, quantized, both"};
  }
  const std::string noise = !args.noise.empty()  ? args.noise
                            : args.encoder_ticks ? "both"
                                                 : "gaussian";
  base.noise = noise == "gaussian"    ? BearingNoise::kGaussian
               : noise == "quantized" ? BearingNoise::kQuantized
                                      : BearingNoise::kGaussianThenQuantized;
  if (base.noise != BearingNoise::kGaussian) {
    if (!args.encoder_ticks) throw UsageError{"--noise " + noise + " needs --encoder-ticks"};
    CheckOption("--encoder-ticks", [&] {
      RequireInRange("encoder_ticks", static_cast<double>(*args.encoder_ticks), 8, 0x1.0p30);
    });
    base.encoder_ticks = *args.encoder_ticks;
  } else if (args.encoder_ticks) {
    throw UsageError{"--encoder-ticks: has no effect with --noise gaussian; use --noise both"};
  }
  std::vector<double> sigmas =
      args.sigma_deg.empty() ? std::vector<double>{0.01, 0.1} : args.sigma_deg;
  if (base.noise == BearingNoise::kQuantized) {
    if (!args.sigma_deg.empty()) {
      throw UsageError{"--sigma-deg: has no effect with --noise quantized; use --noise both"};
    }
    sigmas = {0.0};
  } else {
    for (const double s : sigmas) {
      CheckOption("--sigma-deg", [&] { RequireInRange("sigma", s, 0.0, 10.0, true); });
    }
  }

  std::vector<Case> cases;
  for (const Layout& layout : layouts) {
    for (const double sigma : sigmas) {
      Case c{layout, base, sigma, layout.name, layout.title};
      c.options.p_WBi = layout.p_WBi;
      c.options.sigma_rad = DegToRad(sigma);
      if (base.noise != BearingNoise::kQuantized) {
        c.stem += "_sigma" + Shortest(sigma) + "deg";
        c.title += ", {/Symbol s} = " + Shortest(sigma) + "°";
      }
      if (base.noise != BearingNoise::kGaussian) {
        c.stem += "_ticks" + std::to_string(base.encoder_ticks);
        c.title += ", " + std::to_string(base.encoder_ticks) + " ticks";
      }
      c.options.Validate();  // every field was checked above; this is the backstop
      cases.push_back(c);
    }
  }
  return cases;
}

/// Writes `text` to path through a temporary file in the same folder, then renames it.
void WriteAtomically(const fs::path& path, const std::string& text) {
  const fs::path temporary = path.parent_path() / ("." + path.filename().string() + ".tmp");
  {
    std::ofstream out(temporary, std::ios::binary);
    out << text;
    out.close();
    if (!out) throw std::runtime_error("cannot write " + temporary.string());
  }
  fs::rename(temporary, path);
}

std::string Number(double v) {
  if (!std::isfinite(v)) return "nan";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.9g", v);
  return buffer;
}

/// The maps drawn for each case: CSV column, file tag, colour bar label, conversion.
struct MapKind {
  const char* tag;
  const char* label;  ///< colour bar label, with the unit
  double (*value)(const ErrorStats&);
};

const MapKind kMaps[] = {
    {"pos_std", "std of the position error [m]", [](const ErrorStats& s) { return s.pos_std_m; }},
    {"heading_std_b1", "std of the heading error, from B1 [deg]",
     [](const ErrorStats& s) { return RadToDeg(s.heading_std_b1_rad); }},
    {"heading_std", "std of the heading error, circular mean [deg]",
     [](const ErrorStats& s) { return RadToDeg(s.heading_std_rad); }},
    {"inv_abs_d", "mean of 1/|D| [1/m^2]", [](const ErrorStats& s) { return s.mean_inv_abs_d; }},
};
constexpr int kFig5Rows[] = {0, 1, 3};  // the paper's rows: position, orientation (B1), 1/|D|

std::string CsvText(const ErrorMap& map) {
  std::string text =
      "x,y,pos_std_m,pos_rms_m,heading_std_b1_deg,heading_std_deg,mean_inv_abs_d,ok_fraction\n";
  text.reserve(map.cells.size() * 96);
  for (std::size_t j = 0; j < map.ny; ++j) {
    for (std::size_t i = 0; i < map.nx; ++i) {
      const ErrorStats& s = map.at(i, j);
      text += Number(map.options.grid.x(i)) + "," + Number(map.options.grid.y(j)) + "," +
              Number(s.pos_std_m) + "," + Number(s.pos_rms_m) + "," +
              Number(RadToDeg(s.heading_std_b1_rad)) + "," + Number(RadToDeg(s.heading_std_rad)) +
              "," + Number(s.mean_inv_abs_d) + "," + Number(s.ok_fraction) + "\n";
    }
  }
  return text;
}

/// Everything the plots need from one computed case.
struct CaseResult {
  Case c;
  ErrorMap map;
  std::vector<std::vector<double>> values;     ///< per MapKind, per cell
  std::vector<std::vector<double>> equalized;  ///< per MapKind, per cell
  double seconds = 0.0;
  double spearman_std = 0.0;
  double spearman_rms = 0.0;
  double spearman_band = 0.0;  ///< pos std, near the critic circle only
  std::size_t band_points = 0;
  double max_heading_difference_deg = 0.0;      ///< |heading_std - heading_std_b1|, anywhere
  double max_heading_difference_off_deg = 0.0;  ///< the same, > 2 steps off the critic circle
};

/// A gnuplot double-quoted string; a newline in text becomes a line break in the label.
std::string GnuplotQuote(const std::string& text) {
  std::string out = "\"";
  for (const char ch : text) {
    if (ch == '\n') {
      out += "\\n";
    } else {
      if (ch == '"' || ch == '\\') out += '\\';
      out += ch;
    }
  }
  return out + "\"";
}

/// The gnuplot commands of one heat-map panel (no terminal, no output).
std::string PanelCommands(const CaseResult& r, int kind, bool equalized, const std::string& data,
                          const std::string& title, bool full_labels) {
  const auto& grid = r.c.options.grid;
  const double half = 0.5 * grid.step_m;
  const std::vector<double>& v = r.values[kind];
  std::ostringstream g;
  g << "set title " << GnuplotQuote(title) << "\n";
  g << "set xrange [" << grid.x_min_m - half << ":" << grid.x(r.map.nx - 1) + half << "]\n";
  g << "set yrange [" << grid.y_min_m - half << ":" << grid.y(r.map.ny - 1) + half << "]\n";
  g << "set size ratio -1\nset xlabel 'x [m]'\nset ylabel 'y [m]'\n";
  if (full_labels) {
    g << "set cblabel " << GnuplotQuote(kMaps[kind].label) << "\n";
  } else {
    g << "unset cblabel\n";
  }
  const int column = 3 + kind;
  if (equalized) {
    g << "unset logscale cb\nset cbrange [0:1]\nset cbtics (";
    const double quantiles[] = {0.0, 0.1, 0.25, 0.5, 0.75, 0.9, 1.0};
    for (std::size_t k = 0; k < std::size(quantiles); ++k) {
      g << (k ? ", " : "") << GnuplotQuote(Short3(localization::FiniteQuantile(v, quantiles[k])))
        << " " << quantiles[k];
    }
    g << ")\n";
    g << "plot " << GnuplotQuote(data) << " using 1:2:" << column + 4
      << " with image notitle, \\\n";
  } else {
    double lo = INFINITY, hi = 0.0;
    for (const double x : v) {
      if (std::isfinite(x) && x > 0.0) lo = std::min(lo, x), hi = std::max(hi, x);
    }
    if (!(lo < hi)) lo = 1e-12, hi = 1.0;
    g << "set logscale cb\nset cbrange [" << lo << ":" << hi << "]\nset cbtics auto\n"
      << "set format cb '10^{%L}'\n";
    g << "plot " << GnuplotQuote(data) << " using 1:2:($" << column << " > 0 ? $" << column
      << " : NaN) with image notitle, \\\n";
  }
  g << "  $beacons using 1:2 with points pt 7 ps 1.7 lc rgb 'black' notitle, \\\n"
    << "  $beacons using 1:2 with points pt 7 ps 1.0 lc rgb 'white' notitle, \\\n"
    << "  $beacons using 1:2:3 with labels offset char 1.3,0.9 font '," << (full_labels ? 11 : 9)
    << "' tc rgb 'white' notitle\n";
  g << "set format cb '%g'\n";
  return g.str();
}

std::string ScriptPreamble(const CaseResult& r) {
  std::ostringstream g;
  g << "# Generated by totalsim errormap. Rerun: gnuplot <this file>\n";
  g << "set palette defined (0 '#000004', 0.13 '#1c1044', 0.25 '#4f127b', 0.38 '#812581', "
       "0.5 '#b5367a', 0.63 '#e55064', 0.75 '#fb8761', 0.88 '#fec287', 1 '#fcfdbf')\n";
  g << "set object 1 rectangle from graph 0,0 to graph 1,1 behind fc rgb '#808080' fs solid "
       "noborder\n";
  g << "set tics out nomirror\nset key off\n";
  g << "$beacons << EOD\n";
  for (int b = 0; b < 3; ++b) {
    g << r.c.options.p_WBi[b].x() << " " << r.c.options.p_WBi[b].y() << " B" << b + 1 << "\n";
  }
  g << "EOD\n";
  return g.str();
}

/// Writes DIR/gnuplot/<stem>.dat (x, y, the raw maps, the equalized maps) and <stem>.gp.
fs::path WriteCaseScript(const fs::path& dir, const CaseResult& r) {
  const fs::path data = dir / "gnuplot" / (r.c.stem + ".dat");
  std::string text = "# x y";
  for (const MapKind& m : kMaps) text += std::string(" ") + m.tag;
  for (const MapKind& m : kMaps) text += std::string(" ") + m.tag + "_eq";
  text += "\n";
  for (std::size_t j = 0; j < r.map.ny; ++j) {
    for (std::size_t i = 0; i < r.map.nx; ++i) {
      const std::size_t cell = j * r.map.nx + i;
      text += Number(r.map.options.grid.x(i));
      text += ' ';
      text += Number(r.map.options.grid.y(j));
      for (const auto* maps : {&r.values, &r.equalized}) {
        for (const std::vector<double>& v : *maps) {
          text += ' ';
          text += std::isfinite(v[cell]) ? Number(v[cell]) : std::string("NaN");
        }
      }
      text += '\n';
    }
  }
  WriteAtomically(data, text);

  std::ostringstream g;
  g << ScriptPreamble(r);
  g << "set terminal pngcairo size 760,640 enhanced font 'DejaVu Sans,11'\n";
  for (int kind = 0; kind < static_cast<int>(std::size(kMaps)); ++kind) {
    for (const bool eq : {true, false}) {
      const std::string png = r.c.stem + "_" + kMaps[kind].tag + (eq ? "_eq" : "_log") + ".png";
      g << "set output " << GnuplotQuote((dir / ("." + png + ".tmp")).string()) << "\n";
      g << PanelCommands(r, kind, eq, data.string(),
                         r.c.title + (eq ? " (histogram-equalized)" : " (log scale)"), true);
      g << "set output\n";
    }
  }
  const fs::path script = dir / "gnuplot" / (r.c.stem + ".gp");
  WriteAtomically(script, g.str());
  return script;
}

/// The paper's Fig. 5 layout: one column per case, rows position, heading (B1), 1/|D|.
fs::path WriteFig5Script(const fs::path& dir, const std::vector<CaseResult>& results, bool eq) {
  const int columns = static_cast<int>(results.size());
  const int rows = static_cast<int>(std::size(kFig5Rows));
  std::ostringstream g;
  g << ScriptPreamble(results.front());
  g << "set terminal pngcairo size " << 400 * columns << "," << 330 * rows
    << " enhanced font 'DejaVu Sans,9'\n";
  const std::string png = std::string("fig5_") + (eq ? "eq" : "log") + ".png";
  g << "set output " << GnuplotQuote((dir / ("." + png + ".tmp")).string()) << "\n";
  g << "set multiplot layout " << rows << "," << columns << " title "
    << GnuplotQuote(std::string("ToTal error maps (Fig. 5), ") +
                    (eq ? "histogram-equalized" : "log colour scale"))
    << "\n";
  g << "set lmargin 6\nset rmargin 8\nset xlabel offset 0,0.5\nset ylabel offset 1.5,0\n";
  for (const int kind : kFig5Rows) {
    for (const CaseResult& r : results) {
      g << "undefine $beacons\n$beacons << EOD\n";
      for (int b = 0; b < 3; ++b) {
        g << r.c.options.p_WBi[b].x() << " " << r.c.options.p_WBi[b].y() << " B" << b + 1 << "\n";
      }
      g << "EOD\n";
      g << PanelCommands(r, kind, eq, (dir / "gnuplot" / (r.c.stem + ".dat")).string(),
                         r.c.title + "\n" + kMaps[kind].label, false);
    }
  }
  g << "unset multiplot\nset output\n";
  const fs::path script = dir / "gnuplot" / (std::string("fig5_") + (eq ? "eq" : "log") + ".gp");
  WriteAtomically(script, g.str());
  return script;
}

/// The gnuplot executable on PATH, if any.
std::optional<std::string> FindGnuplot() { return FindOnPath("gnuplot"); }

/// Runs gnuplot on every script, `parallel` at a time, stderr to <script>.log. Renames the
/// .tmp PNGs of the scripts that succeeded; returns the scripts that failed.
std::vector<fs::path> RunGnuplot(const std::string& gnuplot, const std::vector<fs::path>& scripts,
                                 std::size_t parallel, const fs::path& dir) {
  std::vector<fs::path> failed;
  std::vector<std::pair<pid_t, fs::path>> running;
  auto wait_one = [&] {
    int status = 0;
    const pid_t pid = ::wait(&status);
    const auto it = std::find_if(running.begin(), running.end(),
                                 [&](const auto& entry) { return entry.first == pid; });
    if (it == running.end()) return;
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) failed.push_back(it->second);
    running.erase(it);
  };
  for (const fs::path& script : scripts) {
    while (running.size() >= std::max<std::size_t>(parallel, 1)) wait_one();
    const std::string log = fs::path(script).replace_extension(".log").string();
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, log.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    std::string script_arg = script.string();
    std::string program = gnuplot;
    char* argv[] = {program.data(), script_arg.data(), nullptr};
    pid_t pid = 0;
    const int error = posix_spawn(&pid, gnuplot.c_str(), &actions, nullptr, argv, environ);
    posix_spawn_file_actions_destroy(&actions);
    if (error != 0) {
      failed.push_back(script);
      continue;
    }
    running.emplace_back(pid, script);
  }
  while (!running.empty()) wait_one();

  // Every PNG whose .tmp exists was completed by a gnuplot that exited; failed ones are removed.
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.size() > 9 && name.front() == '.' && name.ends_with(".png.tmp")) {
      const fs::path final_path = dir / name.substr(1, name.size() - 5);
      fs::rename(entry.path(), final_path);
    }
  }
  return failed;
}

/// Every file an errormap of these cases writes into its directory, relative to it.
std::set<std::string> ErrormapFiles(const std::vector<Case>& cases, bool plots) {
  std::set<std::string> files = {"report.md", "report.json"};
  for (const Case& c : cases) files.insert(c.stem + ".csv");
  if (!plots) return files;
  const auto script = [&files](const std::string& stem) {
    for (const char* ext : {".gp", ".log"}) files.insert("gnuplot/" + stem + ext);
  };
  for (const Case& c : cases) {
    files.insert("gnuplot/" + c.stem + ".dat");
    script(c.stem);
    for (const MapKind& m : kMaps) {
      for (const char* kind : {"_eq.png", "_log.png"}) files.insert(c.stem + "_" + m.tag + kind);
    }
  }
  for (const char* fig : {"fig5_eq", "fig5_log"}) {
    files.insert(std::string(fig) + ".png");
    script(fig);
  }
  return files;
}

std::string JsonNumber(double v) { return std::isfinite(v) ? Number(v) : "null"; }

void WriteReports(const fs::path& dir, const std::vector<CaseResult>& results,
                  double compute_seconds, double cpu_seconds, std::size_t triangulations,
                  unsigned threads, const std::set<std::string>& files) {
  std::ostringstream md;
  md << "# totalsim errormap report\n\n"
     << "Spearman rank correlation, over the grid points with finite statistics, between the\n"
        "mean of the reliability measure 1/|D| and the position error (std and RMS): how well\n"
        "1/|D| ranks the points by their error (1 = the same order). \"Near the critic circle\":\n"
        "the points within a quarter of the largest beacon separation of the circle through the\n"
        "beacons (of their line, if collinear).\n\n"
     << "| case | points | trials | mean ok fraction | min ok fraction (off beacons) | "
        "median pos std (m) | "
        "max pos std (m) | Spearman(1/D, pos std) | Spearman(1/D, pos rms) | "
        "Spearman(1/D, pos std) near the critic circle (points) | "
        "max abs(heading std - B1 std) (deg): all, > 2 steps off the critic circle | "
        "time (s) |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  std::ostringstream js;
  js << "{\n  \"files\": " << nlohmann::json(files).dump()
     << ",\n  \"compute_seconds\": " << Number(compute_seconds)
     << ",\n  \"compute_cpu_seconds\": " << Number(cpu_seconds)
     << ",\n  \"triangulations\": " << triangulations << ",\n  \"threads\": " << threads
     << ",\n  \"cases\": [\n";
  for (std::size_t k = 0; k < results.size(); ++k) {
    const CaseResult& r = results[k];
    double ok_sum = 0.0, ok_min = 1.0;
    for (const ErrorStats& s : r.map.cells) {
      ok_sum += s.ok_fraction;
      // Points on a beacon (no statistics by definition) do not count for the minimum.
      if (std::isfinite(s.pos_std_m)) ok_min = std::min(ok_min, s.ok_fraction);
    }
    const double ok_mean = ok_sum / static_cast<double>(r.map.cells.size());
    const double median = localization::FiniteQuantile(r.values[0], 0.5);
    const double max = localization::FiniteQuantile(r.values[0], 1.0);
    md << "| " << r.c.stem << " | " << r.map.nx << "x" << r.map.ny << " | " << r.c.options.trials
       << " | " << Number(ok_mean) << " | " << Number(ok_min) << " | " << Number(median) << " | "
       << Number(max) << " | " << Number(r.spearman_std) << " | " << Number(r.spearman_rms) << " | "
       << Number(r.spearman_band) << " (" << r.band_points << ") | "
       << Number(r.max_heading_difference_deg) << ", " << Number(r.max_heading_difference_off_deg)
       << " | " << Number(r.seconds) << " |\n";
    const auto& o = r.c.options;
    js << "    {\"case\": \"" << r.c.stem << "\", \"beacons\": [";
    for (int b = 0; b < 3; ++b) {
      js << (b ? ", " : "") << "[" << Number(o.p_WBi[b].x()) << ", " << Number(o.p_WBi[b].y())
         << "]";
    }
    js << "], \"noise\": \"" << localization::ToString(o.noise) << "\", \"sigma_deg\": "
       << JsonNumber(o.noise == BearingNoise::kQuantized ? NAN : r.c.sigma_deg)
       << ", \"encoder_ticks\": " << (o.noise == BearingNoise::kGaussian ? 0 : o.encoder_ticks)
       << ", \"nx\": " << r.map.nx << ", \"ny\": " << r.map.ny << ", \"trials\": " << o.trials
       << ", \"seed\": " << o.seed << ", \"mean_ok_fraction\": " << JsonNumber(ok_mean)
       << ", \"min_ok_fraction\": " << JsonNumber(ok_min)
       << ", \"median_pos_std_m\": " << JsonNumber(median)
       << ", \"max_pos_std_m\": " << JsonNumber(max)
       << ", \"spearman_inv_abs_d_pos_std\": " << JsonNumber(r.spearman_std)
       << ", \"spearman_inv_abs_d_pos_rms\": " << JsonNumber(r.spearman_rms)
       << ", \"spearman_inv_abs_d_pos_std_near_critic_circle\": " << JsonNumber(r.spearman_band)
       << ", \"near_critic_circle_points\": " << r.band_points
       << ", \"max_abs_heading_std_difference_deg\": " << JsonNumber(r.max_heading_difference_deg)
       << ", \"max_abs_heading_std_difference_off_critic_deg\": "
       << JsonNumber(r.max_heading_difference_off_deg) << ", \"seconds\": " << Number(r.seconds)
       << "}" << (k + 1 < results.size() ? "," : "") << "\n";
  }
  js << "  ]\n}\n";
  md << "\nCompute: " << triangulations << " triangulations in " << Number(compute_seconds)
     << " s on " << threads << " threads (" << Number(triangulations / compute_seconds / 1e6)
     << " M/s); CPU time " << Number(cpu_seconds) << " s (wall time is longer when other "
     << "processes share the cores).\n\n"
     << "Columns of each CSV: x,y (m), pos_std_m (std of the Euclidean position error, eq. 29),"
        " pos_rms_m (its RMS), heading_std_b1_deg (eq. 30 from B1), heading_std_deg (our"
        " circular-mean heading), mean_inv_abs_d (1/m^2), ok_fraction. Statistics use the ok"
        " trials only; nan where fewer than 2 were ok or the point is on a beacon.\n";
  WriteAtomically(dir / "report.md", md.str());
  WriteAtomically(dir / "report.json", js.str());
}

int Run(const Args& args) {
  std::vector<Case> cases;
  try {
    cases = BuildCases(args);
  } catch (const UsageError& e) {
    std::cerr << kPrefix << ": " << e.message << "\n";
    return kExitUsage;
  }
  const fs::path dir = args.out_dir;
  // The files it writes, listed in report.json: another errormap's may be replaced, nothing else.
  const std::set<std::string> files = ErrormapFiles(cases, !args.no_plots);
  try {
    std::optional<std::set<std::string>> owned = scenarios::ReadManifestFiles(dir / "report.json");
    if (owned && owned->empty()) {
      // A report.json from before manifests: its cases' files are the errormap's own.
      const std::string text = [&] {
        std::ifstream in(dir / "report.json", std::ios::binary);
        std::ostringstream all;
        all << in.rdbuf();
        return all.str();
      }();
      const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
      if (j.is_object() && j.contains("cases") && !j.contains("files")) owned = files;
    }
    scenarios::RefuseForeignFiles(dir, files, owned.value_or(std::set<std::string>{}),
                                  "report.json", "totalsim errormap");
  } catch (const OutputError& e) {
    std::cerr << kPrefix << ": " << e.what() << "\n";
    return kExitUsage;
  }
  std::error_code error;
  fs::create_directories(dir / "gnuplot", error);
  if (error) {
    std::cerr << kPrefix << ": --out: cannot create " << (dir / "gnuplot").string() << ": "
              << error.message() << "\n";
    return kExitUsage;
  }

  std::size_t total_triangulations = 0;
  for (const Case& c : cases)
    total_triangulations += c.options.grid.nx() * c.options.grid.ny() *
                            static_cast<std::size_t>(c.options.trials);
  LongWork::Options progress_options;
  progress_options.command = "errormap";
  progress_options.bar = ::isatty(STDERR_FILENO) != 0;
  progress_options.what = [total_triangulations](double done, double wall) {
    char text[160];
    std::snprintf(text, sizeof text, "for %.3g triangulations (%.3g M/s)",
                  static_cast<double>(total_triangulations),
                  wall > 0.0 ? done / wall * 1e-6 : 0.0);
    return std::string(text);
  };
  progress_options.detail = [](double done, double total, double) {
    char text[96];
    std::snprintf(text, sizeof text, "%.3g / %.3g triangulations ", done, total);
    return std::string(text);
  };
  progress_options.stop_hint = "Ctrl-C stops it (nothing is written before the end)";
  LongWork bar(std::move(progress_options), static_cast<double>(total_triangulations));
  bar.Update(0.0, 0.0);
  std::vector<CaseResult> results;
  std::size_t triangulations = 0;
  const auto start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  for (const Case& c : cases) {
    const auto case_start = std::chrono::steady_clock::now();
    CaseResult r{c, {}, {}, {}, 0.0, 0.0, 0.0, 0.0, 0, 0.0, 0.0};
    r.map = localization::ComputeErrorMap(c.options, [&](std::size_t done, std::size_t) {
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      bar.Update(static_cast<double>(triangulations) +
                     static_cast<double>(done) * static_cast<double>(c.options.trials),
                 wall);
    });
    r.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - case_start).count();
    triangulations += r.map.cells.size() * static_cast<std::size_t>(c.options.trials);
    results.push_back(std::move(r));
  }
  const double compute_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double cpu_seconds = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  bar.End(static_cast<double>(triangulations), compute_seconds, true);

  for (CaseResult& r : results) {
    for (const MapKind& m : kMaps) {
      std::vector<double> v(r.map.cells.size());
      std::transform(r.map.cells.begin(), r.map.cells.end(), v.begin(), m.value);
      r.equalized.push_back(localization::HistogramEqualize(v));
      r.values.push_back(std::move(v));
    }
    std::vector<double> rms(r.map.cells.size());
    std::transform(r.map.cells.begin(), r.map.cells.end(), rms.begin(),
                   [](const ErrorStats& s) { return s.pos_rms_m; });
    r.spearman_std = localization::SpearmanCorrelation(r.values[3], r.values[0]);
    r.spearman_rms = localization::SpearmanCorrelation(r.values[3], rms);
    // The same, over the band around the critic circle only (others set to NaN, so skipped).
    const double band = localization::CriticBandHalfWidth(r.c.options.p_WBi);
    std::vector<double> band_std = r.values[0];
    for (std::size_t j = 0; j < r.map.ny; ++j) {
      for (std::size_t i = 0; i < r.map.nx; ++i) {
        const Eigen::Vector2d p(r.c.options.grid.x(i), r.c.options.grid.y(j));
        double& v = band_std[j * r.map.nx + i];
        if (localization::DistanceToCriticCircle(r.c.options.p_WBi, p) > band) v = NAN;
        if (std::isfinite(v) && std::isfinite(r.values[3][j * r.map.nx + i])) ++r.band_points;
      }
    }
    r.spearman_band = localization::SpearmanCorrelation(r.values[3], band_std);
    // With three bearings ToTal fits them exactly, so every beacon gives the same heading,
    // except where noise moves the solution across the critic circle (an arc ambiguity).
    for (std::size_t j = 0; j < r.map.ny; ++j) {
      for (std::size_t i = 0; i < r.map.nx; ++i) {
        const std::size_t n = j * r.map.nx + i;
        const double diff = std::fabs(r.values[1][n] - r.values[2][n]);
        if (!std::isfinite(diff)) continue;
        r.max_heading_difference_deg = std::max(r.max_heading_difference_deg, diff);
        const Eigen::Vector2d p(r.c.options.grid.x(i), r.c.options.grid.y(j));
        if (localization::DistanceToCriticCircle(r.c.options.p_WBi, p) >
            2.0 * r.c.options.grid.step_m) {
          r.max_heading_difference_off_deg = std::max(r.max_heading_difference_off_deg, diff);
        }
      }
    }
    WriteAtomically(dir / (r.c.stem + ".csv"), CsvText(r.map));
  }
  const unsigned threads = args.threads > 0 ? static_cast<unsigned>(args.threads)
                                            : std::max(1u, std::thread::hardware_concurrency());
  WriteReports(dir, results, compute_seconds, cpu_seconds, triangulations, threads, files);

  for (const CaseResult& r : results) {
    std::printf(
        "%-28s Spearman(mean 1/|D|, pos std) = %.3f (pos rms: %.3f; near the critic circle: "
        "%.3f)  %.2f s\n",
        r.c.stem.c_str(), r.spearman_std, r.spearman_rms, r.spearman_band, r.seconds);
  }
  std::printf(
      "%zu triangulations in %.2f s on %u threads (%.1f M/s, CPU time %.2f s); report in %s\n",
      triangulations, compute_seconds, threads, triangulations / compute_seconds / 1e6, cpu_seconds,
      (dir / "report.md").string().c_str());
  std::fflush(stdout);

  if (args.no_plots) return kExitOk;
  const std::optional<std::string> gnuplot = FindGnuplot();
  if (!gnuplot) {
    std::cerr << kPrefix << ": gnuplot not found on PATH: PNGs skipped (the CSVs and the report"
              << " are written). Install it with: apt-get install gnuplot-nox\n";
    return kExitOk;
  }
  const auto plot_start = std::chrono::steady_clock::now();
  std::vector<fs::path> scripts;
  for (const CaseResult& r : results) scripts.push_back(WriteCaseScript(dir, r));
  scripts.push_back(WriteFig5Script(dir, results, true));
  scripts.push_back(WriteFig5Script(dir, results, false));
  const std::vector<fs::path> failed = RunGnuplot(*gnuplot, scripts, threads, dir);
  const double plot_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - plot_start).count();
  if (!failed.empty()) {
    for (const fs::path& script : failed) {
      const fs::path log = fs::path(script).replace_extension(".log");
      std::ifstream in(log, std::ios::binary);
      std::string line, excerpt;
      for (int n = 0; n < 5 && std::getline(in, line); ++n)
        if (!line.empty()) excerpt += (excerpt.empty() ? "" : " | ") + line.substr(0, 200);
      std::cerr << kPrefix << ": gnuplot failed on " << script.string() << " (see "
                << log.string() << ")" << (excerpt.empty() ? "" : ": " + excerpt) << "\n";
    }
    return kExitCheckFailed;
  }
  std::printf("PNGs drawn by gnuplot in %.2f s\n", plot_seconds);
  return kExitOk;
}

}  // namespace

Command AddErrormapCommand(CLI::App& root) {
  auto args = std::make_shared<Args>();
  Command command;
  CLI::App* app = root.add_subcommand(
      "errormap",
      "Monte Carlo error maps of ToTal over a grid (the paper's Fig. 5): CSV, PNG, report");
  app->footer(kFooter);
  app->add_option("--out", args->out_dir, "Output folder (created if needed)")->required();
  app->add_option("--beacons", args->beacons,
                  "config1, config2 or X1,Y1,X2,Y2,X3,Y3 (m); repeat for several layouts "
                  "[default: config1 and config2]")
      ->take_all();
  app->add_option("--area", args->area, "XMIN,XMAX,YMIN,YMAX of the grid (m), each in [-1e4, 1e4]")
      ->capture_default_str();
  app->add_option("--step", args->step_m, "Grid step (m), in (0, 100]; at most 25e6 points")
      ->capture_default_str();
  app->add_option("--sigma-deg", args->sigma_deg,
                  "Bearing noise std (deg), each in (0, 10]; a list: 0.01,0.1 [default: 0.01,0.1]")
      ->delimiter(',')
      ->take_all();
  app->add_option("--trials", args->trials, "Noisy repetitions per grid point, in [2, 1e6]")
      ->capture_default_str();
  app->add_option("--seed", args->seed, "Seed of every random stream")->capture_default_str();
  app->add_option("--threads", args->threads, "Worker threads, in [0, 256]; 0 = all cores")
      ->capture_default_str();
  app->add_option("--encoder-ticks", args->encoder_ticks,
                  "Encoder resolution (ticks per turn), in [8, 2^30]: bearings quantized");
  app->add_option("--noise", args->noise,
                  "gaussian, quantized or both [default: gaussian; both with --encoder-ticks]");
  app->add_flag("--no-plots", args->no_plots, "Write the CSVs and the report only");
  command.app = app;
  command.run = [args] { return Run(*args); };
  return command;
}

}  // namespace totalsim::app
