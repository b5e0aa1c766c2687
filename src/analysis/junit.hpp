#pragma once
/// The gate's report as JUnit XML (junit.xml), the format the test reporters of GitLab,
/// Jenkins and GitHub read: one <testsuite> per run, one <testcase> per scenario; a scenario
/// with a failed check carries one <failure> naming the rules, with every failed check's
/// numbers in its text. Element reference: src/analysis/README.md, "junit.xml".

#include <string>

#include "analysis/gate.hpp"

namespace crawlbench::analysis {

/// The junit.xml text of a gate report on `candidate` (whose wall times and context it uses).
std::string junit_xml(const GateReport& report, const GateRun& candidate);

}  // namespace crawlbench::analysis
