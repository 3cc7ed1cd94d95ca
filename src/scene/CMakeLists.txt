touchtrack_add_library(scene
  SOURCES unproject.cpp output_space.cpp kd_tree.cpp normal_estimation.cpp ground_plane.cpp voxel_grid.cpp
  DEPS touchtrack::core
  PRIVATE_DEPS nanoflann::nanoflann)
