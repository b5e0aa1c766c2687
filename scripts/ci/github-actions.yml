# Example GitHub Actions workflow of a controller repository that gates on crawlbench; copy
# it to .github/workflows/crawlbench.yml there. The repository holds:
#   suites/regression.yaml     its suite, with the `gate:` rules (see regression_suite.yaml)
#   baseline/regression.json   the accepted baseline, written by
#                              crawlbench gate results --update-baseline baseline/regression.json
#                              on a run the team accepted, and committed
# On every pull request and push it builds crawlbench, runs the suite, gates against the
# committed baseline (paired McNemar on the same trial seeds) and, as a second opinion, against
# the last passing run in an SQLite history cached between runs; uploads junit.xml and the
# results, and writes the markdown summary into the job's summary page. Lines marked ADAPT
# are the ones to change.
name: crawlbench gate

on:
  pull_request:
  push:
    branches: [main]

jobs:
  gate:
    runs-on: ubuntu-latest
    container: debian:12        # crawlbench builds from Debian 12 packages only
    timeout-minutes: 60
    steps:
      - name: Tools the checkout needs
        run: apt-get update -q && apt-get install -y -q --no-install-recommends git ca-certificates

      - uses: actions/checkout@v4

      - name: Check out crawlbench
        uses: actions/checkout@v4
        with:
          repository: your-org/crawlbench   # ADAPT: where crawlbench lives
          ref: main                         # ADAPT: pin a tag or commit for stable baselines
          path: crawlbench

      - name: Install crawlbench's dependencies
        run: bash crawlbench/scripts/install-deps.sh

      - name: Build and install crawlbench
        run: |
          cmake -S crawlbench -B crawlbench/build -DCMAKE_BUILD_TYPE=Release \
            -DCRAWLBENCH_BUILD_TESTS=OFF -DCRAWLBENCH_BUILD_BENCHMARKS=OFF
          cmake --build crawlbench/build -j"$(nproc)"
          cmake --install crawlbench/build
          crawlbench version

      # The history: restored from the newest cache of this branch or of main, saved under a
      # new key at the end (caches are immutable), so every run appends to it.
      - name: Restore the run history
        uses: actions/cache/restore@v4
        with:
          path: history.sqlite
          key: crawlbench-history-${{ github.ref_name }}-${{ github.run_id }}
          restore-keys: |
            crawlbench-history-${{ github.ref_name }}-
            crawlbench-history-main-

      - name: Run the suite
        run: crawlbench run suites/regression.yaml -o results -q --db history.sqlite

      # Informative only: against the last passing run of the suite in the history (none on
      # a fresh cache: then only the rules are checked). Runs first, so that the decisive gate
      # below writes results/gate.md and gate.json last and sets the run's verdict in the db.
      - name: Gate against the history
        continue-on-error: true
        run: >
          crawlbench gate results --db history.sqlite --baseline-from-db
          --junit results/junit-history.xml --markdown results/gate-history.md

      # Exit 0 pass, 1 a rule failed or a significant regression, 2 bad input. The markdown
      # is appended to $GITHUB_STEP_SUMMARY (set by the runner); junit.xml goes to results/.
      - name: Gate against the committed baseline
        run: crawlbench gate results --baseline baseline/regression.json --db history.sqlite

      - name: Save the run history
        if: always()
        uses: actions/cache/save@v4
        with:
          path: history.sqlite
          key: crawlbench-history-${{ github.ref_name }}-${{ github.run_id }}

      - name: Upload junit.xml and the results
        if: always()
        uses: actions/upload-artifact@v4
        with:
          name: crawlbench-results
          path: |
            results/junit.xml
            results/junit-history.xml
            results/gate-history.md
            results/gate.md
            results/gate.json
            results/summary.md
            results/summary.json
            results/trials.jsonl
            results/run.json
            results/suite.yaml

      # To show junit.xml as test results on the pull request, add a JUnit report action of
      # your choice here with `report_paths: results/junit.xml`.
