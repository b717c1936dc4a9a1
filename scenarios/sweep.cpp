#include "scenarios/sweep.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>
#include <utility>

#include "core/process.hpp"
#include "scenarios/run_output.hpp"
#include "scenarios/runner.hpp"

namespace totalsim::scenarios {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// Timing figures differ between two runs of the same thing; they go to timing.csv so that
/// results.csv and summary.csv are byte-identical however the sweep was split.
const std::set<std::string> kTimingFigures = {"wall_time_s", "real_time_factor"};

/// Figures first in results.csv, in this order; others follow sorted, then pass.
const std::vector<std::string> kLeadingFigures = {"sim_time_s",
                                                  "steps",
                                                  "samples",
                                                  "position_rmse_m",
                                                  "position_max_m",
                                                  "heading_rmse_deg",
                                                  "heading_max_deg",
                                                  "final_position_error_m",
                                                  "final_heading_error_deg",
                                                  "final_waypoint_error_m",
                                                  "waypoints_reached",
                                                  "waypoint_count",
                                                  "distance_travelled_m"};

/// Figures plotted against each parameter (when present), and the fixes' RMSEs (fix_*rmse*).
const std::vector<std::string> kErrorFigures = {"position_rmse_m", "heading_rmse_deg",
                                                "final_waypoint_error_m"};

std::string Hex64(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

std::uint64_t Fnv1a64(std::string_view bytes) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

std::string ReadFileOrThrow(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SweepError(path.string() + ": cannot read file");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

json ReadJsonFile(const fs::path& path) {
  try {
    return json::parse(ReadFileOrThrow(path));
  } catch (const json::exception& e) {
    throw SweepError(path.string() + ": not valid JSON: " + e.what());
  }
}

void WriteAtomically(const fs::path& path, const std::string& bytes) {
  AtomicFile file(path);
  file.Write(bytes);
  file.Commit();
}

std::string FormatDouble(double v) {
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, end) : std::string("nan");
}

std::string CsvCell(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

std::string NumberCell(const json& v) {
  if (v.is_boolean()) return v.get<bool>() ? "1" : "0";
  if (v.is_number_unsigned()) return std::to_string(v.get<std::uint64_t>());
  if (v.is_number_integer()) return std::to_string(v.get<std::int64_t>());
  if (v.is_number_float()) return FormatDouble(v.get<double>());
  return "";
}

double ToDouble(const json& v) {
  return v.is_boolean() ? (v.get<bool>() ? 1.0 : 0.0) : v.get<double>();
}

/// Numeric and boolean leaves of a summary, nested objects as "odometry.position_rmse_m".
void FlattenNumbers(const json& j, const std::string& prefix, std::map<std::string, json>& out) {
  for (const auto& [key, value] : j.items()) {
    const std::string name = prefix.empty() ? key : prefix + "." + key;
    if (value.is_object()) {
      FlattenNumbers(value, name, out);
    } else if ((value.is_number() || value.is_boolean()) && name != "seed") {
      out[name] = value;
    }
  }
}

/// Splits at sep outside [], {}, () and quotes.
std::vector<std::string> SplitTopLevel(std::string_view text, char sep) {
  std::vector<std::string> parts;
  std::string current;
  int depth = 0;
  char quote = 0;
  for (char c : text) {
    if (quote) {
      if (c == quote) quote = 0;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '[' || c == '{' || c == '(') {
      ++depth;
    } else if (c == ']' || c == '}' || c == ')') {
      --depth;
    } else if (c == sep && depth == 0) {
      parts.push_back(current);
      current.clear();
      continue;
    }
    current += c;
  }
  parts.push_back(current);
  return parts;
}

bool HasTopLevel(std::string_view text, char sep) { return SplitTopLevel(text, sep).size() > 1; }

std::string RunFileName(std::int64_t run_id) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%06lld.json", static_cast<long long>(run_id));
  return buf;
}

/// Run id of a finished run's file name ("000042.json"), or -1 for anything else (temporary
/// files of runs in flight, strays).
std::int64_t RunIdOfFile(const fs::path& path) {
  const std::string name = path.filename().string();
  if (name.size() < 6 || name.substr(name.size() - 5) != ".json") return -1;
  const std::string stem = name.substr(0, name.size() - 5);
  std::int64_t id = -1;
  const auto [end, ec] = std::from_chars(stem.data(), stem.data() + stem.size(), id);
  if (ec != std::errc() || end != stem.data() + stem.size() || stem.empty()) return -1;
  return id;
}

/// run id -> file of every finished run in DIR/runs.
std::map<std::int64_t, fs::path> FinishedRuns(const fs::path& dir) {
  std::map<std::int64_t, fs::path> runs;
  const fs::path runs_dir = dir / "runs";
  std::error_code ec;
  if (!fs::is_directory(runs_dir, ec)) return runs;
  for (const auto& entry : fs::directory_iterator(runs_dir)) {
    const std::int64_t id = RunIdOfFile(entry.path());
    if (id >= 0) runs[id] = entry.path();
  }
  return runs;
}

std::string UnitOf(const std::string& key) {
  const auto ends = [&](std::string_view s) {
    return key.size() >= s.size() && key.compare(key.size() - s.size(), s.size(), s) == 0;
  };
  if (ends("_deg")) return "deg";
  if (ends("_hz")) return "Hz";
  if (ends("_m_s")) return "m/s";
  if (ends("_rad_s")) return "rad/s";
  if (ends("_m")) return "m";
  if (ends("_s")) return "s";
  if (ends("_rad")) return "rad";
  if (ends("_kg")) return "kg";
  if (ends("_rev")) return "ticks/rev";
  return "";
}

std::string Label(const std::string& key) {
  const std::string unit = UnitOf(key);
  return unit.empty() ? key : key + " (" + unit + ")";
}

std::string FileSafe(const std::string& key) {
  std::string out;
  for (char c : key) out += std::isalnum(static_cast<unsigned char>(c)) || c == '_' ? c : '.';
  return out;
}

std::optional<double> ParseNumber(const std::string& text) {
  double v = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size() || text.empty()) return std::nullopt;
  return v;
}

struct Stats {
  std::int64_t n = 0;
  double mean = 0.0, std = 0.0, min = 0.0, max = 0.0;
};

/// Sample standard deviation (n - 1); 0 for a single value.
Stats ComputeStats(const std::vector<double>& xs) {
  Stats s;
  s.n = static_cast<std::int64_t>(xs.size());
  if (xs.empty()) return s;
  double sum = 0.0;
  for (double x : xs) sum += x;
  s.mean = sum / static_cast<double>(xs.size());
  double ss = 0.0;
  for (double x : xs) ss += (x - s.mean) * (x - s.mean);
  s.std = xs.size() > 1 ? std::sqrt(ss / static_cast<double>(xs.size() - 1)) : 0.0;
  s.min = *std::min_element(xs.begin(), xs.end());
  s.max = *std::max_element(xs.begin(), xs.end());
  return s;
}

/// The first lines of a tool's log, joined into one line for a message.
std::string LogExcerpt(const fs::path& log) {
  std::ifstream in(log, std::ios::binary);
  std::string line, excerpt;
  for (int n = 0; n < 5 && std::getline(in, line); ++n) {
    if (line.empty()) continue;
    excerpt += excerpt.empty() ? "" : " | ";
    excerpt += line.substr(0, 200);
  }
  return excerpt;
}

/// Runs `gnuplot plots.gp` in dir, its output to dir/gnuplot.log (quiet unless it fails);
/// returns an empty string on success, else why not, with the start of its messages.
std::string RunGnuplot(const fs::path& dir) {
  const std::optional<std::string> gnuplot = FindOnPath("gnuplot");
  if (!gnuplot) return "gnuplot not found on PATH: plots skipped (script kept in plots/)";
  const pid_t pid = ::fork();
  if (pid < 0) return "cannot start gnuplot: plots skipped";
  if (pid == 0) {
    // Its own process group: a Ctrl-C at the terminal (meant for us) does not cut a PNG short;
    // the plots take a second or two, then the sweep returns.
    ::setpgid(0, 0);
    if (::chdir(dir.c_str()) != 0) ::_exit(127);
    const int log = ::open("gnuplot.log", O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (log < 0 || ::dup2(log, STDOUT_FILENO) < 0 || ::dup2(log, STDERR_FILENO) < 0) ::_exit(127);
    ::execl(gnuplot->c_str(), "gnuplot", "plots.gp", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return "cannot wait for gnuplot: plots may be incomplete";
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    const std::string excerpt = LogExcerpt(dir / "gnuplot.log");
    return "gnuplot failed (exit " + std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) +
           "): plots may be incomplete; see " + (dir / "gnuplot.log").string() +
           (excerpt.empty() ? "" : ": " + excerpt);
  }
  return "";
}

std::string GnuplotString(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

/// The figure columns of results.csv given the figures present in the runs.
std::vector<std::string> OrderFigures(const std::set<std::string>& present) {
  std::vector<std::string> order;
  for (const std::string& f : kLeadingFigures)
    if (present.count(f)) order.push_back(f);
  for (const std::string& f : present) {
    if (f == "pass" || kTimingFigures.count(f) ||
        std::find(order.begin(), order.end(), f) != order.end())
      continue;
    order.push_back(f);
  }
  if (present.count("pass")) order.push_back("pass");
  return order;
}

std::string WritePlots(const SweepDefinition& def, const std::vector<SweepRun>& runs,
                       const std::vector<std::map<std::string, json>>& figures,
                       const std::vector<std::string>& figure_order, const fs::path& plots_dir) {
  std::vector<std::string> plotted;
  for (const std::string& f : figure_order) {
    const bool error_figure =
        std::find(kErrorFigures.begin(), kErrorFigures.end(), f) != kErrorFigures.end();
    const bool fix_error = f.rfind("fix_", 0) == 0 && f.find("rmse") != std::string::npos;
    if (error_figure || fix_error) plotted.push_back(f);
  }
  if (plotted.empty() || def.params.empty()) return "no error figure or parameter to plot";
  std::error_code ec;
  fs::create_directories(plots_dir, ec);
  if (ec) throw SweepError(plots_dir.string() + ": cannot create directory: " + ec.message());

  std::ostringstream script;
  script << "# Generated by totalsim sweep: run `gnuplot plots.gp` in this directory.\n"
         << "set terminal pngcairo size 800,600 noenhanced\nset grid\nset key top left\n";
  for (std::size_t p = 0; p < def.params.size(); ++p) {
    const SweepParam& param = def.params[p];
    bool numeric = true;
    for (const std::string& v : param.values) numeric = numeric && ParseNumber(v).has_value();
    for (const std::string& f : plotted) {
      // Group every run by this parameter's value: the spread is over the seeds and the other
      // parameters' values.
      std::ostringstream dat;
      dat << "# " << param.key << " vs " << f << ": index value mean std n\n";
      for (std::size_t vi = 0; vi < param.values.size(); ++vi) {
        std::vector<double> xs;
        for (std::size_t r = 0; r < runs.size(); ++r) {
          if (runs[r].values[p] != param.values[vi]) continue;
          const auto it = figures[r].find(f);
          if (it != figures[r].end()) xs.push_back(ToDouble(it->second));
        }
        const Stats s = ComputeStats(xs);
        std::string value = param.values[vi];
        std::replace(value.begin(), value.end(), '"', '\'');
        if (!numeric) value = "\"" + value + "\"";
        dat << vi << " " << value << " " << FormatDouble(s.mean) << " " << FormatDouble(s.std)
            << " " << s.n << "\n";
      }
      const std::string stem = f + "_vs_" + FileSafe(param.key);
      WriteAtomically(plots_dir / (stem + ".dat"), dat.str());
      script << "\nset output " << GnuplotString(stem + ".png") << "\n"
             << "set title " << GnuplotString(f + " vs " + param.key) << "\n"
             << "set xlabel " << GnuplotString(Label(param.key)) << "\n"
             << "set ylabel " << GnuplotString(Label(f)) << "\n"
             << "set yrange [0:*]\nset offsets graph 0.05, graph 0.05, 0, 0\n";
      const std::string legend =
          GnuplotString("mean +/- std over seeds and other parameters (n = runs per point)");
      if (numeric) {
        script << "unset xtics\nset xtics\nplot " << GnuplotString(stem + ".dat")
               << " using 2:3:4 with yerrorlines pointtype 7 title " << legend << "\n";
      } else {
        script << "plot " << GnuplotString(stem + ".dat")
               << " using 1:3:4:xticlabels(2) with yerrorlines pointtype 7 title " << legend
               << "\n";
      }
    }
  }
  WriteAtomically(plots_dir / "plots.gp", script.str());
  return RunGnuplot(plots_dir);
}

void CheckRunMatches(const json& run, const SweepRun& expected, const std::string& source) {
  try {
    const auto& params = run.at("params");
    bool same = run.at("seed").get<std::uint64_t>() == expected.seed &&
                params.size() == expected.values.size();
    for (std::size_t i = 0; same && i < params.size(); ++i)
      same = params[i].at(1).get<std::string>() == expected.values[i];
    if (!same) throw SweepError(source + ": parameters or seed do not match sweep.json");
  } catch (const json::exception& e) {
    throw SweepError(source + ": malformed run file: " + e.what());
  }
}

/// Without a sweep.json, dir holds no sweep: a file there that a sweep writes (tables, plots/,
/// runs/<id>.json) is someone else's, and would be replaced. Throws SweepError naming it.
void RefuseForeignSweepFiles(const fs::path& dir) {
  std::error_code ec;
  std::vector<fs::path> found;
  for (const char* name : {"results.csv", "timing.csv", "summary.csv", "plots"})
    if (fs::exists(fs::symlink_status(dir / name, ec))) found.push_back(dir / name);
  for (const auto& [id, path] : FinishedRuns(dir)) {
    found.push_back(path);
    break;
  }
  if (found.empty()) return;
  throw SweepError("--out " + dir.string() + ": " + found.front().string() +
                   " was not written by totalsim sweep (no sweep.json in " + dir.string() +
                   ") and would be replaced: choose another --out, or move the file away");
}

SweepDefinition ReadDefinition(const fs::path& dir) {
  const fs::path path = dir / "sweep.json";
  std::error_code ec;
  if (!fs::exists(path, ec))
    throw SweepError(path.string() + ": no such file (not a sweep directory)");
  return SweepDefinition::FromJson(ReadJsonFile(path), path.string());
}

}  // namespace

SweepParam ParseSweepParam(std::string_view text) {
  const std::string where = "--param " + std::string(text);
  const std::size_t eq = text.find('=');
  if (eq == std::string_view::npos) throw SweepError(where + ": expected KEY=V1,V2,...");
  SweepParam param;
  param.key = std::string(text.substr(0, eq));
  if (param.key.empty()) throw SweepError(where + ": empty key");
  if (param.key == "seed") throw SweepError(where + ": the seed is swept with --seeds K");
  const std::string_view values = text.substr(eq + 1);
  const char sep = HasTopLevel(values, '|') ? '|' : ',';
  param.values = SplitTopLevel(values, sep);
  for (std::size_t i = 0; i < param.values.size(); ++i) {
    if (param.values[i].find_first_not_of(" \t") == std::string::npos)
      throw SweepError(where + ": value " + std::to_string(i + 1) + " is empty");
  }
  return param;
}

Shard ParseShard(std::string_view text) {
  const std::string where = "--shard " + std::string(text);
  const std::size_t slash = text.find('/');
  Shard shard;
  const auto parse = [&](std::string_view part, int& out) {
    const auto [end, ec] = std::from_chars(part.data(), part.data() + part.size(), out);
    return ec == std::errc() && end == part.data() + part.size() && !part.empty();
  };
  if (slash == std::string_view::npos || !parse(text.substr(0, slash), shard.index) ||
      !parse(text.substr(slash + 1), shard.count)) {
    throw SweepError(where + ": expected I/N, e.g. 1/4 (1-based)");
  }
  if (shard.count < 1 || shard.count > 1000000)
    throw SweepError(where + ": N must be in [1, 1000000]");
  if (shard.index < 1 || shard.index > shard.count)
    throw SweepError(where + ": I must be in [1, " + std::to_string(shard.count) +
                     "] (shards are 1-based)");
  return shard;
}

std::int64_t SweepDefinition::CombinationCount() const {
  std::int64_t n = 1;
  for (const SweepParam& p : params) n *= static_cast<std::int64_t>(p.values.size());
  return n;
}

json SweepDefinition::ToJson() const {
  json j_params = json::array();
  for (const SweepParam& p : params) j_params.push_back({{"key", p.key}, {"values", p.values}});
  return {{"format", "totalsim-sweep 1"},
          {"scenario_file", scenario_file},
          {"scenario_fnv1a64", scenario_hash},
          {"sets", sets},
          {"params", j_params},
          {"seeds", seeds},
          {"base_seed", base_seed},
          {"runs", RunCount()}};
}

SweepDefinition SweepDefinition::FromJson(const json& j, const std::string& source) {
  try {
    SweepDefinition d;
    d.scenario_file = j.at("scenario_file").get<std::string>();
    d.scenario_hash = j.at("scenario_fnv1a64").get<std::string>();
    d.sets = j.at("sets").get<std::vector<std::string>>();
    for (const json& p : j.at("params")) {
      d.params.push_back(
          {p.at("key").get<std::string>(), p.at("values").get<std::vector<std::string>>()});
    }
    d.seeds = j.at("seeds").get<int>();
    d.base_seed = j.at("base_seed").get<std::uint64_t>();
    return d;
  } catch (const json::exception& e) {
    throw SweepError(source + ": not a sweep definition: " + e.what());
  }
}

bool SweepDefinition::SameSweep(const SweepDefinition& o) const {
  if (scenario_hash != o.scenario_hash || sets != o.sets || seeds != o.seeds ||
      base_seed != o.base_seed || params.size() != o.params.size())
    return false;
  for (std::size_t i = 0; i < params.size(); ++i) {
    if (params[i].key != o.params[i].key || params[i].values != o.params[i].values) return false;
  }
  return true;
}

std::vector<SweepRun> EnumerateRuns(const SweepDefinition& d) {
  std::vector<SweepRun> runs;
  const std::int64_t combos = d.CombinationCount();
  runs.reserve(static_cast<std::size_t>(combos * d.seeds));
  for (std::int64_t c = 0; c < combos; ++c) {
    std::vector<std::string> values(d.params.size());
    std::int64_t rest = c;
    for (std::size_t p = d.params.size(); p-- > 0;) {
      const auto n = static_cast<std::int64_t>(d.params[p].values.size());
      values[p] = d.params[p].values[static_cast<std::size_t>(rest % n)];
      rest /= n;
    }
    for (int s = 0; s < d.seeds; ++s) {
      runs.push_back({c * d.seeds + s, c, values, d.base_seed + static_cast<std::uint64_t>(s)});
    }
  }
  return runs;
}

std::string FormatIdRanges(const std::vector<std::int64_t>& ids) {
  std::string out;
  for (std::size_t i = 0; i < ids.size();) {
    std::size_t j = i;
    while (j + 1 < ids.size() && ids[j + 1] == ids[j] + 1) ++j;
    if (!out.empty()) out += ", ";
    out += std::to_string(ids[i]);
    if (j > i) {
      out += '-';
      out += std::to_string(ids[j]);
    }
    i = j + 1;
  }
  return out;
}

std::string WriteTables(const SweepDefinition& def, std::vector<json> run_jsons,
                        const fs::path& out_dir, bool plots) {
  const std::vector<SweepRun> runs = EnumerateRuns(def);
  std::sort(run_jsons.begin(), run_jsons.end(), [](const json& a, const json& b) {
    return a.at("run_id").get<std::int64_t>() < b.at("run_id").get<std::int64_t>();
  });
  if (run_jsons.size() != runs.size()) throw SweepError("internal: incomplete set of runs");

  std::vector<std::map<std::string, json>> figures(runs.size());
  std::vector<std::string> hashes(runs.size());
  std::set<std::string> present;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const json& summary = run_jsons[r].at("summary");
    FlattenNumbers(summary, "", figures[r]);
    for (const auto& [name, value] : figures[r]) present.insert(name);
    if (summary.contains("final_state_hash") && summary["final_state_hash"].is_string())
      hashes[r] = summary["final_state_hash"].get<std::string>();
  }
  const std::vector<std::string> order = OrderFigures(present);

  std::ostringstream results;
  std::ostringstream timing;
  results << "run_id";
  for (const SweepParam& p : def.params) results << "," << CsvCell(p.key);
  results << ",seed";
  for (const std::string& f : order) results << "," << f;
  results << ",final_state_hash\n";
  timing << "run_id,wall_time_s,real_time_factor\n";
  for (std::size_t r = 0; r < runs.size(); ++r) {
    results << runs[r].run_id;
    for (const std::string& v : runs[r].values) results << "," << CsvCell(v);
    results << "," << runs[r].seed;
    for (const std::string& f : order) {
      const auto it = figures[r].find(f);
      results << "," << (it == figures[r].end() ? "" : NumberCell(it->second));
    }
    results << "," << hashes[r] << "\n";
    timing << runs[r].run_id;
    for (const char* f : {"wall_time_s", "real_time_factor"}) {
      const auto it = figures[r].find(f);
      timing << "," << (it == figures[r].end() ? "" : NumberCell(it->second));
    }
    timing << "\n";
  }

  std::ostringstream summary;
  for (const SweepParam& p : def.params) summary << CsvCell(p.key) << ",";
  summary << "n";
  for (const std::string& f : order)
    summary << "," << f << "_mean," << f << "_std," << f << "_min," << f << "_max";
  summary << "\n";
  for (std::size_t first = 0; first < runs.size(); first += static_cast<std::size_t>(def.seeds)) {
    for (const std::string& v : runs[first].values) summary << CsvCell(v) << ",";
    summary << def.seeds;
    for (const std::string& f : order) {
      std::vector<double> xs;
      for (std::size_t r = first; r < first + static_cast<std::size_t>(def.seeds); ++r) {
        const auto it = figures[r].find(f);
        if (it != figures[r].end()) xs.push_back(ToDouble(it->second));
      }
      if (xs.empty()) {
        summary << ",,,,";
        continue;
      }
      const Stats s = ComputeStats(xs);
      summary << "," << FormatDouble(s.mean) << "," << FormatDouble(s.std) << ","
              << FormatDouble(s.min) << "," << FormatDouble(s.max);
    }
    summary << "\n";
  }

  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw SweepError(out_dir.string() + ": cannot create directory: " + ec.message());
  WriteAtomically(out_dir / "results.csv", results.str());
  WriteAtomically(out_dir / "timing.csv", timing.str());
  WriteAtomically(out_dir / "summary.csv", summary.str());
  if (!plots) return "plots not requested";
  return WritePlots(def, runs, figures, order, out_dir / "plots");
}

SweepResult RunSweep(const SweepOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  if (options.seeds < 1)
    throw SweepError("--seeds " + std::to_string(options.seeds) + ": must be >= 1");
  std::set<std::string> keys;
  for (const SweepParam& p : options.params) {
    if (!keys.insert(p.key).second) throw SweepError("--param " + p.key + ": given twice");
  }

  SweepDefinition def;
  def.scenario_file = options.scenario_file.string();
  const std::string yaml = ReadFileOrThrow(options.scenario_file);
  def.scenario_hash = Hex64(Fnv1a64(yaml));
  def.sets = options.sets;
  def.params = options.params;
  def.seeds = options.seeds;

  // Validate every combination before any run.
  std::vector<Override> base_overrides;
  for (const std::string& s : options.sets) {
    try {
      base_overrides.push_back(ParseOverride(s));
    } catch (const ScenarioError& e) {
      throw SweepError("--set " + s + ": " + e.what());
    }
  }
  Scenario base;
  try {
    base = LoadScenarioString(yaml, def.scenario_file, base_overrides, {.render = false});
  } catch (const ScenarioError& e) {
    throw SweepError(e.what());
  }
  def.base_seed = base.seed;
  // Each parameter value on its own first, so a bad value is named even when it is only
  // invalid in combination with nothing else.
  for (const SweepParam& p : def.params) {
    for (const std::string& v : p.values) {
      std::vector<Override> overrides = base_overrides;
      overrides.push_back({p.key, v});
      try {
        LoadScenarioString(yaml, def.scenario_file, overrides, {.render = false});
      } catch (const ScenarioError& e) {
        throw SweepError("--param " + p.key + "=" + v + ": " + e.what());
      }
    }
  }
  const std::vector<SweepRun> runs = EnumerateRuns(def);
  std::vector<Scenario> scenarios(static_cast<std::size_t>(def.CombinationCount()));
  for (std::size_t c = 0; c < scenarios.size(); ++c) {
    const SweepRun& run = runs[c * static_cast<std::size_t>(def.seeds)];
    std::vector<Override> overrides = base_overrides;
    std::string combination;
    for (std::size_t p = 0; p < def.params.size(); ++p) {
      overrides.push_back({def.params[p].key, run.values[p]});
      combination += " --param " + def.params[p].key + "=" + run.values[p];
    }
    try {
      scenarios[c] = LoadScenarioString(yaml, def.scenario_file, overrides, {.render = false});
    } catch (const ScenarioError& e) {
      throw SweepError("combination" + combination + ": " + e.what());
    }
  }

  // The sweep directory: a new one, or the same sweep resumed. Checked writable before any run,
  // and cleared of the temporary files of a killed sweep.
  const fs::path& dir = options.out_dir;
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw SweepError("--out " + dir.string() + ": exists and is not a directory");
  fs::create_directories(dir / "runs", ec);
  if (ec)
    throw SweepError("--out " + dir.string() + ": cannot create " + (dir / "runs").string() +
                     ": " + ec.message());
  for (const fs::path& d : {dir, dir / "runs", dir / "plots"}) {
    RemoveStaleTemporaries(d);
    if (d.filename() == "plots") continue;
    try {
      AtomicFile probe(d / "write-probe");  // removed again by its destructor
    } catch (const OutputError& e) {
      throw SweepError("--out " + dir.string() + ": not writable: " + e.what());
    }
  }
  const fs::path def_path = dir / "sweep.json";
  if (fs::exists(def_path)) {
    const SweepDefinition old = ReadDefinition(dir);
    if (!old.SameSweep(def)) {
      if (!options.force) {
        throw SweepError(dir.string() +
                         " holds a different sweep (sweep.json: scenario, --set, --param or "
                         "--seeds differ); use another --out or --force to replace it");
      }
      for (const auto& [id, path] : FinishedRuns(dir)) fs::remove(path, ec);
      for (const char* name : {"results.csv", "timing.csv", "summary.csv"})
        fs::remove(dir / name, ec);
      fs::remove_all(dir / "plots", ec);
      WriteAtomically(def_path, def.ToJson().dump(2) + "\n");
    }
  } else {
    RefuseForeignSweepFiles(dir);
    WriteAtomically(def_path, def.ToJson().dump(2) + "\n");
  }

  SweepResult result;
  result.total = def.RunCount();
  const std::map<std::int64_t, fs::path> finished = FinishedRuns(dir);
  std::vector<const SweepRun*> todo;
  for (const SweepRun& run : runs) {
    if (options.shard && !options.shard->Owns(run.run_id)) continue;
    ++result.owned;
    const auto found = finished.find(run.run_id);
    bool done_before = found != finished.end();
    if (done_before) {
      // Written atomically, so damage came from outside (a full disk's empty file, an edit):
      // such a run is unfinished and runs again, its file then replaced.
      const json j = json::parse(ReadFileOrThrow(found->second), nullptr, false);
      if (j.is_discarded() || !j.is_object() || !j.contains("summary")) {
        done_before = false;
        result.notes.push_back(found->second.string() +
                               " is empty or damaged (not a finished run's JSON): run " +
                               std::to_string(run.run_id) + " runs again");
      }
    }
    if (done_before) {
      ++result.skipped;
    } else {
      todo.push_back(&run);
    }
  }

  // A pool of threads, each running whole runs single-threaded (RunScenario keeps no global
  // state; every run owns its Bullet world).
  std::atomic<std::size_t> next{0};
  std::mutex mutex;
  std::exception_ptr failure;
  std::int64_t done = 0;
  const auto worker = [&] {
    for (;;) {
      if (options.stop && options.stop->load()) return;
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (failure) return;
      }
      const std::size_t i = next.fetch_add(1);
      if (i >= todo.size()) return;
      const SweepRun& run = *todo[i];
      try {
        Scenario scenario = scenarios[static_cast<std::size_t>(run.combination)];
        scenario.seed = run.seed;
        RunOptions run_options;
        run_options.scenario_file = def.scenario_file;
        const RunSummary summary = RunScenario(scenario, run_options);
        json params = json::array();
        for (std::size_t p = 0; p < def.params.size(); ++p)
          params.push_back({def.params[p].key, run.values[p]});
        const json j = {{"run_id", run.run_id},
                        {"params", params},
                        {"seed", run.seed},
                        {"summary", summary.ToJson()}};
        WriteAtomically(dir / "runs" / RunFileName(run.run_id), j.dump(2) + "\n");
        std::lock_guard<std::mutex> lock(mutex);
        ++done;
        if (options.on_run_done) {
          options.on_run_done(
              {run.run_id, done, static_cast<std::int64_t>(todo.size()), summary.pass});
        }
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!failure) failure = std::current_exception();
        return;
      }
    }
  };
  unsigned jobs = options.jobs > 0 ? static_cast<unsigned>(options.jobs)
                                   : std::max(1u, std::thread::hardware_concurrency());
  jobs = static_cast<unsigned>(std::min<std::size_t>(jobs, std::max<std::size_t>(todo.size(), 1)));
  std::vector<std::thread> threads;
  for (unsigned t = 0; t < jobs; ++t) threads.emplace_back(worker);
  for (std::thread& t : threads) t.join();
  const std::string kept_note = [&] {
    return std::to_string(result.skipped + done) + " of " + std::to_string(result.owned) +
           " runs are finished and kept in " + (dir / "runs").string() +
           "; fix the cause and run the same command again to resume";
  }();
  if (failure) {
    try {
      std::rethrow_exception(failure);
    } catch (const std::exception& e) {
      throw SweepError(std::string(e.what()) + " (" + kept_note + ")");
    }
  }
  result.ran = done;
  result.interrupted = result.skipped + result.ran < result.owned ||
                       (options.stop != nullptr && options.stop->load());

  if (!options.shard && !result.interrupted) {
    std::vector<json> run_jsons;
    for (const auto& [id, path] : FinishedRuns(dir)) {
      if (id >= result.total) continue;
      json j = ReadJsonFile(path);
      CheckRunMatches(j, runs[static_cast<std::size_t>(id)], path.string());
      run_jsons.push_back(std::move(j));
    }
    if (static_cast<std::int64_t>(run_jsons.size()) == result.total) {
      try {
        result.plot_note = WriteTables(def, std::move(run_jsons), dir, options.plots);
      } catch (const OutputError& e) {
        throw SweepError(std::string(e.what()) + " (" + kept_note + ")");
      }
      result.tables_written = true;
    }
  }
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

