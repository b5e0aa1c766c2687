#pragma once
/// crawlbench controller API: what a flipper controller receives and returns at one control
/// tick. The built-in controllers (kanazawa2025, synchronized_2d, fixed, imu_leveling) and
/// plugins loaded with `controller: {plugin: libmine.so}` go through this same interface.
///
/// Self-contained: the C++ standard library only (no Eigen, Bullet or yaml-cpp), so a plugin
/// project needs nothing of crawlbench but this header (`find_package(crawlbench)`, target
/// `crawlbench::controller_api`). Frames: R is the robot body frame (ROS REP 103: x forward,
/// y left, z up); SI units; flippers are always ordered LF, LB, RF, RB.
///
/// ABI: only plain structs of doubles, pointers and `const char*`, and one abstract class
/// (Itanium C++ ABI: GCC and Clang on Linux agree) cross the `dlopen` boundary; no standard
/// library type does. A plugin exports CRAWLBENCH_CONTROLLER_API_VERSION and a layout tag;
/// crawlbench refuses a plugin whose version or layout differs from its own, naming both.
/// Any change to a struct or to the class below increments the version.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

/// The version of this interface. A plugin built against another version is refused.
#define CRAWLBENCH_CONTROLLER_API_VERSION 1

namespace crawlbench::api {

inline constexpr int kControllerApiVersion = CRAWLBENCH_CONTROLLER_API_VERSION;

/// Index of a flipper in every 4-array: LF, LB, RF, RB.
enum FlipperIndex : int { kLF = 0, kLB = 1, kRF = 2, kRB = 3 };

/// The robot's kinematic parameters, read from its model (Kanazawa et al. 2025, Table 1).
struct Kinematics {
  double body_length_m;      ///< l_b: front to rear flipper joint axes, m
  double body_width_m;       ///< w_b: left to right flipper joints, m
  double flipper_length_m;   ///< l_f: joint axis to tip pulley axis, m
  double flipper_width_m;    ///< w_f: flipper belt width, m
  double pulley_radius_m;    ///< r_p: flipper pulley radius, m
  double joint_centre_R[3];  ///< centre of the four flipper joint axes, in R, m
};

/// A 2.5D elevation grid in frame B, built from the tick's cloud for controllers that ask for
/// it (Controller::inputs()). B: origin at the centre of the flipper joint axes, R's heading,
/// z up against gravity (the cloud turned by the IMU's roll and pitch). Each cell holds the
/// highest point inside it.
struct ElevationMap {
  std::size_t cells_x;      ///< cells along x (odd: the middle cell is centred on B's origin)
  std::size_t cells_y;      ///< cells along y (odd)
  double resolution_m;      ///< cell edge, m
  double x0_m;              ///< x of the centre of the cells i = 0 in B, m (= −half length)
  double y0_m;              ///< y of the centre of the cells j = 0 in B, m (= −half width)
  const double* heights_m;  ///< (cells_x x cells_y) z in B, m, at [i * cells_y + j]; NaN: no point
};

/// What a controller asks for besides the always-present fields (Controller::inputs()).
enum Input : unsigned {
  /// TickInput::cloud_xyz_R: plugins always get it (a pointer, free); external programs only
  /// when they ask (as JSON it is the costly part of the protocol).
  kInputCloud = 1u,
  kInputElevationMap = 2u,  ///< TickInput::elevation_map (built per tick from the cloud)
};

/// Everything a controller gets at one tick. Pointers are valid during tick() only.
struct TickInput {
  double time_s;  ///< simulation time of this tick, s (increasing within a trial)
  /// The map source's latest cloud: (cloud_size x 3) doubles, row-major x, y, z, in R, m.
  /// Null (and cloud_size 0) when there is no new cloud this tick.
  const double* cloud_xyz_R;
  std::size_t cloud_size;            ///< number of points in cloud_xyz_R
  double cloud_stamp_s;              ///< time at which the cloud was complete, s
  double roll_rad;                   ///< IMU roll of R (REP 103, left side up positive), rad
  double pitch_rad;                  ///< IMU pitch of R (REP 103, nose down positive), rad
  double angular_velocity_R[3];      ///< IMU gyro: angular velocity of R, expressed in R, rad/s
  double joint_angles_rad[4];        ///< measured flipper angles, tip up positive, rad
  double joint_velocities_radps[4];  ///< measured flipper rates, rad/s
  double command_v_mps;              ///< commanded forward speed along R's x, m/s
  double command_omega_radps;        ///< commanded yaw rate about R's z, rad/s, + turns left
  const Kinematics* kinematics;      ///< the robot's geometry; never null
  /// The elevation grid of this tick's cloud when inputs() has kInputElevationMap, else null
  /// (also null when there is no new cloud).
  const ElevationMap* elevation_map;
};

/// What a controller returns at one tick. tick() receives it zeroed (mode null).
struct TickOutput {
  double joint_targets_rad[4];  ///< flipper targets LF, LB, RF, RB, tip up positive, rad
  bool has_belt_speed;          ///< true: drive the belts at belt_speed_mps instead of the command
  double belt_speed_mps;        ///< belt speed override, m/s (used when has_belt_speed)
  /// Mode label for the statistics (metrics.time_in_mode_s, mode_switches): 1-63 printable
  /// ASCII characters, or null for "none". Must stay valid until the next tick() call.
  const char* mode;
};

/// One parameter of a plugin, flattened from YAML: nested maps give "a.b", list items "a.0".
/// `value` is the scalar's text (numbers as written, true/false, strings unquoted).
struct Param {
  const char* key;
  const char* value;
};

/// A plugin's `params:` block, both as JSON text and as flattened key/value pairs.
struct ParamBlock {
  const char* json;      ///< the block as a JSON object ("{}" when absent)
  const Param* entries;  ///< (count) flattened scalars, in document order
  std::size_t count;
};

/// A flipper controller: one instance per trial, reset() before each trial's first tick.
/// Not called from more than one thread at a time. tick() should not throw; if it does, the
/// trial ends as `error` with the exception's message.
class Controller {
 public:
  virtual ~Controller() = default;
  /// A short name for logs ("kanazawa2025", "my_leveler").
  virtual const char* name() const = 0;
  /// Forgets every per-trial state (filters, integrators, modes).
  virtual void reset() = 0;
  /// One control tick (20 Hz by default).
  virtual void tick(const TickInput& input, TickOutput& output) = 0;
  /// Which optional inputs this controller wants: a bit set of Input. Asked once, after
  /// construction.
  virtual unsigned inputs() const { return kInputCloud; }
};

/// A strict view of a ParamBlock for plugin constructors: typed getters with defaults; the
/// export macro refuses a block with a key no getter asked for (a misspelt parameter).
class Params {
 public:
  explicit Params(const ParamBlock& block) : block_(block), used_(block.count, false) {}

