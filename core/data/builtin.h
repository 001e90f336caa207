// The built-in sample data: the HCN -> HNC reaction path computed with psi4 (data/hcn-hnc).
#pragma once

#include <string>

#include "core/series/field_series.h"

namespace hvc {

// The data folder: $HVCAST_DATA_DIR when set, else the source tree's data/ (compiled in).
std::string builtin_data_dir();
// data/hcn-hnc/path.json.
std::string builtin_reaction_path_manifest();
StatusOr<FieldSeries> load_builtin_reaction_path();

}  // namespace hvc
