include(GoogleTest)
# Test labels: unit (fast, closed forms), case (short whole-case regressions),
# gpu (needs a CUDA device; skips itself where none exists), validation (long, not in CI).
add_subdirectory(charge)
if(NOT TUMBLER_CHARGE_ONLY)
  add_subdirectory(meshes)
  add_subdirectory(structure)
  add_subdirectory(coupling)
endif()
