// Sequences of frames from one `vkscan render`: `--turntable N` (the eye
// turned about the up axis through the target, frame by frame), a part of
// them (`--frames A:B`), and output names that hold the frame's number
// (`{frame}`, or `{frame:04}` zero-padded to 4 digits).
#pragma once
#include <array>
#include <string>

namespace vks {

// The name of frame k: the `{frame}` or `{frame:0W}` (W from 1 to 9) of
// `pattern` replaced. Throws std::invalid_argument naming `flag` for any
// other use of braces, and for a second field.
std::string frame_name(const std::string& flag, const std::string& pattern, int frame);
// Whether `pattern` names its frame at all (checked with frame_name).
bool names_frames(const std::string& flag, const std::string& pattern);

// "A:B": frames A, A + 1, ..., B - 1 (so 0:50 and 50:100 split 100 frames).
// Throws std::invalid_argument naming --frames unless 0 <= A < B.
std::array<int, 2> frame_range(const std::string& text);

// Frame k of n of a turntable: `eye` turned about `up` through `target` by
// 360 k / n degrees, counter-clockwise seen from above (right-handed about +up).
std::array<double, 3> turntable_eye(const std::array<double, 3>& eye, const std::array<double, 3>& target,
                                    const std::array<double, 3>& up, int k, int n);

}  // namespace vks
