crawlbench_test(report_image_test SOURCES image_test.cpp DEPS crawlbench::report)
crawlbench_test(report_recorded_trial_test SOURCES recorded_trial_test.cpp DEPS crawlbench::report)
crawlbench_test(report_renderer_test SOURCES renderer_test.cpp DEPS crawlbench::report)
crawlbench_test(replay_report_test SOURCES replay_report_test.cpp LABEL integration
  DEPS crawlbench::report)
add_dependencies(replay_report_test crawlbench)
crawlbench_test(report_html_report_test SOURCES html_report_test.cpp
  DEPS crawlbench::report crawlbench::analysis)
crawlbench_test(report_video_test SOURCES video_test.cpp DEPS crawlbench::report)
