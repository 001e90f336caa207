#include "core/data/builtin.h"

#include <cstdlib>

namespace hvc {

std::string builtin_data_dir() {
  if (const char* env = std::getenv("HVCAST_DATA_DIR"); env != nullptr && *env != '\0') return env;
  return HVCAST_SOURCE_DATA_DIR;
}

std::string builtin_reaction_path_manifest() { return builtin_data_dir() + "/hcn-hnc/path.json"; }

StatusOr<FieldSeries> load_builtin_reaction_path() {
  return FieldSeries::load_manifest(builtin_reaction_path_manifest());
}

}  // namespace hvc
