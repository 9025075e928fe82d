#pragma once
// A structural check of PLY files before they reach assimp.
//
// Why by hand: assimp 5.2's PLY reader dereferences past the end of a truncated binary file
// (seen here: a segfault on a PLY cut 40 bytes short), so a bad file from a user would crash
// the studio. This walks the header and the element data without interpreting them and throws
// DataError (kBadModel) when the file is shorter than its header promises.
#include <filesystem>

namespace lchf {

// Throws DataError(kBadModel) naming the file and what is wrong. Returns normally for a
// well-formed file. A .ply must start with "ply"; other files that do not are left to assimp.
void checkPlyStructure(const std::filesystem::path& path);

}  // namespace lchf
