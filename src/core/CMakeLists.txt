touchtrack_add_library(core
  SOURCES allocator.cpp error.cpp pose.cpp camera_intrinsics.cpp point_cloud.cpp mesh.cpp mesh_diagnostics.cpp zones.cpp
  DEPS Eigen3::Eigen)
