# Initial pose: Papazov & Burschka's RANSAC over oriented point pairs (model preparation,
# recognition, ICP refinement).
touchtrack_add_library(detect
  SOURCES object_model.cpp detector.cpp
  DEPS touchtrack::core touchtrack::scene)
