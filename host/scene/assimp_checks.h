// What vkscan checks of a PLY or OFF file before Assimp reads it: Assimp
// 5.2's readers allocate what a header claims and walk on past malformed
// lines into memory they do not own (fuzz_assimp found both), so such files
// are refused first, with the file and line.
#pragma once
#include <string>

namespace vks {

// Throws std::runtime_error naming the file (and line) for a PLY header or an
// OFF file that is malformed or claims more elements than its bytes hold;
// other formats, and empty files (Assimp says so), pass.
void check_before_assimp(const std::string& path);

}  // namespace vks
