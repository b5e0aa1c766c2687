#pragma once
/// Plugin controllers: a shared library built against the public API header, loaded with
/// dlopen when a suite says `controller: {plugin: path/to/libmine.so, params: {...}}`.

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "crawlbench/controller.hpp"
#include "hosting/api_adapter.hpp"

namespace crawlbench::hosting {

/// `controller: {plugin: PATH, params: {...}}`.
struct PluginSpec {
  std::filesystem::path path;  ///< the shared library; the runner resolves it like data paths
  ControllerParams params;
  ElevationMapParams elevation_map;  ///< `elevation_map:`, for a plugin that asks for the grid
};

/// A loaded plugin library: its entry points, checked. Kept open while any of its controllers
/// lives. Thread-safe (dlopen counts references; loading the same path twice gives one copy).
class PluginLibrary {
 public:
  /// Loads `path` (RTLD_NOW | RTLD_LOCAL) and checks its API version and layout tag. Throws
  /// core::InputError naming the file: not loadable, a symbol missing, or
  /// "built against controller API version N; this crawlbench speaks version M".
  static std::shared_ptr<PluginLibrary> open(const std::filesystem::path& path);
  ~PluginLibrary();
  PluginLibrary(const PluginLibrary&) = delete;
  PluginLibrary& operator=(const PluginLibrary&) = delete;

  const std::filesystem::path& path() const { return path_; }

 private:
  friend class PluginController;
  using CreateFn = api::Controller* (*)(const api::ParamBlock*, char*, std::size_t);
  using DestroyFn = void (*)(api::Controller*);
  PluginLibrary() = default;

  std::filesystem::path path_;
  void* handle_ = nullptr;
  CreateFn create_ = nullptr;
  DestroyFn destroy_ = nullptr;
};

/// One plugin controller instance (per trial). Exceptions from the plugin's tick() become
/// ControllerError; outputs are checked (check_output).
class PluginController final : public api::Controller {
 public:
  /// Creates an instance with `params`; throws core::InputError with the plugin's message when
  /// it refuses them (e.g. "unknown parameter 'gian'").
  PluginController(std::shared_ptr<PluginLibrary> library, const ControllerParams& params,
                   ElevationMapParams elevation_map = {});
  ~PluginController() override;

  const char* name() const override { return instance_->name(); }
  unsigned inputs() const override { return inputs_; }
  void reset() override;
  void tick(const api::TickInput& input, api::TickOutput& output) override;

 private:
  std::shared_ptr<PluginLibrary> library_;
  api::Controller* instance_ = nullptr;
  std::string who_;
  unsigned inputs_ = api::kInputCloud;
  std::optional<ElevationMapBuilder> map_builder_;  // when the plugin asks for the grid
};

}  // namespace crawlbench::hosting
