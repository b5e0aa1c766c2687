// A plugin that claims another controller API version: crawlbench must refuse it before
// calling anything else (tests/hosting/plugin_controller_test.cpp).
extern "C" __attribute__((visibility("default"))) int crawlbench_controller_api_version(void) {
  return 99;
}
