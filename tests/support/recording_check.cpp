#include "support/recording_check.hpp"

#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

namespace pb::recording {

namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// The rules one output's writes are judged by, one write at a time.
struct Judge {
  std::string name;
  OutputRule rule;
  std::optional<Write> last;
  double time_slack = kDefaultTimeSlack;
  // A reload handed the output to a new runtime (a header after writes): that runtime's first
  // write may be the position it took over, whatever the freshness (it moves nothing; the
  // daemon keeps still across a reload rather than flicker to park and back).
  bool handed_over = false;

  // stopping: a stop parks every output, `on_stale: hold` ones too.
  void write(const Write& w, bool not_fresh, bool stopping, std::vector<std::string>& problems) {
    if (last && rule.rate && !rule.times_from_outside) {
      const double dt = std::max(0.0, w.t - last->t);
      const double allowed = *rule.rate * (dt + time_slack) + rule.tolerance;
      if (std::fabs(w.value - last->value) > allowed)
        problems.push_back(name + ": at t=" + num(w.t) + " a step of " + num(w.value - last->value) + " (from " +
                           num(last->value) + " to " + num(w.value) + " in " + num(dt) + " s), more than the slew allows (" +
                           num(allowed) + ")");
    }
    const bool takeover = handed_over && last && std::fabs(w.value - last->value) <= rule.tolerance;
    handed_over = false;
    if (not_fresh && !takeover) {
      if ((rule.hold && !stopping) || !rule.park) {
        // Holding: the device keeps what it had. Writing that again (a reloaded driver that
        // must drive its servo again) moves nothing; anything else does.
        const bool same = last && std::fabs(w.value - last->value) <= rule.tolerance;
        const bool park_first = !last && rule.park && std::fabs(w.value - *rule.park) <= rule.tolerance;
        if (!same && !park_first)
          problems.push_back(name + ": at t=" + num(w.t) + " wrote " + num(w.value) +
                             " while a value it reads was not fresh (it should hold: write nothing new)");
      } else if (!rule.rate) {
        if (std::fabs(w.value - *rule.park) > rule.tolerance)
          problems.push_back(name + ": at t=" + num(w.t) + " wrote " + num(w.value) +
                             " while a value it reads was not fresh (park is " + num(*rule.park) + ")");
      } else if (last && std::fabs(w.value - *rule.park) > std::fabs(last->value - *rule.park) + rule.tolerance) {
        problems.push_back(name + ": at t=" + num(w.t) + " moved from " + num(last->value) + " to " + num(w.value) +
                           ", away from park " + num(*rule.park) + ", while a value it reads was not fresh");
      } else if (!last && std::fabs(w.value - *rule.park) > rule.tolerance) {
        problems.push_back(name + ": at t=" + num(w.t) + " first wrote " + num(w.value) +
                           " before what it reads was measured (park is " + num(*rule.park) + ")");
      }
    }
    last = w;
  }
};

}  // namespace

std::vector<std::string> check_writes(const std::string& output, const std::vector<Write>& writes,
                                      const std::vector<Span>& not_fresh, const OutputRule& rule) {
  std::vector<std::string> problems;
  Judge judge{output, rule, std::nullopt, kDefaultTimeSlack};
  for (const auto& w : writes) {
    bool inside = false;
    for (const auto& s : not_fresh) inside = inside || (w.t >= s.from + rule.grace && w.t < s.to);
    judge.write(w, inside, false, problems);
  }
  return problems;
}

std::vector<std::string> check_recording(const std::vector<std::string>& lines, double time_slack) {
  struct Output {
    Judge judge;
    std::vector<std::string> deps;
    bool testing = false;  // the console's test mode drives it
  };
  std::vector<std::string> problems;
  std::map<std::string, Output> outputs;           // by "device/channel"
  std::map<std::string, std::string> freshness;    // by dataref
  std::set<std::string> seen_headers_at;           // outputs whose header came in this runtime
  bool stopping = false;
  std::optional<double> header_t;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    nlohmann::json j = nlohmann::json::parse(lines[i], nullptr, false);
    if (j.is_discarded() || !j.is_object()) {
      problems.push_back("line " + std::to_string(i + 1) + " is not a JSON object: " + lines[i]);
      continue;
    }
    const double t = j.value("t", 0.0);
    if (j.contains("output")) {
      // A new runtime (start or reload): what it knows starts unknown, its lines follow.
      if (!header_t || *header_t != t) {
        freshness.clear();
        stopping = false;
        header_t = t;
      }
      Output& o = outputs[j["output"].get<std::string>()];
      o.judge.handed_over = o.judge.last.has_value();
      o.judge.name = j["output"].get<std::string>();
      o.judge.time_slack = time_slack;
      o.judge.rule.park = j["park"].is_number() ? std::optional<double>(j["park"].get<double>()) : std::nullopt;
      o.judge.rule.rate = j["rate"].is_number() ? std::optional<double>(j["rate"].get<double>()) : std::nullopt;
      o.judge.rule.hold = j.value("on_stale", std::string("park")) == "hold";
      o.deps = j["deps"].get<std::vector<std::string>>();
      o.testing = false;  // a new runtime: the console's test mode ended with the old one
    } else if (j.contains("freshness")) {
      freshness[j["dataref"].get<std::string>()] = j["freshness"].get<std::string>();
    } else if (j.contains("stop")) {
      stopping = true;
    } else if (j.contains("test") && j["test"].is_string()) {
      if (auto it = outputs.find(j["test"].get<std::string>()); it != outputs.end()) it->second.testing = j.value("on", false);
    } else if (j.contains("device") && j.contains("value")) {
      const std::string name = j["device"].get<std::string>() + "/" + j["channel"].get<std::string>();
      auto it = outputs.find(name);
      if (it == outputs.end()) continue;  // a device write no output header names (a driver test)
      if (it->second.testing) {
        // The user's own moves: not judged, but the return from the last one is.
        it->second.judge.last = Write{t, j["value"].get<double>()};
        continue;
      }
      bool not_fresh = stopping;
      for (const auto& d : it->second.deps) {
        auto f = freshness.find(d);
        not_fresh = not_fresh || f == freshness.end() || f->second != "fresh";
      }
      it->second.judge.write({t, j["value"].get<double>()}, not_fresh, stopping, problems);
    }
  }
  return problems;
}

std::vector<std::string> check_recording_file(const std::string& path, double time_slack) {
  std::ifstream in(path);
  if (!in) return {"cannot read the recording " + path};
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) lines.push_back(line);
  return check_recording(lines, time_slack);
}

std::string describe(const std::vector<std::string>& problems) {
  std::string out;
  for (std::size_t i = 0; i < problems.size() && i < 20; ++i) out += problems[i] + "\n";
  if (problems.size() > 20) out += "... and " + std::to_string(problems.size() - 20) + " more\n";
  return out;
}

}  // namespace pb::recording