  /// The whole block as JSON, for plugins that parse it themselves (marks every key used).
  const char* json() {
    used_.assign(used_.size(), true);
    return block_.json ? block_.json : "{}";
  }
  bool has(const char* key) const { return find(key) >= 0; }
  /// The number at `key`, or `fallback` when absent; throws std::invalid_argument otherwise.
  double number(const char* key, double fallback) {
    const long i = find(key);
    if (i < 0) return fallback;
    used_[i] = true;
    const char* text = block_.entries[i].value;
    char* end = nullptr;
    const double value = std::strtod(text, &end);
    if (end == text || *end != '\0') {
      throw std::invalid_argument(std::string("parameter '") + key + "' must be a number (got '" +
                                  text + "')");
    }
    return value;
  }
  /// The text at `key`, or `fallback` when absent.
  std::string text(const char* key, const std::string& fallback) {
    const long i = find(key);
    if (i < 0) return fallback;
    used_[i] = true;
    return block_.entries[i].value;
  }
  /// The first key no getter asked for, or empty.
  std::string unused_key() const {
    for (std::size_t i = 0; i < used_.size(); ++i) {
      if (!used_[i]) return block_.entries[i].key;
    }
    return {};
  }

 private:
  long find(const char* key) const {
    for (std::size_t i = 0; i < block_.count; ++i) {
      if (std::strcmp(block_.entries[i].key, key) == 0) return static_cast<long>(i);
    }
    return -1;
  }
  ParamBlock block_;
  std::vector<bool> used_;
};

/// A tag of the struct layouts this header gives with this compiler; crawlbench compares the
/// plugin's tag with its own (pointer size, struct sizes, Itanium C++ ABI).
constexpr std::uint32_t layout_tag() {
  return static_cast<std::uint32_t>(sizeof(void*)) * 1000000u +
         static_cast<std::uint32_t>(sizeof(TickInput)) * 1000u +
         static_cast<std::uint32_t>(sizeof(TickOutput) + sizeof(Kinematics) + sizeof(Param) +
                                    sizeof(ParamBlock) + sizeof(ElevationMap))
#if defined(__GXX_ABI_VERSION)
         + 0u
#else
         + 999u  // not the Itanium C++ ABI: vtables would not match
#endif
      ;
}

}  // namespace crawlbench::api

