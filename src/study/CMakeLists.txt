# A run of a suite into a results folder: run.json, trials.jsonl as trials finish, --resume,
# merge of shards, the summaries at the end, progress on the terminal.
crawlbench_library(study
  SOURCES frontier.cpp progress.cpp run.cpp
  DEPS crawlbench::batch crawlbench::analysis nlohmann_json::nlohmann_json)
