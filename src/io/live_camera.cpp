// Live cameras: OpenNI2 and libfreenect, each compiled in when CMake finds it
// (TOUCHTRACK_HAVE_OPENNI2, TOUCHTRACK_HAVE_FREENECT).
#include <chrono>
#include <cmath>
#include <cstring>
#include <string>

#include "io/sequence_readers.h"
#include "touchtrack/core/error.h"
#include "touchtrack/io/frame_source.h"

#if TOUCHTRACK_HAVE_OPENNI2
#include <OpenNI.h>
#endif
#if TOUCHTRACK_HAVE_FREENECT
#include <libfreenect.h>
#include <libfreenect_sync.h>
#endif

namespace touchtrack {
namespace {

constexpr std::string_view kOpenNi2Scheme = "openni2://";
constexpr std::string_view kFreenectScheme = "freenect://";

#if TOUCHTRACK_HAVE_OPENNI2
// Seconds since the first frame, from a device clock in microseconds.
struct Clock {
  std::optional<std::uint64_t> first_us;
  double Seconds(std::uint64_t device_us) {
    if (!first_us) first_us = device_us;
    return static_cast<double>(device_us - *first_us) * 1e-6;
  }
};

// OpenNI2: depth registered to colour by the device (IMAGE_REGISTRATION_DEPTH_TO_COLOR),
// 1 mm depth, the intrinsics from the depth stream's field of view.
class OpenNi2Camera final : public FrameSource {
 public:
  OpenNi2Camera(const std::string& uri, const std::string& device_uri, const std::optional<CameraIntrinsics>& calibrated) {
    info_.uri = uri;
    if (openni::OpenNI::initialize() != openni::STATUS_OK) {
      throw Error(uri + ": OpenNI2 did not start (" + openni::OpenNI::getExtendedError() + ")");
    }
    initialised_ = true;
    openni::Array<openni::DeviceInfo> devices;
    openni::OpenNI::enumerateDevices(&devices);
    if (devices.getSize() == 0) throw Error(uri + ": no device attached (OpenNI2 found none)");
    if (device_.open(device_uri.empty() ? openni::ANY_DEVICE : device_uri.c_str()) != openni::STATUS_OK) {
      throw Error(uri + ": the device cannot be opened (OpenNI2: " + openni::OpenNI::getExtendedError() + ")");
    }
    if (depth_.create(device_, openni::SENSOR_DEPTH) != openni::STATUS_OK) {
      throw Error(uri + ": the device has no depth stream (OpenNI2: " + openni::OpenNI::getExtendedError() + ")");
    }
    openni::VideoMode mode = depth_.getVideoMode();
    mode.setPixelFormat(openni::PIXEL_FORMAT_DEPTH_1_MM);
    depth_.setVideoMode(mode);
    info_.has_color = color_.create(device_, openni::SENSOR_COLOR) == openni::STATUS_OK;
    if (info_.has_color) {
      if (!device_.isImageRegistrationModeSupported(openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR) ||
          device_.setImageRegistrationMode(openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR) != openni::STATUS_OK) {
        throw Error(uri + ": the device cannot register depth to colour (OpenNI2)");
      }
      device_.setDepthColorSyncEnabled(true);
      openni::VideoMode color_mode = color_.getVideoMode();
      color_mode.setPixelFormat(openni::PIXEL_FORMAT_RGB888);
      color_.setVideoMode(color_mode);
    }
    if (depth_.start() != openni::STATUS_OK || (info_.has_color && color_.start() != openni::STATUS_OK)) {
      throw Error(uri + ": the streams do not start (OpenNI2: " + openni::OpenNI::getExtendedError() + ")");
    }
    mode = depth_.getVideoMode();
    info_.rate_hz = mode.getFps();
    const double width = mode.getResolutionX();
    const double height = mode.getResolutionY();
    CameraIntrinsics& k = info_.intrinsics;
    k.width_px = mode.getResolutionX();
    k.height_px = mode.getResolutionY();
    k.fx_px = static_cast<float>(width / (2.0 * std::tan(static_cast<double>(depth_.getHorizontalFieldOfView()) / 2.0)));
    k.fy_px = static_cast<float>(height / (2.0 * std::tan(static_cast<double>(depth_.getVerticalFieldOfView()) / 2.0)));
    k.cx_px = static_cast<float>(width / 2.0 - 0.5);
    k.cy_px = static_cast<float>(height / 2.0 - 0.5);
    if (calibrated) k = *calibrated;  // the device's are nominal
    info_.description = std::string("OpenNI2: ") + device_.getDeviceInfo().getVendor() + " " + device_.getDeviceInfo().getName();
  }
  ~OpenNi2Camera() override {
    depth_.stop();
    color_.stop();
    depth_.destroy();
    color_.destroy();
    device_.close();
    if (initialised_) openni::OpenNI::shutdown();
  }
  OpenNi2Camera(const OpenNi2Camera&) = delete;
  OpenNi2Camera& operator=(const OpenNi2Camera&) = delete;

