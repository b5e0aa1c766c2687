# Pictures, replays and reports of results folders: Embree renders of recorded trials, top-down
# height images, ffmpeg videos, the HTML report. Above the runs: it reads what a run wrote.
crawlbench_library(report
  SOURCES html_report.cpp height_image.cpp image.cpp pictures.cpp process.cpp recorded_trial.cpp
          renderer.cpp video.cpp
  DEPS crawlbench::analysis crawlbench::batch crawlbench::sensors crawlbench::terrain
       crawlbench::robot crawlbench::core embree TBB::tbb PNG::PNG nlohmann_json::nlohmann_json)
target_compile_definitions(crawlbench_report PRIVATE
  CRAWLBENCH_SOURCE_TREE="${PROJECT_SOURCE_DIR}")
