// data/models/mug.ply is a golden file: the output of `touchtrack generate mug` with the
// default MugParams. When MakeMug changes on purpose, regenerate it (the failure says how).
#include <gtest/gtest.h>

#include "test_paths.h"
#include "touchtrack/io/model_loader.h"
#include "touchtrack/sim/procedural_mug.h"

namespace touchtrack {
namespace {

TEST(BuiltInMugTest, ShippedFileIsTheGeneratorsOutput) {
  const std::filesystem::path file = testing::RepoDataDir() / "models" / "mug.ply";
  const char* regenerate =
      "data/models/mug.ply is out of date; regenerate it with "
      "build/release/apps/touchtrack/touchtrack generate mug -o data/models/mug.ply";
  ASSERT_TRUE(std::filesystem::exists(file)) << regenerate;
  const LoadedModel shipped = LoadModel(file);
  const Mesh generated = MakeMug(MugParams{});
  ASSERT_EQ(shipped.mesh.n_vertices(), generated.n_vertices()) << regenerate;
  ASSERT_EQ(shipped.mesh.n_faces(), generated.n_faces()) << regenerate;
  EXPECT_EQ(shipped.file_unit, LengthUnit::kMillimetre);
  float worst_m = 0.0F;
  for (std::size_t i = 0; i < generated.n_vertices(); ++i) {
    worst_m = std::max(worst_m, (shipped.mesh.vertices[i] - generated.vertices[i]).norm());
  }
  EXPECT_LT(worst_m, 1e-7F) << regenerate;  // float mm in the file: ~1e-5 mm round-off
  EXPECT_EQ(shipped.mesh.faces, generated.faces) << regenerate;
  EXPECT_EQ(shipped.color_source, ColorSource::kVertexColors);
}

}  // namespace
}  // namespace touchtrack