  [[nodiscard]] const FrameSourceInfo& info() const override { return info_; }

  std::optional<RgbdFrame> Next() override {
    openni::VideoFrameRef depth;
    if (depth_.readFrame(&depth) != openni::STATUS_OK || !depth.isValid()) {
      throw Error(info_.uri + ": the camera stopped delivering frames (OpenNI2: " + openni::OpenNI::getExtendedError() +
                  "); unplugged?");
    }
    RgbdFrame frame;
    frame.frame_index = next_index_++;
    frame.timestamp_s = clock_.Seconds(depth.getTimestamp());
    frame.intrinsics = info_.intrinsics;
    frame.depth_unit_m = 0.001F;
    frame.depth = DepthImage(depth.getWidth(), depth.getHeight());
    const auto* depth_bytes = static_cast<const std::uint8_t*>(depth.getData());
    for (int y = 0; y < depth.getHeight(); ++y) {
      std::memcpy(&frame.depth.at(0, y), depth_bytes + static_cast<std::ptrdiff_t>(y) * depth.getStrideInBytes(),
                  static_cast<std::size_t>(depth.getWidth()) * sizeof(std::uint16_t));
    }
    if (info_.has_color) {
      openni::VideoFrameRef color;
      if (color_.readFrame(&color) == openni::STATUS_OK && color.isValid() && color.getWidth() == depth.getWidth() &&
          color.getHeight() == depth.getHeight()) {
        frame.color = ColorImage(color.getWidth(), color.getHeight());
        const auto* bytes = static_cast<const std::uint8_t*>(color.getData());
        for (int y = 0; y < color.getHeight(); ++y) {
          std::memcpy(&frame.color.at(0, y), bytes + static_cast<std::ptrdiff_t>(y) * color.getStrideInBytes(),
                      static_cast<std::size_t>(color.getWidth()) * sizeof(Rgb8));
        }
      }
    }
    return frame;
  }

 private:
  FrameSourceInfo info_;
  bool initialised_ = false;
  openni::Device device_;
  openni::VideoStream depth_;
  openni::VideoStream color_;
  std::int64_t next_index_ = 0;
  Clock clock_;
};
#endif

#if TOUCHTRACK_HAVE_FREENECT
// libfreenect (Kinect v1): depth registered to the RGB camera in mm
// (FREENECT_DEPTH_REGISTERED), through the synchronous wrapper; the intrinsics of the RGB
// camera's 640×480 image.
class FreenectCamera final : public FrameSource {
 public:
  FreenectCamera(const std::string& uri, int index, const std::optional<CameraIntrinsics>& calibrated) : index_(index) {
    info_.uri = uri;
    freenect_context* context = nullptr;
    if (freenect_init(&context, nullptr) < 0) throw Error(uri + ": libfreenect did not start");
    const int n_devices = freenect_num_devices(context);
    freenect_shutdown(context);
    if (n_devices <= 0) throw Error(uri + ": no Kinect attached (libfreenect found none)");
    if (index >= n_devices) {
      throw Error(uri + ": no Kinect " + std::to_string(index) + "; libfreenect found " + std::to_string(n_devices) +
                  " (indices from 0)");
    }
    info_.description = "libfreenect: Kinect " + std::to_string(index);
    info_.has_color = true;
    info_.rate_hz = 30.0;
    info_.intrinsics = calibrated.value_or(CameraIntrinsics::KinectV1());
  }
  ~FreenectCamera() override { freenect_sync_stop(); }
  FreenectCamera(const FreenectCamera&) = delete;
  FreenectCamera& operator=(const FreenectCamera&) = delete;

