// map_saver-compatible output: an 8-bit PGM and its YAML, as map_server reads them.
#pragma once

#include <string>

#include "drl_nav/mapper/grid.h"

namespace drl_nav {

// Writes <prefix>.pgm and <prefix>.yaml atomically (temporary files, then rename).
// False with `error` set when either cannot be written; nothing half-written stays.
bool saveMapPgm(const Grid& grid, const std::string& prefix, std::string* error);

}  // namespace drl_nav
