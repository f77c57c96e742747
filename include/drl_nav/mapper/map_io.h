// map_saver-compatible output: an 8-bit PGM and its YAML, as map_server reads them.
#pragma once

#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include "drl_nav/mapper/grid.h"

namespace drl_nav {

// Writes `path` through a temporary file beside it and a rename, so a failed
// write never leaves half a file; false with `error` naming the file on failure.
bool writeAtomically(const std::string& path, const std::function<bool(std::ostream&)>& write, std::string* error);

// Writes <prefix>.pgm and <prefix>.yaml atomically (temporary files, then rename).
// False with `error` set when either cannot be written; nothing half-written stays.
bool saveMapPgm(const Grid& grid, const std::string& prefix, std::string* error);

// Where a save service may write what `requested` names: a relative path inside `folder`, an absolute one only
// if it lies inside it (symbolic links and ".." resolved first), none of the files <target><suffix> already there
// unless `overwrite`. The service is reachable by any local client of the ROS graph, so it must not become a way
// to write any file the mapper's user may. Returns the target's absolute path; throws std::invalid_argument with
// the reason, naming the path.
std::string savePathInside(const std::string& folder, const std::string& requested,
                           const std::vector<std::string>& suffixes, bool overwrite);

}  // namespace drl_nav