/// The C symbols a plugin exports (CRAWLBENCH_EXPORT_CONTROLLER defines them):
///   int crawlbench_controller_api_version(void);        -> CRAWLBENCH_CONTROLLER_API_VERSION
///   uint32_t crawlbench_controller_layout(void);        -> crawlbench::api::layout_tag()
///   Controller* crawlbench_create_controller(const ParamBlock*, char* error, size_t size);
///       a new controller, or null with a message in `error` (NUL-terminated, cut at size)
///   void crawlbench_destroy_controller(Controller*);
#define CRAWLBENCH_CONTROLLER_EXPORT extern "C" __attribute__((visibility("default")))

/// Exports `ClassName` (a crawlbench::api::Controller with a constructor taking
/// `crawlbench::api::Params&`) as this shared library's controller. Use once per library.
#define CRAWLBENCH_EXPORT_CONTROLLER(ClassName)                                           \
  CRAWLBENCH_CONTROLLER_EXPORT int crawlbench_controller_api_version(void) {              \
    return CRAWLBENCH_CONTROLLER_API_VERSION;                                             \
  }                                                                                       \
  CRAWLBENCH_CONTROLLER_EXPORT std::uint32_t crawlbench_controller_layout(void) {         \
    return crawlbench::api::layout_tag();                                                 \
  }                                                                                       \
  CRAWLBENCH_CONTROLLER_EXPORT crawlbench::api::Controller* crawlbench_create_controller( \
      const crawlbench::api::ParamBlock* block, char* error, std::size_t error_size) {    \
    std::string message;                                                                  \
    try {                                                                                 \
      crawlbench::api::Params params(*block);                                             \
      auto controller = std::make_unique<ClassName>(params);                              \
      const std::string unused = params.unused_key();                                     \
      if (unused.empty()) return controller.release();                                    \
      message = "unknown parameter '" + unused + "'";                                     \
    } catch (const std::exception& e) {                                                   \
      message = e.what();                                                                 \
    } catch (...) {                                                                       \
      message = "unknown exception";                                                      \
    }                                                                                     \
    if (error != nullptr && error_size > 0) {                                             \
      std::strncpy(error, message.c_str(), error_size - 1);                               \
      error[error_size - 1] = '\0';                                                       \
    }                                                                                     \
    return nullptr;                                                                       \
  }                                                                                       \
  CRAWLBENCH_CONTROLLER_EXPORT void crawlbench_destroy_controller(                        \
      crawlbench::api::Controller* controller) {                                          \
    delete controller;                                                                    \
  }
