#include "touchtrack/io/trajectory.h"

#include <array>
#include <cstdio>
#include <optional>
#include <string>

#include "touchtrack/io/atomic_file.h"
#include "io/text_lines.h"
#include "touchtrack/core/error.h"

namespace touchtrack {
namespace {

using text_detail::CheckIncreasing;
using text_detail::ForEachDataLine;
using text_detail::LineField;
using text_detail::ParseDouble;

// Parses exactly N numbers from a line, or returns false.
template <std::size_t N>
bool ParseNumbers(const std::vector<std::string>& tokens, std::array<double, N>& values) {
  if (tokens.size() != N) return false;
  for (std::size_t i = 0; i < N; ++i) {
    if (!ParseDouble(tokens[i], values[i])) return false;
  }
  return true;
}

std::string CommentLines(std::string_view comment) {
  std::string text;
  while (!comment.empty()) {
    const std::size_t end = comment.find('\n');
    text += "# ";
    text += comment.substr(0, end);
    text += '\n';
    if (end == std::string_view::npos) break;
    comment.remove_prefix(end + 1);
  }
  return text;
}

void AppendNumbers(std::string& text, std::initializer_list<double> values, const char* format) {
  char buffer[64];
  bool first = true;
  for (const double value : values) {
    if (!first) text += ' ';
    first = false;
    std::snprintf(buffer, sizeof buffer, format, value);
    text += buffer;
  }
  text += '\n';
}

}  // namespace

Pose TumPose::ToPose() const {
  Pose pose = Pose::Identity();
  pose.linear() = q.normalized().toRotationMatrix().cast<float>();
  pose.translation() = t_m.cast<float>();
  return pose;
}

TumPose TumPose::FromPose(double timestamp_s, const Pose& pose) {
  TumPose sample;
  sample.timestamp_s = timestamp_s;
  sample.t_m = pose.translation().cast<double>();
  sample.q = Eigen::Quaterniond(pose.linear().cast<double>()).normalized();
  return sample;
}

std::vector<TumPose> ReadTumTrajectory(const std::filesystem::path& file) {
  std::vector<TumPose> poses;
  ForEachDataLine(file, [&](const std::vector<std::string>& tokens, int line) {
    std::array<double, 8> v{};
    if (!ParseNumbers(tokens, v)) {
      throw FieldError(file, LineField(line), "expected 8 numbers 'timestamp tx ty tz qx qy qz qw'");
    }
    CheckIncreasing(file, line, tokens[0], v[0],
                    poses.empty() ? std::nullopt : std::optional<double>(poses.back().timestamp_s));
    TumPose pose;
    pose.timestamp_s = v[0];
    pose.t_m = {v[1], v[2], v[3]};
    pose.q = Eigen::Quaterniond(v[7], v[4], v[5], v[6]);  // w, x, y, z
    const double norm = pose.q.norm();
    if (!(norm > 1e-6)) {
      throw FieldError(file, LineField(line), "quaternion qx qy qz qw has zero length; expected a unit quaternion");
    }
    pose.q.coeffs() /= norm;
    poses.push_back(pose);
  });
  return poses;
}

void WriteTumTrajectory(const std::filesystem::path& file, const std::vector<TumPose>& poses,
                        std::string_view comment) {
  std::string text = CommentLines(comment);
  text += "# timestamp tx ty tz qx qy qz qw\n";
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const TumPose& p = poses[i];
    if (i > 0 && !(p.timestamp_s > poses[i - 1].timestamp_s)) {
      throw Error(file.string() + ": pose " + std::to_string(i) + " has timestamp " + std::to_string(p.timestamp_s) +
                  ", not after the previous one; expected increasing timestamps");
    }
    const Eigen::Quaterniond q = p.q.normalized();
    AppendNumbers(text, {p.timestamp_s}, "%.6f");
    text.back() = ' ';
    AppendNumbers(text, {p.t_m.x(), p.t_m.y(), p.t_m.z(), q.x(), q.y(), q.z(), q.w()}, "%.9g");
  }
  WriteFileAtomically(file, text, FileSync::kToDisk);
}

std::vector<PointPair> ReadPointPairs(const std::filesystem::path& file) {
  std::vector<PointPair> pairs;
  ForEachDataLine(file, [&](const std::vector<std::string>& tokens, int line) {
    std::array<double, 6> v{};
    if (!ParseNumbers(tokens, v)) throw FieldError(file, LineField(line), "expected 6 numbers 'ax ay az bx by bz'");
    pairs.push_back({{v[0], v[1], v[2]}, {v[3], v[4], v[5]}});
  });
  return pairs;
}

void WritePointPairs(const std::filesystem::path& file, const std::vector<PointPair>& pairs, std::string_view comment) {
  std::string text = CommentLines(comment);
  for (const PointPair& pair : pairs) {
    AppendNumbers(text, {pair.a.x(), pair.a.y(), pair.a.z(), pair.b.x(), pair.b.y(), pair.b.z()}, "%.4f");
  }
  WriteFileAtomically(file, text, FileSync::kToDisk);
}

}  // namespace touchtrack
