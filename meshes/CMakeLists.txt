# Liner geometry and wall surfaces: the liner profile definition, its outline, and the triangle
# meshes the charge solver collides with. Standard library only.
add_library(tumbler_meshes STATIC
  src/lifter_shape.cc
  src/liner_profile.cc
  src/profile_outline.cc
  src/stl_io.cc
  src/surface_mesh.cc
)
target_include_directories(tumbler_meshes PUBLIC include)
target_compile_features(tumbler_meshes PUBLIC cxx_std_17)
