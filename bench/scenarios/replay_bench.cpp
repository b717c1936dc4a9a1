// Replay against simulation, in one process (no start-up, no files): what `totalsim localize`
// and a sweep by replay cost beside the run they replay, and how far the log parser is from a
// plain C reading of the same text.
//
//   BM_Run60s            the default scenario (scenarios/square_loop.yaml, 60 s), recording its
//                        measurement log in memory: the anchor, the simulation a replay saves;
//   BM_ReplayInMemory    one replay of that log with the run's truth at every step (what each
//                        point of a sweep by replay costs);
//   BM_ParseLog          the log's setup.yaml, wheels.csv and bearings.csv texts parsed and
//                        checked (ParseMeasurementLog: what `localize` reads before replaying);
//   BM_ParseLogPlainC    the same two CSV texts read by a plain C loop (strtod for every field,
//                        no check, no message): the anchor of a text reader.
//
//   build/release/bench/scenarios/bench_replay --benchmark_repetitions=5
//       --benchmark_report_aggregates_only=true
//
// Divide the medians by BM_Run60s's for the ratios the README quotes.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "run/measurement_log.hpp"
#include "run/replay.hpp"
#include "run/runner.hpp"
#include "scenarios/scenario_loader.hpp"

namespace {

namespace sc = totalsim::scenarios;

sc::Scenario DefaultScenario() {
  return sc::LoadScenarioFile(std::filesystem::path(TOTALSIM_SOURCE_DIR) /
                              "scenarios/square_loop.yaml");
}

/// The truth of every control step, as a sweep by replay records it.
class TruthRecorder final : public sc::RunObserver {
 public:
  void OnStart(sc::RunState& state) override { Record(state); }
  void OnStep(sc::RunState& state) override { Record(state); }
  std::vector<sc::TruthSample> truth;

 private:
  void Record(const sc::RunState& state) { truth.push_back({state.t_s, state.X_WB_true, true}); }
};

/// One recorded run of the default scenario and its log as the files' texts.
struct Recorded {
  sc::Scenario scenario = DefaultScenario();
  sc::MeasurementLog log;
  std::vector<sc::TruthSample> truth;
  std::string setup_yaml, wheels_csv, bearings_csv;

  Recorded() {
    TruthRecorder recorder;
    sc::RunOptions options;
    options.measurement_log = &log;
    options.observers = {&recorder};
    sc::RunScenario(scenario, options);
    truth = std::move(recorder.truth);
    setup_yaml = sc::MeasurementSetupYaml(scenario);
    wheels_csv = sc::WheelsCsvHeader();
    for (const sc::WheelsRow& row : log.wheels)
      wheels_csv += sc::WheelsCsvRow(row, scenario.robot.encoder_counter_bits);
    bearings_csv = sc::BearingsCsvHeader();
    for (const sc::BearingRow& row : log.bearings) bearings_csv += sc::BearingsCsvRow(row);
  }
};

const Recorded& TheRecording() {
  static const Recorded recorded;
  return recorded;
}

void BM_Run60s(benchmark::State& state) {
  const sc::Scenario scenario = DefaultScenario();
  for (auto _ : state) {
    sc::MeasurementLog log;
    sc::RunOptions options;
    options.measurement_log = &log;
    const sc::RunSummary summary = sc::RunScenario(scenario, options);
    benchmark::DoNotOptimize(summary.final_state_hash);
  }
}
BENCHMARK(BM_Run60s)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

void BM_ReplayInMemory(benchmark::State& state) {
  const Recorded& r = TheRecording();
  for (auto _ : state) {
    sc::LogReplay replay(r.log, r.scenario, r.truth);
    replay.Run();
    benchmark::DoNotOptimize(replay.rows_out());
  }
  state.counters["wheel_rows"] = static_cast<double>(r.log.wheels.size());
}
BENCHMARK(BM_ReplayInMemory)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_ParseLog(benchmark::State& state) {
  const Recorded& r = TheRecording();
  for (auto _ : state) {
    const sc::MeasurementLog log = sc::ParseMeasurementLog(
        r.setup_yaml, r.wheels_csv, r.bearings_csv, "setup.yaml", "wheels.csv", "bearings.csv");
    benchmark::DoNotOptimize(log.wheels.back().left_ticks);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(r.wheels_csv.size() + r.bearings_csv.size()));
}
BENCHMARK(BM_ParseLog)->Unit(benchmark::kMillisecond)->UseRealTime();

/// Reads every row of a CSV text with a header: as many numbers a row as the header has
/// names, strtod for all of them.
std::size_t PlainCRows(const char* p, std::vector<double>& out) {
  int fields = 1;
  for (; *p != '\0' && *p != '\n'; ++p) fields += *p == ',';  // the header
  std::size_t rows = 0;
  while (*p == '\n') {
    ++p;
    if (*p == '\0') break;
    for (int f = 0; f < fields; ++f) {
      char* end = nullptr;
      out.push_back(std::strtod(p, &end));
      p = *end == ',' ? end + 1 : end;
    }
    ++rows;
  }
  return rows;
}

void BM_ParseLogPlainC(benchmark::State& state) {
  const Recorded& r = TheRecording();
  std::vector<double> values;
  for (auto _ : state) {
    values.clear();
    std::size_t rows = PlainCRows(r.wheels_csv.c_str(), values);
    rows += PlainCRows(r.bearings_csv.c_str(), values);
    benchmark::DoNotOptimize(rows);
    benchmark::DoNotOptimize(values.data());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(r.wheels_csv.size() + r.bearings_csv.size()));
}
BENCHMARK(BM_ParseLogPlainC)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
