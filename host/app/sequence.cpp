#include "app/sequence.h"

#include <cmath>
#include <stdexcept>

namespace vks {

std::string frame_name(const std::string& flag, const std::string& pattern, int frame) {
  std::string out;
  int fields = 0;
  for (size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i] != '{' && pattern[i] != '}') {
      out += pattern[i];
      continue;
    }
    const size_t close = pattern.find('}', i);
    const std::string field = pattern[i] == '{' && close != std::string::npos ? pattern.substr(i, close - i + 1) : "";
    int width = 0;
    if (field.size() == 10 && field.compare(0, 8, "{frame:0") == 0 && field[8] >= '1' && field[8] <= '9')
      width = field[8] - '0';
    else if (field != "{frame}")
      throw std::invalid_argument(flag + " " + pattern +
                                  ": braces may only hold {frame} or {frame:0W} (W digits, 1 to 9)");
    if (++fields > 1)
      throw std::invalid_argument(flag + " " + pattern + ": the frame's number may appear once in a name");
    std::string digits = std::to_string(frame);
    if (int(digits.size()) < width) digits.insert(0, size_t(width) - digits.size(), '0');
    out += digits;
    i = close;
  }
  return out;
}

bool names_frames(const std::string& flag, const std::string& pattern) {
  return frame_name(flag, pattern, 0) != frame_name(flag, pattern, 1);
}

std::array<int, 2> frame_range(const std::string& text) {
  const size_t colon = text.find(':');
  auto number = [&](const std::string& s) {
    if (s.empty() || s.size() > 9 || s.find_first_not_of("0123456789") != std::string::npos)
      throw std::invalid_argument("--frames " + text + ": expected A:B, two whole numbers with A < B");
    return std::stoi(s);
  };
  if (colon == std::string::npos) number("");
  const int a = number(text.substr(0, colon)), b = number(text.substr(colon + 1));
  if (a >= b) throw std::invalid_argument("--frames " + text + ": expected A:B with A < B (frames A to B - 1)");
  return {a, b};
}

std::array<double, 3> turntable_eye(const std::array<double, 3>& eye, const std::array<double, 3>& target,
                                    const std::array<double, 3>& up, int k, int n) {
  // Rodrigues' rotation of eye - target about the unit up axis.
  const double len = std::sqrt(up[0] * up[0] + up[1] * up[1] + up[2] * up[2]);
  const double u[3] = {up[0] / len, up[1] / len, up[2] / len};
  const double v[3] = {eye[0] - target[0], eye[1] - target[1], eye[2] - target[2]};
  const double angle = 2.0 * M_PI * double(k % n) / double(n), c = std::cos(angle), s = std::sin(angle);
  const double dot = u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
  const double cross[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
  std::array<double, 3> out;
  for (int i = 0; i < 3; ++i) out[i] = target[i] + v[i] * c + cross[i] * s + u[i] * dot * (1 - c);
  return out;
}

}  // namespace vks
