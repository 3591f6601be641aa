// Percentiles, address checks and report formatting for the load tester.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "load.h"

namespace lipcart::client {

double Percentile(std::vector<double> samples, double p) {
  if (samples.empty()) return 0.0;
  p = std::clamp(p, 0.0, 100.0);
  const auto n = static_cast<double>(samples.size());
  auto rank = static_cast<size_t>(std::ceil(p / 100.0 * n));
  rank = std::clamp<size_t>(rank, 1, samples.size());
  std::nth_element(samples.begin(), samples.begin() + (rank - 1), samples.end());
  return samples[rank - 1];
}

bool IsLoopbackAddress(const std::string& target) {
  std::string t = target;
  if (t.rfind("unix:", 0) == 0 || t.rfind("unix-abstract:", 0) == 0) return true;
  for (const char* scheme : {"dns:///", "ipv4:", "ipv6:"}) {
    if (t.rfind(scheme, 0) == 0) t = t.substr(std::string(scheme).size());
  }
  std::string host;
  if (!t.empty() && t[0] == '[') {
    const auto close = t.find(']');
    if (close == std::string::npos) return false;
    host = t.substr(1, close - 1);
  } else if (std::count(t.begin(), t.end(), ':') > 1) {
    host = t;  // a bare IPv6 address
  } else {
    host = t.substr(0, t.find(':'));
  }
  return host == "localhost" || host.rfind("127.", 0) == 0 || host == "::1" ||
         host == "0:0:0:0:0:0:0:1";
}

std::string FormatReportTable(const LoadReport& r) {
  std::string out;
  char line[160];
  auto row = [&](const char* name, const char* fmt, double v) {
    char value[64];
    std::snprintf(value, sizeof value, fmt, v);
    std::snprintf(line, sizeof line, "%-22s %s\n", name, value);
    out += line;
  };
  row("elapsed_s", "%.2f", r.elapsed_s);
  row("concurrency", "%.0f", r.concurrency);
  row("ramp_s", "%.2f", r.ramp_s);
  row("paced", "%.0f", r.paced ? 1.0 : 0.0);
  row("calls_started", "%.0f", static_cast<double>(r.calls_started));
  row("calls_ok", "%.0f", static_cast<double>(r.calls_ok));
  row("frames", "%.0f", static_cast<double>(r.frames));
  row("frames_per_s", "%.1f", r.frames_per_s);
  row("mb_per_s", "%.2f", r.mb_per_s);
  row("ttff_p50_ms", "%.3f", r.ttff_p50_ms);
  row("ttff_p95_ms", "%.3f", r.ttff_p95_ms);
  row("ttff_p99_ms", "%.3f", r.ttff_p99_ms);
  if (r.paced) {
    row("lateness_p50_ms", "%.3f", r.lateness_p50_ms);
    row("lateness_p99_ms", "%.3f", r.lateness_p99_ms);
    row("lateness_max_ms", "%.3f", r.lateness_max_ms);
  }
  if (r.calls_cancelled > 0) row("calls_cancelled", "%.0f", static_cast<double>(r.calls_cancelled));
  if (!r.errors.empty()) {
    row("failed_p50_ms", "%.3f", r.failed_p50_ms);
    row("failed_p99_ms", "%.3f", r.failed_p99_ms);
    row("failed_max_ms", "%.3f", r.failed_max_ms);
  }
  for (const LatenessWindow& w : r.windows) {
    std::snprintf(line, sizeof line,
                  "window %8.1f s        frames %lld, lateness p50 %.3f p99 %.3f max %.3f ms\n",
                  w.start_s, static_cast<long long>(w.frames), w.p50_ms, w.p99_ms, w.max_ms);
    out += line;
  }
  if (r.errors.empty()) out += "errors                 none\n";
  for (const auto& [code, n] : r.errors) {
    std::snprintf(line, sizeof line, "errors.%-15s %lld\n", code.c_str(),
                  static_cast<long long>(n));
    out += line;
  }
  return out;
}

std::string FormatReportJson(const LoadReport& r) {
  char buf[1536];
  std::snprintf(buf, sizeof buf,
                "{\"elapsed_s\": %.3f, \"concurrency\": %d, \"ramp_s\": %.3f, \"paced\": %s, "
                "\"calls_started\": "
                "%lld, \"calls_ok\": %lld, \"chunks\": %lld, \"frames\": %lld, \"bytes\": %lld, "
                "\"frames_per_s\": %.1f, \"mb_per_s\": %.3f, \"ttff_p50_ms\": %.4f, "
                "\"ttff_p95_ms\": %.4f, \"ttff_p99_ms\": %.4f, \"lateness_p50_ms\": %.4f, "
                "\"lateness_p99_ms\": %.4f, \"lateness_max_ms\": %.4f, \"calls_cancelled\": %lld, "
                "\"failed_p50_ms\": %.4f, \"failed_p99_ms\": %.4f, \"failed_max_ms\": %.4f, "
                "\"windows\": [",
                r.elapsed_s, r.concurrency, r.ramp_s, r.paced ? "true" : "false",
                static_cast<long long>(r.calls_started), static_cast<long long>(r.calls_ok),
                static_cast<long long>(r.chunks), static_cast<long long>(r.frames),
                static_cast<long long>(r.bytes), r.frames_per_s, r.mb_per_s, r.ttff_p50_ms,
                r.ttff_p95_ms, r.ttff_p99_ms, r.lateness_p50_ms, r.lateness_p99_ms,
                r.lateness_max_ms, static_cast<long long>(r.calls_cancelled), r.failed_p50_ms,
                r.failed_p99_ms, r.failed_max_ms);
  std::string out = buf;
  // Windows before errors: scripts read errors as the last field ("errors": {...}}).
  for (size_t i = 0; i < r.windows.size(); ++i) {
    const LatenessWindow& w = r.windows[i];
    std::snprintf(buf, sizeof buf,
                  "%s{\"start_s\": %.3f, \"frames\": %lld, \"p50_ms\": %.4f, \"p99_ms\": %.4f, "
                  "\"max_ms\": %.4f}",
                  i == 0 ? "" : ", ", w.start_s, static_cast<long long>(w.frames), w.p50_ms,
                  w.p99_ms, w.max_ms);
    out += buf;
  }
  out += "], \"errors\": {";
  bool first = true;
  for (const auto& [code, n] : r.errors) {
    out += (first ? "\"" : ", \"") + code + "\": " + std::to_string(n);
    first = false;
  }
  return out + "}}\n";
}

}  // namespace lipcart::client
