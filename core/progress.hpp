#pragma once
/// Progress of long work, as an interface: libraries report through it and never write to a
/// terminal; each application decides how to show it (a bar on stderr, a Python callback, a
/// log line in a batch job).

namespace totalsim {

/// Receives progress reports. Calls come from one thread at a time (the library serializes
/// them), not necessarily the caller's; they must be quick and must not throw.
class ProgressSink {
 public:
  virtual ~ProgressSink() = default;
  /// done of total units (simulated seconds, grid points, runs...) after wall_s seconds of
  /// wall-clock time; done <= total, both >= 0.
  virtual void OnProgress(double done, double total, double wall_s) = 0;
  /// Once at the end: all done (completed) or stopped early (a stop request, an error).
  virtual void OnEnd(double done, double total, double wall_s, bool completed) {
    (void)done, (void)total, (void)wall_s, (void)completed;
  }
};

}  // namespace totalsim
