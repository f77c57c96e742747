#include "drl_nav/mapper/map_io.h"

#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <fstream>

namespace drl_nav {

bool writeAtomically(const std::string& path, const std::function<bool(std::ostream&)>& write, std::string* error) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out || !write(out) || !out.flush()) {
      if (error) *error = "cannot write '" + tmp + "'";
      std::remove(tmp.c_str());
      return false;
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    if (error) *error = "cannot rename '" + tmp + "' to '" + path + "'";
    std::remove(tmp.c_str());
    return false;
  }
  return true;
}

namespace {

std::string baseName(const std::string& p) {
  const auto slash = p.find_last_of('/');
  return slash == std::string::npos ? p : p.substr(slash + 1);
}

}  // namespace

bool saveMapPgm(const Grid& grid, const std::string& prefix, std::string* error) {
  // map_saver's values: occupied 0, free 254, unknown 205; the first image row is the top (max y).
  std::string pgm = "P5\n# drl_nav map, " + std::to_string(grid.resolution()) + " m/pix\n" +
                    std::to_string(grid.width()) + " " + std::to_string(grid.height()) + "\n255\n";
  const std::size_t header = pgm.size();
  pgm.resize(header + static_cast<std::size_t>(grid.width()) * grid.height());
  std::size_t k = header;
  for (int y = grid.height() - 1; y >= 0; --y)
    for (int x = 0; x < grid.width(); ++x) {
      const int v = grid.value(x, y);
      pgm[k++] = static_cast<char>(v == 100 ? 0 : (v == 0 ? 254 : 205));
    }
  char yaml[512];
  std::snprintf(yaml, sizeof(yaml),
                "image: %s.pgm\nresolution: %.6f\norigin: [%.6f, %.6f, 0.0]\nnegate: 0\noccupied_thresh: 0.65\n"
                "free_thresh: 0.196\n",
                baseName(prefix).c_str(), grid.resolution(), grid.originX(), grid.originY());
  const std::string yaml_text = yaml;
  auto bytes = [](const std::string& b) {
    return [&b](std::ostream& out) { return static_cast<bool>(out.write(b.data(), static_cast<std::streamsize>(b.size()))); };
  };
  return writeAtomically(prefix + ".pgm", bytes(pgm), error) && writeAtomically(prefix + ".yaml", bytes(yaml_text), error);
}

std::string savePathInside(const std::string& folder, const std::string& requested,
                           const std::vector<std::string>& suffixes, bool overwrite) {
  namespace fs = std::filesystem;
  if (requested.empty()) throw std::invalid_argument("no path given");
  std::error_code ec;
  const fs::path root = fs::weakly_canonical(fs::absolute(folder), ec);
  if (ec) throw std::invalid_argument("save_dir " + folder + ": " + ec.message());
  fs::path wanted(requested);
  const fs::path target = fs::weakly_canonical(wanted.is_absolute() ? wanted : root / wanted, ec);
  if (ec) throw std::invalid_argument(requested + ": " + ec.message());
  const auto rel = target.lexically_relative(root);
  if (rel.empty() || *rel.begin() == ".." || target == root)
    throw std::invalid_argument(requested + " lies outside save_dir " + root.string() +
                                " (name a file inside it, or start the mapper with another save_dir)");
  if (!overwrite)
    for (const auto& suffix : suffixes)
      if (fs::exists(target.string() + suffix))
        throw std::invalid_argument(target.string() + suffix + " exists (pass overwrite: true to replace it)");
  return target.string();
}

}  // namespace drl_nav
