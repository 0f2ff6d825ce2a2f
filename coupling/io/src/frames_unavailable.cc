// The lean build's frames: none (no VTK, no deal.II model to write the liner's volume).
#include "tumbler/coupling/io/run_frames.h"

namespace tumbler::coupling::io {

bool frames_available() {
  return false;
}

std::unique_ptr<RunFrames> open_frames(const std::string&) {
  return nullptr;
}

}  // namespace tumbler::coupling::io
