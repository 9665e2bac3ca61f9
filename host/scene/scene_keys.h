// Every key the scene reader accepts, section by section: the reader may read
// no other (json_reader.h's Obj refuses, as a programming error), and
// docs/scene-format.md documents each (a test compares the two).
#pragma once
#include <string_view>
#include <vector>

namespace vks {

struct SceneSection {
  std::string_view name;  // as docs/scene-format.md heads it
  std::vector<std::string_view> keys;
};

const std::vector<SceneSection>& scene_sections();

// The section of that name; throws std::logic_error for an unknown one.
const SceneSection& scene_section(std::string_view name);

}  // namespace vks
