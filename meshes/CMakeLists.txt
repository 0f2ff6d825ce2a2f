# Liner geometry and wall surfaces: the liner profile definition, its outline, the triangle
# meshes the charge solver collides with, and the hex volume mesh of the rubber liner (generated
# or read from Gmsh). Standard library only.
add_library(tumbler_meshes STATIC
  src/gmsh_io.cc
  src/hex_mesh.cc
  src/hex_mesh_quality.cc
  src/hex_mesh_vtu.cc
  src/lifter_shape.cc
  src/liner_hex_mesh.cc
  src/liner_profile.cc
  src/profile_outline.cc
  src/stl_io.cc
  src/surface_mesh.cc
)
target_include_directories(tumbler_meshes PUBLIC include)
target_compile_features(tumbler_meshes PUBLIC cxx_std_17)
