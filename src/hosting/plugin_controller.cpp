#include "hosting/plugin_controller.hpp"

#include <dlfcn.h>

#include <vector>

#include "core/error.hpp"

namespace crawlbench::hosting {

std::shared_ptr<PluginLibrary> PluginLibrary::open(const std::filesystem::path& path) {
  const std::string name = path.string();
  // A path without a slash would make dlopen search the library path instead of the file.
  const std::string file = path.has_parent_path() ? name : "./" + name;
  void* handle = ::dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* why = ::dlerror();
    throw core::InputError("controller plugin " + name +
                           ": cannot load it: " + (why ? why : "unknown dlopen error"));
  }
  std::shared_ptr<PluginLibrary> library(new PluginLibrary());
  library->path_ = path;
  library->handle_ = handle;
  auto symbol = [&](const char* symbol_name) {
    void* address = ::dlsym(handle, symbol_name);
    if (address == nullptr) {
      throw core::InputError("controller plugin " + name + " does not export " + symbol_name +
                             " (define it with CRAWLBENCH_EXPORT_CONTROLLER from "
                             "crawlbench/controller.hpp)");
    }
    return address;
  };
  using VersionFn = int (*)();
  using LayoutFn = std::uint32_t (*)();
  const int version = reinterpret_cast<VersionFn>(symbol("crawlbench_controller_api_version"))();
  if (version != api::kControllerApiVersion) {
    throw core::InputError("controller plugin " + name +
                           " was built against controller API version " + std::to_string(version) +
                           "; this crawlbench speaks version " +
                           std::to_string(api::kControllerApiVersion) +
                           ": rebuild it against this crawlbench's crawlbench/controller.hpp");
  }
  const std::uint32_t layout = reinterpret_cast<LayoutFn>(symbol("crawlbench_controller_layout"))();
  if (layout != api::layout_tag()) {
    throw core::InputError("controller plugin " + name + " has struct layout tag " +
                           std::to_string(layout) + ", this crawlbench " +
                           std::to_string(api::layout_tag()) +
                           " (same API version, another compiler or ABI): rebuild it with a "
                           "GCC or Clang for this platform");
  }
  library->create_ = reinterpret_cast<CreateFn>(symbol("crawlbench_create_controller"));
  library->destroy_ = reinterpret_cast<DestroyFn>(symbol("crawlbench_destroy_controller"));
  return library;
}

PluginLibrary::~PluginLibrary() {
  if (handle_ != nullptr) ::dlclose(handle_);
}

PluginController::PluginController(std::shared_ptr<PluginLibrary> library,
                                   const ControllerParams& params, ElevationMapParams elevation_map)
    : library_(std::move(library)), who_("controller plugin " + library_->path().string()) {
  std::vector<api::Param> entries;
  entries.reserve(params.flat.size());
  for (const auto& [key, value] : params.flat) entries.push_back({key.c_str(), value.c_str()});
  const api::ParamBlock block{params.json.c_str(), entries.data(), entries.size()};
  char error[1024] = {0};
  instance_ = library_->create_(&block, error, sizeof(error));
  if (instance_ == nullptr) {
    throw core::InputError(
        who_ + " refused its params: " +
        (error[0] != '\0' ? std::string(error) : std::string("no reason given")));
  }
  inputs_ = instance_->inputs();
  if (inputs_ & api::kInputElevationMap) map_builder_.emplace(elevation_map);
}

PluginController::~PluginController() {
  if (instance_ != nullptr) library_->destroy_(instance_);
}

void PluginController::reset() {
  try {
    instance_->reset();
  } catch (const std::exception& e) {
    throw ControllerError(who_ + ": reset() threw: " + e.what());
  }
}

void PluginController::tick(const api::TickInput& input, api::TickOutput& output) {
  api::TickInput in = input;
  in.elevation_map = map_builder_ ? map_builder_->build(input) : nullptr;
  try {
    instance_->tick(in, output);
  } catch (const std::exception& e) {
    throw ControllerError(who_ + ": tick() threw at t = " + std::to_string(input.time_s) +
                          " s: " + e.what());
  }
  check_output(output, who_);
}

}  // namespace crawlbench::hosting
