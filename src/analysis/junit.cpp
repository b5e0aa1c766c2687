#include "analysis/junit.hpp"

#include <algorithm>
#include <iomanip>
#include <map>
#include <sstream>

#include "core/text.hpp"

namespace crawlbench::analysis {
namespace {

std::string seconds(double s) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(3) << (s > 0 ? s : 0.0);
  return out.str();
}

/// run.json's "2026-01-31T12:00:00Z" as the JUnit timestamp (ISO 8601 without a zone, as
/// Ant writes it); empty when absent or malformed.
std::string timestamp(const std::string& started_at) {
  if (started_at.size() < 19 || started_at[10] != 'T') return "";
  return started_at.substr(0, 19);
}

std::string attribute(const char* name, const std::string& value) {
  return std::string(" ") + name + "=\"" + core::escape_xml(value) + "\"";
}

}  // namespace

std::string junit_xml(const GateReport& report, const GateRun& candidate) {
  // Testcases: the run's scenarios (and baseline scenarios missing from it), then the globs
  // of rules that matched nothing.
  std::vector<std::string> cases = report.scenarios;
  std::map<std::string, std::vector<const GateCheck*>> checks;
  for (const GateCheck& c : report.checks) {
    if (!checks.count(c.scenario) &&
        std::find(cases.begin(), cases.end(), c.scenario) == cases.end()) {
      cases.push_back(c.scenario);
    }
    checks[c.scenario].push_back(&c);
  }
  size_t failures = 0;
  double total_time = 0.0;
  for (const std::string& name : cases) {
    for (const GateCheck* c : checks[name]) {
      if (!c->passed) {
        ++failures;
        break;
      }
    }
    if (const GateScenario* s = candidate.find(name)) total_time += s->wall_time_s;
  }
  const std::string suite = report.suite.empty() ? "crawlbench" : report.suite;
  const std::string classname = "crawlbench." + suite;
  const std::string tests = std::to_string(cases.size());
  std::ostringstream out;
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out << "<testsuites" << attribute("name", "crawlbench gate") << attribute("tests", tests)
      << attribute("failures", std::to_string(failures)) << attribute("errors", "0")
      << attribute("time", seconds(total_time)) << ">\n";
  out << "  <testsuite" << attribute("name", suite) << attribute("tests", tests)
      << attribute("failures", std::to_string(failures)) << attribute("errors", "0")
      << attribute("skipped", "0") << attribute("time", seconds(total_time));
  const std::string stamp = timestamp(candidate.context.value("started_at", ""));
  if (!stamp.empty()) out << attribute("timestamp", stamp);
  const std::string host = candidate.context.value("host", "");
  if (!host.empty()) out << attribute("hostname", host);
  out << ">\n    <properties>\n";
  auto property = [&](const char* name, const std::string& value) {
    out << "      <property" << attribute("name", name) << attribute("value", value) << "/>\n";
  };
  property("suite_hash", report.suite_hash);
  property("version", candidate.context.value("version", ""));
  property("revision", candidate.context.value("revision", ""));
  property("results", report.results);
  property("baseline", report.baseline);
  std::ostringstream confidence;
  confidence << report.confidence;
  property("confidence", confidence.str());
  property("verdict", report.passed ? "pass" : "fail");
  out << "    </properties>\n";
  for (const std::string& name : cases) {
    const GateScenario* s = candidate.find(name);
    out << "    <testcase" << attribute("name", name) << attribute("classname", classname)
        << attribute("time", seconds(s ? s->wall_time_s : 0.0)) << ">\n";
    std::string message, type, failed_text, all_text;
    for (const GateCheck* c : checks[name]) {
      const std::string line = c->rule + ": " + c->detail;
      all_text += std::string(c->passed ? "PASS " : "FAIL ") + line + "\n";
      if (c->passed) continue;
      message += (message.empty() ? "" : "; ") + line;
      type += (type.empty() ? "" : " ") + c->rule;
      failed_text += line + "\n";
    }
    if (!type.empty()) {
      out << "      <failure" << attribute("message", message) << attribute("type", type) << ">"
          << core::escape_xml(failed_text) << "</failure>\n";
    }
    if (all_text.empty()) all_text = "no check applies to this scenario\n";
    out << "      <system-out>" << core::escape_xml(all_text) << "</system-out>\n";
    out << "    </testcase>\n";
  }
  out << "  </testsuite>\n</testsuites>\n";
  return out.str();
}

}  // namespace crawlbench::analysis
