#include "io/image_codec.h"

#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <system_error>
#include <vector>

#include <fcntl.h>
#include <unistd.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <zlib.h>

#include "touchtrack/core/error.h"

namespace touchtrack {
namespace {

static_assert(sizeof(Rgb8) == 3, "Rgb8 must be three packed bytes to copy rows");

constexpr std::array<unsigned char, 8> kPngSignature = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
// Signature (8) + IHDR length (4) + "IHDR" (4) + width (4) + height (4) + bit depth (1) + colour type (1).
constexpr std::size_t kPngHeaderBytes = 26;
// PNG settings for everything we write. Measured on pcl-milk's 640x480 Kinect frame (2-core
// machine, OpenCV 4.6): level 1 with zlib's RLE strategy encodes depth in ~7 ms (108 KB) and
// colour in ~17 ms (467 KB); level 3 takes ~14 / ~22 ms for the same sizes; level 0 (stored)
// is 4 / 10 ms but 5x larger depth files.
constexpr int kPngCompressionLevel = 1;
constexpr int kPngStrategy = cv::IMWRITE_PNG_STRATEGY_RLE;

Error CannotDecode(const std::filesystem::path& file) {
  return FileError(file, "cannot decode the image (corrupt or truncated?)");
}

std::vector<unsigned char> ReadAllBytes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw FileError(file, "cannot open the file for reading");
  std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw FileError(file, "cannot read the file (I/O error)");
  return bytes;
}

std::uint32_t BigEndian32(const unsigned char* p) {
  return (std::uint32_t{p[0]} << 24U) | (std::uint32_t{p[1]} << 16U) | (std::uint32_t{p[2]} << 8U) |
         std::uint32_t{p[3]};
}

PngHeader ParsePngHeader(const std::filesystem::path& file, const unsigned char* bytes, std::size_t n_bytes) {
  if (n_bytes < kPngHeaderBytes || std::memcmp(bytes, kPngSignature.data(), kPngSignature.size()) != 0 ||
      std::memcmp(bytes + 12, "IHDR", 4) != 0) {
    throw CannotDecode(file);
  }
  const std::uint32_t width = BigEndian32(bytes + 16);
  const std::uint32_t height = BigEndian32(bytes + 20);
  const int bit_depth = bytes[24];
  const int color_type = bytes[25];
  // PNG limits width and height to 2^31 - 1; zero is invalid.
  if (width == 0 || height == 0 || width > 0x7FFFFFFFU || height > 0x7FFFFFFFU) throw CannotDecode(file);
  PngHeader header;
  header.width_px = static_cast<int>(width);
  header.height_px = static_cast<int>(height);
  switch (color_type) {
    case 0: header.n_channels = 1; break;  // grey
    case 2: header.n_channels = 3; break;  // RGB
    case 3: header.n_channels = 3; break;  // palette, decoded to RGB
    case 4: header.n_channels = 2; break;  // grey + alpha
    case 6: header.n_channels = 4; break;  // RGBA
    default: throw CannotDecode(file);
  }
  if (bit_depth != 1 && bit_depth != 2 && bit_depth != 4 && bit_depth != 8 && bit_depth != 16) {
    throw CannotDecode(file);
  }
  header.bit_depth = (bit_depth == 16 && color_type != 3) ? 16 : 8;
  return header;
}

// A PNG's chunk structure, checked before decoding: every chunk lies inside the file, its
// CRC matches, and IEND is reached. libpng reports a truncated or corrupt stream by printing
// "libpng error: ..." to stderr before OpenCV gives up; checking first keeps the error to
// our one line. (A stream corrupt beneath valid CRCs, as a fuzzer makes, still reaches libpng.)
void CheckPngChunks(const std::filesystem::path& file, const std::vector<unsigned char>& bytes) {
  std::size_t offset = kPngSignature.size();
  while (true) {
    if (bytes.size() - offset < 12) throw CannotDecode(file);  // length, type and CRC at least
    const std::uint32_t n_data = BigEndian32(bytes.data() + offset);
    if (n_data > bytes.size() - offset - 12) throw CannotDecode(file);
    const unsigned char* type = bytes.data() + offset + 4;
    const auto crc = static_cast<std::uint32_t>(crc32(crc32(0L, Z_NULL, 0), type, n_data + 4));
    if (crc != BigEndian32(type + 4 + n_data)) throw CannotDecode(file);
    if (std::memcmp(type, "IEND", 4) == 0) return;
    offset += 12 + n_data;
  }
}

// Decodes with OpenCV, keeping depth and channels as stored; never returns an empty Mat.
cv::Mat Decode(const std::filesystem::path& file, const std::vector<unsigned char>& bytes) {
  if (bytes.empty()) throw CannotDecode(file);
  if (bytes.size() >= kPngSignature.size() &&
      std::memcmp(bytes.data(), kPngSignature.data(), kPngSignature.size()) == 0) {
    CheckPngChunks(file, bytes);
  }
  cv::Mat decoded;
  try {
    decoded = cv::imdecode(cv::Mat(1, static_cast<int>(bytes.size()), CV_8UC1,
                                   const_cast<unsigned char*>(bytes.data())),  // imdecode only reads
                           cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception&) {
    throw CannotDecode(file);
  }
  if (decoded.empty()) throw CannotDecode(file);
  return decoded;
}

int BitsPerChannel(int cv_depth) {
  switch (cv_depth) {
    case CV_8U:
    case CV_8S: return 8;
    case CV_16U:
    case CV_16S:
    case CV_16F: return 16;
    case CV_32S:
    case CV_32F: return 32;
    default: return 64;
  }
}

std::string SizeText(int width_px, int height_px) {
  return std::to_string(width_px) + "x" + std::to_string(height_px);
}

void CheckDepthFormat(const std::filesystem::path& file, int bit_depth, int n_channels) {
  if (bit_depth == 16 && n_channels == 1) return;
  std::ostringstream what;
  what << "depth image is " << bit_depth << "-bit with " << n_channels
       << " channel(s); expected 16-bit single-channel (uint16) depth";
  throw FileError(file, what.str());
}

void CheckSize(const std::filesystem::path& file, int width_px, int height_px, int expected_width_px,
               int expected_height_px, std::string_view size_rule) {
  if (width_px == expected_width_px && height_px == expected_height_px) return;
  throw FileError(file, "depth image is " + SizeText(width_px, height_px) + "; expected " +
                            SizeText(expected_width_px, expected_height_px) + " " + std::string(size_rule));
}

DepthImage DecodeDepth(const std::filesystem::path& file, const std::vector<unsigned char>& bytes) {
  const cv::Mat decoded = Decode(file, bytes);
  CheckDepthFormat(file, BitsPerChannel(decoded.depth()), decoded.channels());
  DepthImage depth(decoded.cols, decoded.rows);
  for (int y = 0; y < decoded.rows; ++y) {
    std::memcpy(&depth.at(0, y), decoded.ptr<std::uint16_t>(y),
                static_cast<std::size_t>(decoded.cols) * sizeof(std::uint16_t));
  }
  return depth;
}

std::string EncodePng(const std::filesystem::path& file, const cv::Mat& image) {
  std::vector<unsigned char> encoded;
  bool ok = false;
  try {
    ok = cv::imencode(".png", image, encoded, {cv::IMWRITE_PNG_COMPRESSION, kPngCompressionLevel, cv::IMWRITE_PNG_STRATEGY, kPngStrategy});
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok) throw FileError(file, "cannot encode the image as PNG");
  return {encoded.begin(), encoded.end()};
}

}  // namespace

PngHeader ReadPngHeader(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw FileError(file, "cannot open the file for reading");
  std::array<char, kPngHeaderBytes> bytes{};
  in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  const auto n_read = static_cast<std::size_t>(in.gcount());
  std::array<unsigned char, kPngHeaderBytes> unsigned_bytes{};
  std::memcpy(unsigned_bytes.data(), bytes.data(), n_read);
  return ParsePngHeader(file, unsigned_bytes.data(), n_read);
}

void CheckDepthPngHeader(const std::filesystem::path& file, const PngHeader& header) {
  CheckDepthFormat(file, header.bit_depth, header.n_channels);
}

DepthImage ReadDepthPng(const std::filesystem::path& file) {
  const std::vector<unsigned char> bytes = ReadAllBytes(file);
  // The header first: a wrong format is named before a (possibly large) decode.
  CheckDepthPngHeader(file, ParsePngHeader(file, bytes.data(), bytes.size()));
  return DecodeDepth(file, bytes);
}

DepthImage ReadDepthPng(const std::filesystem::path& file, int expected_width_px, int expected_height_px,
                        std::string_view size_rule) {
  const std::vector<unsigned char> bytes = ReadAllBytes(file);
  const PngHeader header = ParsePngHeader(file, bytes.data(), bytes.size());
  CheckDepthPngHeader(file, header);
  CheckSize(file, header.width_px, header.height_px, expected_width_px, expected_height_px, size_rule);
  DepthImage depth = DecodeDepth(file, bytes);
  CheckSize(file, depth.width, depth.height, expected_width_px, expected_height_px, size_rule);
  return depth;
}

ColorImage ReadColorImage(const std::filesystem::path& file) {
  const cv::Mat decoded = Decode(file, ReadAllBytes(file));
  const int bits = BitsPerChannel(decoded.depth());
  if (bits != 8 || decoded.depth() != CV_8U || decoded.channels() == 2) {
    std::ostringstream what;
    what << "colour image is " << bits << "-bit with " << decoded.channels()
         << " channel(s); expected 8-bit grey, RGB or RGBA";
    throw FileError(file, what.str());
  }
  cv::Mat rgb;
  switch (decoded.channels()) {
    case 1: cv::cvtColor(decoded, rgb, cv::COLOR_GRAY2RGB); break;
    case 3: cv::cvtColor(decoded, rgb, cv::COLOR_BGR2RGB); break;
    default: cv::cvtColor(decoded, rgb, cv::COLOR_BGRA2RGB); break;
  }
  ColorImage color(rgb.cols, rgb.rows);
  for (int y = 0; y < rgb.rows; ++y) {
    std::memcpy(&color.at(0, y), rgb.ptr<unsigned char>(y), static_cast<std::size_t>(rgb.cols) * sizeof(Rgb8));
  }
  return color;
}

void WriteDepthPng(const std::filesystem::path& file, const DepthImage& depth) {
  if (depth.empty()) throw FileError(file, "cannot write an empty depth image");
  const cv::Mat image(depth.height, depth.width, CV_16UC1, const_cast<std::uint16_t*>(depth.pixels.data()));
  WriteFileAtomically(file, EncodePng(file, image), FileSync::kNone);
}

void WriteColorPng(const std::filesystem::path& file, const ColorImage& color) {
  if (color.empty()) throw FileError(file, "cannot write an empty colour image");
  const cv::Mat rgb(color.height, color.width, CV_8UC3, const_cast<Rgb8*>(color.pixels.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  WriteFileAtomically(file, EncodePng(file, bgr), FileSync::kNone);
}

void WriteGrayPng(const std::filesystem::path& file, const GrayImage& gray) {
  if (gray.empty()) throw FileError(file, "cannot write an empty grey image");
  const cv::Mat image(gray.height, gray.width, CV_8UC1, const_cast<std::uint8_t*>(gray.pixels.data()));
  WriteFileAtomically(file, EncodePng(file, image), FileSync::kNone);
}

void WriteFileAtomically(const std::filesystem::path& file, std::string_view bytes, FileSync sync) {
  std::filesystem::path temporary = file;
  temporary += ".tmp";
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw FileError(file, std::string("cannot write the file (") + std::strerror(errno) + ")");
  int failure_errno = 0;
  const char* data = bytes.data();
  std::size_t n_left = bytes.size();
  while (n_left > 0) {
    const ssize_t n_written = ::write(fd, data, n_left);
    if (n_written < 0 && errno == EINTR) continue;
    if (n_written <= 0) {
      failure_errno = n_written < 0 ? errno : EIO;
      break;
    }
    data += n_written;
    n_left -= static_cast<std::size_t>(n_written);
  }
  if (failure_errno == 0 && sync == FileSync::kToDisk && ::fsync(fd) != 0) failure_errno = errno;
  if (::close(fd) != 0 && failure_errno == 0) failure_errno = errno;
  if (failure_errno != 0) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw FileError(file, std::string("cannot write the file (") + std::strerror(failure_errno) + ")");
  }
  std::error_code error;
  std::filesystem::rename(temporary, file, error);
  if (error) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw FileError(file, "cannot write the file (rename failed: " + error.message() + ")");
  }
}

}  // namespace touchtrack
