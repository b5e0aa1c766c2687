#pragma once
/// The one Embree device of a process: an owning wrapper around RTCDevice. Create one (the
/// physics trial does) and share it, by std::shared_ptr, with every world's RayScene; it is
/// released when the last scene using it is gone. Not a singleton: whoever needs one is handed one.

#include <memory>
#include <string>

// Embree's device handle is a pointer to this incomplete type (RTCDevice in embree3/rtcore.h);
// declared here so that holding a device does not bring Embree's headers into every layer
// that starts a trial.
struct RTCDeviceTy;

namespace crawlbench::sensors {

class EmbreeDevice {
 public:
  /// `config` is Embree's device configuration string ("" for defaults, e.g. "threads=1").
  /// Throws std::runtime_error if Embree cannot create a device.
  explicit EmbreeDevice(const std::string& config = "");
  ~EmbreeDevice();
  EmbreeDevice(const EmbreeDevice&) = delete;
  EmbreeDevice& operator=(const EmbreeDevice&) = delete;

  /// Embree's RTCDevice (the same pointer type).
  RTCDeviceTy* get() const { return device_; }

  /// Throws std::runtime_error naming `what` if Embree reported an error since the last check.
  void check(const char* what) const;

 private:
  RTCDeviceTy* device_ = nullptr;
};

/// Convenience for the common case: a new device with default configuration, ready to share.
inline std::shared_ptr<EmbreeDevice> make_embree_device(const std::string& config = "") {
  return std::make_shared<EmbreeDevice>(config);
}

/// Sets flush-to-zero and denormals-are-zero on the calling thread for its lifetime and restores
/// the previous floating-point control state afterwards. Embree's traversal is much slower on
/// denormals; restoring keeps the physics (which may run on the same thread) untouched.
class ScopedFlushDenormals {
 public:
  ScopedFlushDenormals();
  ~ScopedFlushDenormals();
  ScopedFlushDenormals(const ScopedFlushDenormals&) = delete;
  ScopedFlushDenormals& operator=(const ScopedFlushDenormals&) = delete;

 private:
  unsigned int saved_csr_;
};

}  // namespace crawlbench::sensors
