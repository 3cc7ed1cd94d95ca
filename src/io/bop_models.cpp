#include "touchtrack/io/bop_models.h"

#include <cstdio>
#include <string>

#include <nlohmann/json.hpp>

#include "io/image_codec.h"
#include "touchtrack/core/error.h"
#include "touchtrack/io/model_loader.h"

namespace touchtrack {

void WriteBopModels(const std::filesystem::path& models_folder, const std::vector<BopModel>& models) {
  std::error_code error;
  std::filesystem::create_directories(models_folder, error);
  if (error) throw FileError(models_folder, "cannot create the folder (" + error.message() + ")");
  nlohmann::json info = nlohmann::json::object();
  for (const BopModel& model : models) {
    if (model.mesh_m == nullptr || model.obj_id < 0) {
      throw FileError(models_folder, "a model without a mesh or with a negative obj_id; expected obj_id >= 0");
    }
    char name[32];
    std::snprintf(name, sizeof name, "obj_%06d.ply", model.obj_id);
    SaveModelPly(*model.mesh_m, models_folder / name);
    const AxisAlignedBox box = BoundingBox(model.mesh_m->vertices);
    const auto mm = [](float metres) { return static_cast<double>(metres) * 1000.0; };
    info[std::to_string(model.obj_id)] = {
        {"diameter", mm(Diameter(model.mesh_m->vertices))},
        {"min_x", mm(box.min.x())}, {"min_y", mm(box.min.y())}, {"min_z", mm(box.min.z())},
        {"size_x", mm(box.Size().x())}, {"size_y", mm(box.Size().y())}, {"size_z", mm(box.Size().z())},
    };
  }
  WriteFileAtomically(models_folder / "models_info.json", info.dump(2) + "\n", FileSync::kToDisk);
}

}  // namespace touchtrack
