# Significance tests on hand-computed values; the gate, junit.xml (schema and a JUnit
# consumer: xmllint and python3-junitparser) and the SQLite history on synthetic runs.
crawlbench_test(significance_test SOURCES significance_test.cpp DEPS crawlbench::analysis)
crawlbench_test(gate_test LABEL integration
  SOURCES gate_test.cpp DEPS crawlbench_batch_testing crawlbench::study crawlbench::app_commands)
# The threshold search on synthetic trials with a known success curve (issue 21's coverage).
crawlbench_test(success_curve_test SOURCES success_curve_test.cpp DEPS crawlbench::analysis)
# The summary's by-parameter bins and fitted success curves.
crawlbench_test(aggregate_test SOURCES aggregate_test.cpp DEPS crawlbench::analysis)
# Failure signatures and their groups.
crawlbench_test(failures_test SOURCES failures_test.cpp DEPS crawlbench::analysis)