  [[nodiscard]] const FrameSourceInfo& info() const override { return info_; }

  std::optional<RgbdFrame> Next() override {
    void* depth = nullptr;
    void* rgb = nullptr;
    std::uint32_t depth_ts = 0;
    std::uint32_t rgb_ts = 0;
    if (freenect_sync_get_depth(&depth, &depth_ts, index_, FREENECT_DEPTH_REGISTERED) < 0 ||
        freenect_sync_get_video(&rgb, &rgb_ts, index_, FREENECT_VIDEO_RGB) < 0) {
      throw Error(info_.uri + ": the Kinect stopped delivering frames (libfreenect); unplugged?");
    }
    RgbdFrame frame;
    frame.frame_index = next_index_++;
    // The Kinect's 60 MHz frame clock wraps every 71 s; frames are counted at 30 Hz instead.
    frame.timestamp_s = static_cast<double>(frame.frame_index) / info_.rate_hz;
    frame.intrinsics = info_.intrinsics;
    frame.depth_unit_m = 0.001F;
    frame.depth = DepthImage(640, 480);
    std::memcpy(frame.depth.pixels.data(), depth, frame.depth.pixels.size() * sizeof(std::uint16_t));
    frame.color = ColorImage(640, 480);
    std::memcpy(frame.color.pixels.data(), rgb, frame.color.pixels.size() * sizeof(Rgb8));
    return frame;
  }

 private:
  FrameSourceInfo info_;
  int index_ = 0;
  std::int64_t next_index_ = 0;
};
#endif

}  // namespace

bool IsLiveCameraUri(std::string_view uri) { return uri.starts_with(kOpenNi2Scheme) || uri.starts_with(kFreenectScheme); }

std::unique_ptr<FrameSource> OpenLiveCamera(std::string_view uri_view, const std::optional<std::filesystem::path>& calibration) {
  const std::string uri(uri_view);
  [[maybe_unused]] const std::optional<CameraIntrinsics> calibrated =
      calibration ? std::optional<CameraIntrinsics>(sequence_detail::ReadCameraJson(*calibration)) : std::nullopt;
  std::unique_ptr<FrameSource> source;
  if (uri_view.starts_with(kOpenNi2Scheme)) {
#if TOUCHTRACK_HAVE_OPENNI2
    source = std::make_unique<OpenNi2Camera>(uri, uri.substr(kOpenNi2Scheme.size()), calibrated);
#else
    throw Error(uri + ": this build has no OpenNI2 support (apt-get install libopenni2-dev, then rebuild)");
#endif
  } else if (uri_view.starts_with(kFreenectScheme)) {
#if TOUCHTRACK_HAVE_FREENECT
    const std::string index_text = uri.substr(kFreenectScheme.size());
    const bool numeric = !index_text.empty() && index_text.size() <= 3 &&
                         index_text.find_first_not_of("0123456789") == std::string::npos;
    if (!index_text.empty() && !numeric) {
      throw Error(uri + ": '" + index_text + "' is not a device index; expected freenect:// or freenect://N (0, 1, …)");
    }
    source = std::make_unique<FreenectCamera>(uri, numeric ? std::stoi(index_text) : 0, calibrated);
#else
    throw Error(uri + ": this build has no libfreenect support (apt-get install libfreenect-dev, then rebuild)");
#endif
  } else {
    throw Error("'" + uri + "' is not a live camera; expected openni2://[DEVICE] or freenect://[INDEX]");
  }
  return source;
}

}  // namespace touchtrack
