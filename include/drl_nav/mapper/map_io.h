// map_saver-compatible output: an 8-bit PGM and its YAML, as map_server reads them.
#pragma once

#include <functional>
#include <ostream>
#include <string>

#include "drl_nav/mapper/grid.h"

namespace drl_nav {

// Writes `path` through a temporary file beside it and a rename, so a failed
// write never leaves half a file; false with `error` naming the file on failure.
bool writeAtomically(const std::string& path, const std::function<bool(std::ostream&)>& write, std::string* error);

// Writes <prefix>.pgm and <prefix>.yaml atomically (temporary files, then rename).
// False with `error` set when either cannot be written; nothing half-written stays.
bool saveMapPgm(const Grid& grid, const std::string& prefix, std::string* error);

}  // namespace drl_nav
