// The models folder of a BOP dataset: models/obj_NNNNNN.ply (mm) and models_info.json
// (per obj_id: diameter, min_x/y/z, size_x/y/z in mm), as BOP tools expect.
#pragma once

#include <filesystem>
#include <vector>

#include "touchtrack/core/mesh.h"

namespace touchtrack {

struct BopModel {
  int obj_id = 1;
  const Mesh* mesh_m = nullptr;  // metres; must outlive the call
};

// Writes every model's PLY and one models_info.json into `models_folder` (created if needed).
void WriteBopModels(const std::filesystem::path& models_folder, const std::vector<BopModel>& models);

}  // namespace touchtrack
