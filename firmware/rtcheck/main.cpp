// llrr-rtcheck: can this machine hold the control loop's rate? Runs the loop's own pacing
// and real-time thread with an empty cycle and reports wake-up latencies and overruns,
// judged against a board's overrun policy and stale timeout. Read firmware/rtcheck/README.md.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "firmware/config/board_config.h"
#include "firmware/loop/monotonic_clock.h"
#include "firmware/rtcheck/rt_check.h"
#include "sim/cli/checks.h"

namespace {

constexpr int kPass = 0, kBadArguments = 1, kFail = 2, kError = 3;

// Latency histogram buckets for the report, upper edges in us (the last one open).
constexpr long long kEdgesUs[] = {10, 20, 50, 100, 200, 500, 1000, 2000, 5000, 10000, 20000};

double us(llrr::hal::TimeNs ns) { return static_cast<double>(ns) * 1e-3; }

nlohmann::json to_json(const llrr::firmware::RtCheckOptions& o, const llrr::firmware::RtCheckResult& r,
                       const std::string& board) {
  using nlohmann::json;
  const auto& h = r.latency;
  json buckets = json::array();
  std::uint64_t below_prev = 0;
  for (long long e : kEdgesUs) {
    const std::uint64_t below = h.count_below(e * 1000);
    buckets.push_back({{"below_us", e}, {"count", below - below_prev}});
    below_prev = below;
  }
  buckets.push_back({{"below_us", nullptr}, {"count", h.count() - below_prev}});
  return {{"rate_hz", o.rate_hz},
          {"duration_s", o.duration_s},
          {"cpu", o.cpu},
          {"priority", o.priority},
          {"board", board},
          {"policy", {{"max_consecutive_overruns", o.max_consecutive_overruns}, {"stale_timeout_ms", o.stale_timeout_ms}}},
          {"realtime",
           {{"fifo", r.realtime.fifo},
            {"memory_locked", r.realtime.memory_locked},
            {"pinned", r.realtime.pinned},
            {"warning", r.realtime.warning}}},
          {"cycles", r.cycles},
          {"latency_us",
           {{"p50", us(h.percentile(0.5))},
            {"p99", us(h.percentile(0.99))},
            {"p999", us(h.percentile(0.999))},
            {"max", us(h.max())}}},
          {"histogram", buckets},
          {"overruns", r.overruns},
          {"missed_periods", r.missed_periods},
          {"longest_overrun_run", r.longest_overrun_run},
          {"pass", r.pass},
          {"reason", r.reason}};
}

void print_text(const nlohmann::json& j) {
  const auto& l = j["latency_us"];
  std::printf("llrr-rtcheck: %.0f Hz for %.1f s, priority %d, cpu %d: %llu cycles\n", j["rate_hz"].get<double>(),
              j["duration_s"].get<double>(), j["priority"].get<int>(), j["cpu"].get<int>(),
              j["cycles"].get<unsigned long long>());
  const auto& rt = j["realtime"];
  std::printf("  real-time setup: SCHED_FIFO %s, memory locked %s, pinned %s\n", rt["fifo"].get<bool>() ? "yes" : "no",
              rt["memory_locked"].get<bool>() ? "yes" : "no", rt["pinned"].get<bool>() ? "yes" : "no");
  if (!rt["warning"].get<std::string>().empty()) std::printf("  warning: %s\n", rt["warning"].get<std::string>().c_str());
  std::printf("  wake-up latency: p50 %.0f us, p99 %.0f us, p99.9 %.0f us, max %.0f us\n", l["p50"].get<double>(),
              l["p99"].get<double>(), l["p999"].get<double>(), l["max"].get<double>());
  std::printf("  histogram (us):");
  long long lo = 0;
  for (const auto& b : j["histogram"]) {
    if (b["below_us"].is_null()) {
      std::printf(" >=%lld: %llu", lo, b["count"].get<unsigned long long>());
    } else {
      std::printf(" <%lld: %llu", b["below_us"].get<long long>(), b["count"].get<unsigned long long>());
      lo = b["below_us"].get<long long>();
    }
  }
  std::printf("\n  overruns: %llu (missed periods %llu), longest run %lld\n", j["overruns"].get<unsigned long long>(),
              j["missed_periods"].get<unsigned long long>(), j["longest_overrun_run"].get<long long>());
  const auto& p = j["policy"];
  std::printf("  %s against max_consecutive_overruns %d and stale_timeout %.3f ms%s%s\n",
              j["pass"].get<bool>() ? "PASS" : "FAIL", p["max_consecutive_overruns"].get<int>(),
              p["stale_timeout_ms"].get<double>(), j["pass"].get<bool>() ? "" : ": ",
              j["reason"].get<std::string>().c_str());
}

int run(int argc, char** argv) {
  using namespace llrr::firmware;
  CLI::App app{"llrr-rtcheck: the control loop's pacing with an empty cycle; wake-up latency and overruns"};
  app.footer(llrr::cli::exit_codes_footer({{kPass, "the machine held the rate within the board's policy"},
                                           {kBadArguments, "bad arguments or board file"},
                                           {kFail, "it did not (the reason is printed)"},
                                           {kError, "other error"}}));
  RtCheckOptions o;
  std::string board;
  bool json_out = false;
  CLI::Option* rate = app.add_option("--rate-hz", o.rate_hz, "loop rate (default: the board's, else 1000)")
                          ->check(llrr::cli::finite_in(1.0, 20000.0));
  app.add_option("--duration", o.duration_s, "seconds to run (default 10)")->check(llrr::cli::finite_in(0.01, 86400.0));
  CLI::Option* cpu = app.add_option("--cpu", o.cpu, "CPU to pin the loop thread to (-1: none; default: the board's)")
                         ->check(CLI::Range(-1, 1023));
  CLI::Option* prio = app.add_option("--priority", o.priority, "SCHED_FIFO priority, 0 = none (default: the board's, else 80)")
                          ->check(CLI::Range(0, 99));
  app.add_option("--board", board, "board file whose loop settings and overrun policy apply")->check(llrr::cli::non_empty());
  app.add_flag("--json", json_out, "print one JSON object instead of text");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return llrr::cli::exit_for(app, e, kBadArguments);
  }
  if (!board.empty()) {
    try {
      const BoardConfig b = load_board_config(board);
      if (!*rate) o.rate_hz = b.loop.rate_hz;
      if (!*cpu) o.cpu = b.loop.cpu;
      if (!*prio) o.priority = b.loop.fifo_priority;
      o.max_consecutive_overruns = b.limits.max_consecutive_overruns;
      o.stale_timeout_ms = static_cast<double>(b.limits.stale_timeout_ns) * 1e-6;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "llrr-rtcheck: %s\n", e.what());
      return kBadArguments;
    }
  }
  RtCheckResult r;
  MonotonicClock clock;
  RealtimeRequest rq;
  rq.fifo_priority = o.priority;
  rq.cpu = o.cpu;
  r.realtime = run_realtime_thread(rq, [&] { run_paced_empty_loop(o, clock, r); });
  judge_rt_check(o, r);
  const nlohmann::json j = to_json(o, r, board);
  if (json_out) {
    std::printf("%s\n", j.dump(2).c_str());
  } else {
    print_text(j);
  }
  return r.pass ? kPass : kFail;
}

}  // namespace

int main(int argc, char** argv) { return llrr::cli::run_main("llrr-rtcheck", run, argc, argv, kError); }
