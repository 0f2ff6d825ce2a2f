// Tumbler - what the result file's writer and reader share (see hdf5_support.h).
#include "hdf5_support.h"

namespace tumbler::coupling::io::detail {

QuietErrors::QuietErrors() {
  if (H5Eget_auto2(H5E_DEFAULT, &func_, &data_) < 0) {
    func_ = nullptr;
    data_ = nullptr;
  }
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

QuietErrors::~QuietErrors() {
  H5Eset_auto2(H5E_DEFAULT, func_, data_);
}

namespace {

struct ErrorWalk {
  std::string outer;  // the API function that failed
  std::string inner;  // the innermost, most specific description
};

herr_t collect_error(unsigned n, const H5E_error2_t* err, void* client) {
  auto* walk = static_cast<ErrorWalk*>(client);
  const std::string desc = err->desc ? err->desc : "";
  if (n == 0)
    walk->outer = std::string(err->func_name ? err->func_name : "?") + ": " + desc;
  walk->inner = desc;
  return 0;
}

}  // namespace

std::string hdf5_error() {
  ErrorWalk walk;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, collect_error, &walk);
  H5Eclear2(H5E_DEFAULT);
  if (walk.outer.empty())
    return "HDF5 error";
  if (walk.inner.empty() || walk.outer.find(walk.inner) != std::string::npos)
    return walk.outer;
  return walk.outer + " (" + walk.inner + ")";
}

std::string normalize(const std::string& object) {
  std::string out = "/";
  for (char c : object) {
    if (c == '/') {
      if (out.back() != '/')
        out.push_back('/');
    } else {
      out.push_back(c);
    }
  }
  if (out.size() > 1 && out.back() == '/')
    out.pop_back();
  return out;
}

hid_t string_type() {
  const hid_t type = H5Tcopy(H5T_C_S1);
  if (type < 0)
    return type;
  if (H5Tset_size(type, H5T_VARIABLE) < 0 || H5Tset_cset(type, H5T_CSET_UTF8) < 0) {
    H5Tclose(type);
    return -1;
  }
  return type;
}

bool object_exists(hid_t file, const std::string& object) {
  if (object == "/")
    return true;
  std::size_t pos = 0;
  while (pos != std::string::npos) {
    pos = object.find('/', pos + 1);
    const std::string prefix = object.substr(0, pos);
    if (H5Lexists(file, prefix.c_str(), H5P_DEFAULT) <= 0) {
      H5Eclear2(H5E_DEFAULT);
      return false;
    }
  }
  return true;
}

}  // namespace tumbler::coupling::io::detail