MergeResult MergeSweeps(const std::vector<fs::path>& dirs, const fs::path& out_dir, bool plots) {
  if (dirs.empty()) throw SweepError("merge: no sweep directory given");
  // The same directory named twice (shards sharing one DIR) is read once.
  std::vector<fs::path> unique_dirs;
  std::set<fs::path> seen;
  for (const fs::path& d : dirs) {
    std::error_code ec;
    const fs::path canonical = fs::weakly_canonical(d, ec);
    if (seen.insert(ec ? d : canonical).second) unique_dirs.push_back(d);
  }
  const SweepDefinition def = ReadDefinition(unique_dirs.front());
  for (std::size_t i = 1; i < unique_dirs.size(); ++i) {
    if (!ReadDefinition(unique_dirs[i]).SameSweep(def)) {
      throw SweepError((unique_dirs[i] / "sweep.json").string() +
                       " describes a different sweep than " +
                       (unique_dirs.front() / "sweep.json").string());
    }
  }
  const std::vector<SweepRun> runs = EnumerateRuns(def);
  std::map<std::int64_t, fs::path> all;
  for (const fs::path& d : unique_dirs) {
    for (const auto& [id, path] : FinishedRuns(d)) {
      if (id >= def.RunCount())
        throw SweepError(path.string() + ": run id beyond the sweep's " +
                         std::to_string(def.RunCount()) + " runs");
      const auto [it, inserted] = all.emplace(id, path);
      if (!inserted) {
        throw SweepError("run " + std::to_string(id) + " appears twice: " + it->second.string() +
                         " and " + path.string());
      }
    }
  }
  MergeResult result;
  result.total = def.RunCount();
  result.found = static_cast<std::int64_t>(all.size());
  for (std::int64_t id = 0; id < result.total; ++id)
    if (!all.count(id)) result.missing.push_back(id);
  if (!result.missing.empty()) return result;

  std::vector<json> run_jsons;
  for (const auto& [id, path] : all) {
    json j;
    try {
      j = ReadJsonFile(path);
    } catch (const SweepError& e) {
      throw SweepError(std::string(e.what()) +
                       "; run the sweep command of its shard again: it re-runs a damaged run");
    }
    CheckRunMatches(j, runs[static_cast<std::size_t>(id)], path.string());
    run_jsons.push_back(std::move(j));
  }
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw SweepError(out_dir.string() + ": cannot create directory: " + ec.message());
  const fs::path out_def = out_dir / "sweep.json";
  if (fs::exists(out_def)) {
    if (!ReadDefinition(out_dir).SameSweep(def))
      throw SweepError(out_def.string() + " describes a different sweep than the inputs");
  } else {
    RefuseForeignSweepFiles(out_dir);
    WriteAtomically(out_def, def.ToJson().dump(2) + "\n");
  }
  result.plot_note = WriteTables(def, std::move(run_jsons), out_dir, plots);
  return result;
}

}  // namespace totalsim::scenarios
