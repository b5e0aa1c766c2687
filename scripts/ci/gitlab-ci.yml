# Example GitLab CI job of a controller repository that gates on crawlbench; merge it into
# .gitlab-ci.yml there. Same layout as github-actions.yml: suites/regression.yaml with the
# `gate:` rules, baseline/regression.json committed. GitLab shows junit.xml in the merge
# request's test report; the history is kept in the job cache. ADAPT marks what to change.
crawlbench-gate:
  image: debian:12
  stage: test
  variables:
    CRAWLBENCH_REPOSITORY: https://gitlab.example.com/your-group/crawlbench.git  # ADAPT
    CRAWLBENCH_REF: main                                                         # ADAPT: pin
  cache:
    key: crawlbench-history-$CI_COMMIT_REF_SLUG
    paths: [history.sqlite]
    when: always
  script:
    - apt-get update -q && apt-get install -y -q --no-install-recommends git ca-certificates
    - git clone --depth 1 --branch "$CRAWLBENCH_REF" "$CRAWLBENCH_REPOSITORY" crawlbench
    - bash crawlbench/scripts/install-deps.sh
    - cmake -S crawlbench -B crawlbench/build -DCMAKE_BUILD_TYPE=Release
      -DCRAWLBENCH_BUILD_TESTS=OFF -DCRAWLBENCH_BUILD_BENCHMARKS=OFF
    - cmake --build crawlbench/build -j"$(nproc)" && cmake --install crawlbench/build
    - crawlbench run suites/regression.yaml -o results -q --db history.sqlite
    # Exit 1 (a rule failed, or a significant regression) fails the job.
    - crawlbench gate results --baseline baseline/regression.json --db history.sqlite
      --markdown results/gate.md
  artifacts:
    when: always
    paths: [results/]
    reports:
      junit: results/junit.xml
