#include "io/obj_reader.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include <assimp/Importer.hpp>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "touchtrack/core/error.h"

namespace touchtrack {
namespace {

// Lines of the file that start with `keyword` and a space ("v ", "f "): its own counts,
// before Assimp splits or merges anything.
std::size_t CountLines(std::string_view bytes, std::string_view keyword) {
  std::size_t n = 0;
  std::size_t pos = 0;
  while (pos < bytes.size()) {
    while (pos < bytes.size() && (bytes[pos] == ' ' || bytes[pos] == '\t')) ++pos;
    if (bytes.substr(pos, keyword.size()) == keyword && pos + keyword.size() < bytes.size() &&
        (bytes[pos + keyword.size()] == ' ' || bytes[pos + keyword.size()] == '\t')) {
      ++n;
    }
    const std::size_t end = bytes.find('\n', pos);
    if (end == std::string_view::npos) break;
    pos = end + 1;
  }
  return n;
}

std::uint8_t UnitToByte(float value) {
  if (!(value > 0.0F)) return 0;
  return static_cast<std::uint8_t>(std::lround(std::min(value, 1.0F) * 255.0F));
}

// Mean colour of a material's diffuse texture (RGB, 0–1), or its diffuse colour, or
// nullopt for Assimp's default material and materials with neither.
std::optional<Eigen::Vector3d> MaterialColor(const aiMaterial& material, const std::filesystem::path& obj_path,
                                             std::vector<std::string>& warnings) {
  aiString name;
  if (material.Get(AI_MATKEY_NAME, name) == AI_SUCCESS && std::string(name.C_Str()) == AI_DEFAULT_MATERIAL_NAME) {
    return std::nullopt;
  }
  aiString texture;
  if (material.GetTextureCount(aiTextureType_DIFFUSE) > 0 &&
      material.GetTexture(aiTextureType_DIFFUSE, 0, &texture) == AI_SUCCESS && texture.length > 0 &&
      texture.C_Str()[0] != '*') {  // "*0" is an embedded texture; OBJ has none
    const std::filesystem::path texture_path = obj_path.parent_path() / texture.C_Str();
    const cv::Mat image = cv::imread(texture_path.string(), cv::IMREAD_COLOR);
    if (!image.empty()) {
      const cv::Scalar mean_bgr = cv::mean(image);
      return Eigen::Vector3d(mean_bgr[2], mean_bgr[1], mean_bgr[0]) / 255.0;
    }
    warnings.push_back("cannot read the texture " + texture_path.string() + "; used the material's diffuse colour");
  }
  aiColor4D diffuse;
  if (material.Get(AI_MATKEY_COLOR_DIFFUSE, diffuse) == AI_SUCCESS) {
    return Eigen::Vector3d(static_cast<double>(diffuse.r), static_cast<double>(diffuse.g), static_cast<double>(diffuse.b));
  }
  return std::nullopt;
}

std::string OneLine(std::string text) {
  std::replace(text.begin(), text.end(), '\n', ' ');
  std::replace(text.begin(), text.end(), '\r', ' ');
  while (!text.empty() && text.back() == ' ') text.pop_back();
  return text;
}

}  // namespace

ModelFileContents ReadObj(const std::filesystem::path& path, std::string_view bytes) {
  ModelFileContents out;
  out.format = "OBJ";
  out.n_file_vertices = CountLines(bytes, "v");
  out.n_file_faces = CountLines(bytes, "f");

  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(path.string(), aiProcess_Triangulate | aiProcess_JoinIdenticalVertices);
  if (scene == nullptr) {
    throw FileError(path, "Assimp cannot read it (" + OneLine(importer.GetErrorString()) + "); expected a Wavefront OBJ");
  }

  Mesh& mesh = out.mesh;
  bool all_have_normals = true;
  bool all_have_colors = true;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    all_have_normals = all_have_normals && scene->mMeshes[m]->HasNormals();
    all_have_colors = all_have_colors && scene->mMeshes[m]->HasVertexColors(0);
  }
  Eigen::Vector3d material_color_sum = Eigen::Vector3d::Zero();
  double material_area = 0.0;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh& part = *scene->mMeshes[m];
    const auto offset = static_cast<int>(mesh.vertices.size());
    for (unsigned i = 0; i < part.mNumVertices; ++i) {
      const aiVector3D& v = part.mVertices[i];
      const Eigen::Vector3f position(v.x, v.y, v.z);
      for (int k = 0; k < 3; ++k) {
        if (!std::isfinite(position[k])) {
          throw FileError(path, NonFiniteCoordinateProblem("vertex", mesh.vertices.size(), position[k]));
        }
      }
      mesh.vertices.push_back(position);
      if (all_have_normals) mesh.normals.emplace_back(part.mNormals[i].x, part.mNormals[i].y, part.mNormals[i].z);
      if (all_have_colors) {
        const aiColor4D& c = part.mColors[0][i];
        mesh.colors.push_back({UnitToByte(c.r), UnitToByte(c.g), UnitToByte(c.b)});
      }
    }
    double part_area = 0.0;
    for (unsigned f = 0; f < part.mNumFaces; ++f) {
      const aiFace& face = part.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines
      const Eigen::Vector3i triangle(offset + static_cast<int>(face.mIndices[0]), offset + static_cast<int>(face.mIndices[1]),
                                     offset + static_cast<int>(face.mIndices[2]));
      mesh.faces.push_back(triangle);
      const Eigen::Vector3f& a = mesh.vertices[static_cast<std::size_t>(triangle[0])];
      part_area += 0.5 * static_cast<double>(
                             (mesh.vertices[static_cast<std::size_t>(triangle[1])] - a)
                                 .cross(mesh.vertices[static_cast<std::size_t>(triangle[2])] - a)
                                 .norm());
    }
    if (part.mMaterialIndex < scene->mNumMaterials) {
      if (const std::optional<Eigen::Vector3d> color =
              MaterialColor(*scene->mMaterials[part.mMaterialIndex], path, out.warnings)) {
        material_color_sum += part_area * *color;
        material_area += part_area;
      }
    }
  }
  if (material_area > 0.0) {
    const Eigen::Vector3d mean = material_color_sum / material_area;
    out.texture_color = Rgb8{UnitToByte(static_cast<float>(mean.x())), UnitToByte(static_cast<float>(mean.y())),
                             UnitToByte(static_cast<float>(mean.z()))};
  }
  return out;
}

}  // namespace touchtrack
