// RAII owners of Embree 3 handles. Each owns one reference and releases it in
// its destructor; copying is deleted, moving transfers the reference.
#pragma once

#include <embree3/rtcore.h>

#include <string>
#include <utility>

namespace hx::scene {

template <typename Handle, void (*Release)(Handle)>
class EmbreeHandle {
 public:
  EmbreeHandle() = default;
  explicit EmbreeHandle(Handle handle) : handle_(handle) {}
  ~EmbreeHandle() { reset(); }
  EmbreeHandle(const EmbreeHandle&) = delete;
  EmbreeHandle& operator=(const EmbreeHandle&) = delete;
  EmbreeHandle(EmbreeHandle&& other) noexcept : handle_(std::exchange(other.handle_, nullptr)) {}
  EmbreeHandle& operator=(EmbreeHandle&& other) noexcept {
    if (this != &other) {
      reset();
      handle_ = std::exchange(other.handle_, nullptr);
    }
    return *this;
  }
  Handle get() const { return handle_; }
  explicit operator bool() const { return handle_ != nullptr; }
  void reset() {
    if (handle_ != nullptr) Release(handle_);
    handle_ = nullptr;
  }

 private:
  Handle handle_ = nullptr;
};

using EmbreeGeometry = EmbreeHandle<RTCGeometry, rtcReleaseGeometry>;
using EmbreeScene = EmbreeHandle<RTCScene, rtcReleaseScene>;

/// An Embree device whose errors are logged with spdlog ("embree: ...").
/// Throws std::runtime_error when the device cannot be created.
class EmbreeDevice {
 public:
  explicit EmbreeDevice(const std::string& config = "");
  RTCDevice get() const { return device_.get(); }

 private:
  EmbreeHandle<RTCDevice, rtcReleaseDevice> device_;
};

}  // namespace hx::scene
