# Significance tests on hand-computed values; the gate, junit.xml (schema and a JUnit
# consumer: xmllint and python3-junitparser) and the SQLite history on synthetic runs.
crawlbench_test(significance_test SOURCES significance_test.cpp DEPS crawlbench::analysis)
crawlbench_test(gate_test LABEL integration
  SOURCES gate_test.cpp DEPS crawlbench_batch_testing crawlbench::study crawlbench::app_commands)
