#include "common/h5.hpp"

#include <string>

#include "common/error.hpp"

namespace common {
namespace {

// HDF5 prints its error stack to stderr by default; we report through exceptions instead.
void silence_hdf5() {
  static const bool done = [] {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    return true;
  }();
  (void)done;
}

// The innermost message of the current HDF5 error stack ("unable to open file"), cleared.
std::string hdf5_reason() {
  std::string reason;
  H5Ewalk2(
      H5E_DEFAULT, H5E_WALK_UPWARD,
      [](unsigned n, const H5E_error2_t* e, void* data) -> herr_t {
        auto* s = static_cast<std::string*>(data);
        if (n == 0 && e->desc) *s = e->desc;
        return 0;
      },
      &reason);
  H5Eclear2(H5E_DEFAULT);
  return reason;
}

[[noreturn]] void fail(const std::string& file, const std::string& object,
                       const std::string& what) {
  std::string msg = file;
  if (!object.empty()) msg += ":" + object;
  msg += ": " + what;
  const std::string reason = hdf5_reason();
  if (!reason.empty()) msg += " (" + reason + ")";
  throw RunError(msg);
}

// Closes an HDF5 handle of any type on scope exit.
class Handle {
 public:
  Handle(hid_t id = -1) : id_(id) {}
  ~Handle() {
    if (id_ >= 0) H5Idec_ref(id_);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  operator hid_t() const { return id_; }
  bool ok() const { return id_ >= 0; }

 private:
  hid_t id_;
};

std::string normalize(const std::string& path) {
  std::string p = path.empty() || path[0] != '/' ? "/" + path : path;
  while (p.size() > 1 && p.back() == '/') p.pop_back();
  return p;
}

// True when every link along `path` exists (H5Lexists fails on missing intermediates).
bool link_exists(hid_t file, const std::string& path) {
  const std::string p = normalize(path);
  if (p == "/") return true;
  std::size_t pos = 0;
  while (pos != std::string::npos) {
    pos = p.find('/', pos + 1);
    const std::string prefix = p.substr(0, pos);
    if (H5Lexists(file, prefix.c_str(), H5P_DEFAULT) <= 0) {
      H5Eclear2(H5E_DEFAULT);
      return false;
    }
  }
  return true;
}

template <typename T>
void write_dataset(hid_t file, const std::string& fname, const std::string& path, hid_t mem_type,
                   hid_t file_type, const std::vector<T>& data, std::size_t cols, hid_t parent) {
  Handle guard(parent);
  if (cols == 0 || data.size() % cols != 0)
    fail(fname, path,
         "cannot write " + std::to_string(data.size()) + " values as rows of " +
             std::to_string(cols) + " columns");
  const std::string p = normalize(path);
  const std::string name = p.substr(p.rfind('/') + 1);
  if (H5Lexists(parent, name.c_str(), H5P_DEFAULT) > 0 &&
      H5Ldelete(parent, name.c_str(), H5P_DEFAULT) < 0)
    fail(fname, p, "cannot replace existing dataset");
  hsize_t dims[2] = {static_cast<hsize_t>(data.size() / cols), static_cast<hsize_t>(cols)};
  Handle space(H5Screate_simple(cols > 1 ? 2 : 1, dims, nullptr));
  if (!space.ok()) fail(fname, p, "cannot create dataspace");
  Handle ds(
      H5Dcreate2(parent, name.c_str(), file_type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  if (!ds.ok()) fail(fname, p, "cannot create dataset");
  if (!data.empty() && H5Dwrite(ds, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()) < 0)
    fail(fname, p, "cannot write dataset");
  (void)file;
}

}  // namespace

// ---- H5Writer ----------------------------------------------------------------------------

H5Writer::H5Writer(const std::string& path) : path_(path) {
  silence_hdf5();
  file_ = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file_ < 0) fail(path, "", "cannot create HDF5 file");
}

H5Writer::~H5Writer() {
  if (file_ >= 0) H5Fclose(file_);
  file_ = -1;
}

void H5Writer::close() {
  if (file_ < 0) return;
  const herr_t rc = H5Fclose(file_);
  file_ = -1;
  if (rc < 0) fail(path_, "", "cannot close HDF5 file");
}

void H5Writer::ensure_group(const std::string& group_path) {
  if (file_ < 0) fail(path_, group_path, "file is closed");
  const std::string p = normalize(group_path);
  if (p == "/") return;
  std::size_t pos = 0;
  while (pos != std::string::npos) {
    pos = p.find('/', pos + 1);
    const std::string prefix = p.substr(0, pos);
    const htri_t exists = H5Lexists(file_, prefix.c_str(), H5P_DEFAULT);
    if (exists > 0) {
      Handle obj(H5Oopen(file_, prefix.c_str(), H5P_DEFAULT));
      if (!obj.ok() || H5Iget_type(obj) != H5I_GROUP)
        fail(path_, prefix, "exists but is not a group");
      continue;
    }
    Handle g(H5Gcreate2(file_, prefix.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    if (!g.ok()) fail(path_, prefix, "cannot create group");
  }
}

hid_t H5Writer::group_for(const std::string& dataset_path) {
  if (file_ < 0) fail(path_, dataset_path, "file is closed");
  const std::string p = normalize(dataset_path);
  if (p == "/") fail(path_, dataset_path, "a dataset needs a name");
  const std::string parent = p.substr(0, p.rfind('/'));
  ensure_group(parent.empty() ? "/" : parent);
  const hid_t g = H5Gopen2(file_, parent.empty() ? "/" : parent.c_str(), H5P_DEFAULT);
  if (g < 0) fail(path_, parent, "cannot open group");
  return g;
}

void H5Writer::write(const std::string& path, const std::vector<double>& data, std::size_t cols) {
  write_dataset(file_, path_, path, H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, data, cols, group_for(path));
}

void H5Writer::write(const std::string& path, const std::vector<std::int64_t>& data,
                     std::size_t cols) {
  write_dataset(file_, path_, path, H5T_NATIVE_INT64, H5T_STD_I64LE, data, cols, group_for(path));
}

void H5Writer::write(const std::string& path, const std::vector<std::int32_t>& data,
                     std::size_t cols) {
  write_dataset(file_, path_, path, H5T_NATIVE_INT32, H5T_STD_I32LE, data, cols, group_for(path));
}

namespace {

// Opens `object` for attribute writing, replacing an existing attribute `name`.
hid_t open_for_attribute(hid_t file, const std::string& fname, const std::string& object,
                         const std::string& name) {
  const std::string p = normalize(object);
  const hid_t obj = H5Oopen(file, p.c_str(), H5P_DEFAULT);
  if (obj < 0) fail(fname, p, "cannot open object for attribute '" + name + "'");
  if (H5Aexists(obj, name.c_str()) > 0 && H5Adelete(obj, name.c_str()) < 0) {
    H5Oclose(obj);
    fail(fname, p, "cannot replace attribute '" + name + "'");
  }
  return obj;
}

void write_attribute(hid_t obj, const std::string& fname, const std::string& object,
                     const std::string& name, hid_t file_type, hid_t mem_type, const void* value) {
  Handle guard(obj);
  Handle space(H5Screate(H5S_SCALAR));
  Handle attr(H5Acreate2(obj, name.c_str(), file_type, space, H5P_DEFAULT, H5P_DEFAULT));
  if (!attr.ok()) fail(fname, normalize(object), "cannot create attribute '" + name + "'");
  if (H5Awrite(attr, mem_type, value) < 0)
    fail(fname, normalize(object), "cannot write attribute '" + name + "'");
}

}  // namespace

void H5Writer::attribute(const std::string& object, const std::string& name,
                         const std::string& value) {
  if (file_ < 0) fail(path_, object, "file is closed");
  if (!link_exists(file_, object)) ensure_group(object);
  const hid_t obj = open_for_attribute(file_, path_, object, name);
  // Variable-length UTF-8 string: h5py reads it as str.
  Handle type(H5Tcopy(H5T_C_S1));
  H5Tset_size(type, H5T_VARIABLE);
  H5Tset_cset(type, H5T_CSET_UTF8);
  const char* ptr = value.c_str();
  write_attribute(obj, path_, object, name, type, type, &ptr);
}

void H5Writer::attribute(const std::string& object, const std::string& name, double value) {
  if (file_ < 0) fail(path_, object, "file is closed");
  if (!link_exists(file_, object)) ensure_group(object);
  write_attribute(open_for_attribute(file_, path_, object, name), path_, object, name,
                  H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &value);
}

void H5Writer::attribute(const std::string& object, const std::string& name, std::int64_t value) {
  if (file_ < 0) fail(path_, object, "file is closed");
  if (!link_exists(file_, object)) ensure_group(object);
  write_attribute(open_for_attribute(file_, path_, object, name), path_, object, name,
                  H5T_STD_I64LE, H5T_NATIVE_INT64, &value);
}

// ---- H5Reader ----------------------------------------------------------------------------

H5Reader::H5Reader(const std::string& path) : path_(path) {
  silence_hdf5();
  file_ = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file_ < 0) fail(path, "", "cannot open HDF5 file");
}

H5Reader::~H5Reader() {
  if (file_ >= 0) H5Fclose(file_);
}

bool H5Reader::exists(const std::string& path) const {
  return link_exists(file_, path);
}

namespace {

template <typename T>
std::vector<T> read_dataset(hid_t file, const std::string& fname, const std::string& path,
                            hid_t mem_type, H5T_class_t want, const char* what) {
  const std::string p = normalize(path);
  if (!link_exists(file, p)) fail(fname, p, "no such dataset");
  Handle ds(H5Dopen2(file, p.c_str(), H5P_DEFAULT));
  if (!ds.ok()) fail(fname, p, "cannot open dataset");
  Handle type(H5Dget_type(ds));
  const H5T_class_t cls = H5Tget_class(type);
  if (cls != want && !(want == H5T_FLOAT && cls == H5T_INTEGER))
    fail(fname, p, std::string("is not ") + what + " dataset");
  Handle space(H5Dget_space(ds));
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  if (n < 0) fail(fname, p, "cannot read dataspace");
  std::vector<T> out(static_cast<std::size_t>(n));
  if (n > 0 && H5Dread(ds, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    fail(fname, p, "cannot read dataset");
  return out;
}

hid_t open_attribute(hid_t file, const std::string& fname, const std::string& object,
                     const std::string& name) {
  const std::string p = normalize(object);
  if (!link_exists(file, p)) fail(fname, p, "no such object (reading attribute '" + name + "')");
  if (H5Aexists_by_name(file, p.c_str(), name.c_str(), H5P_DEFAULT) <= 0)
    fail(fname, p, "no attribute '" + name + "'");
  const hid_t attr = H5Aopen_by_name(file, p.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
  if (attr < 0) fail(fname, p, "cannot open attribute '" + name + "'");
  return attr;
}

}  // namespace

std::vector<double> H5Reader::read_double(const std::string& path) const {
  return read_dataset<double>(file_, path_, path, H5T_NATIVE_DOUBLE, H5T_FLOAT, "a numeric");
}

std::vector<std::int64_t> H5Reader::read_int(const std::string& path) const {
  return read_dataset<std::int64_t>(file_, path_, path, H5T_NATIVE_INT64, H5T_INTEGER,
                                    "an integer");
}

std::vector<std::size_t> H5Reader::shape(const std::string& path) const {
  const std::string p = normalize(path);
  if (!link_exists(file_, p)) fail(path_, p, "no such dataset");
  Handle ds(H5Dopen2(file_, p.c_str(), H5P_DEFAULT));
  if (!ds.ok()) fail(path_, p, "cannot open dataset");
  Handle space(H5Dget_space(ds));
  const int rank = H5Sget_simple_extent_ndims(space);
  if (rank < 0) fail(path_, p, "cannot read dataspace");
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  return std::vector<std::size_t>(dims.begin(), dims.end());
}

std::string H5Reader::read_string_attribute(const std::string& object,
                                            const std::string& name) const {
  Handle attr(open_attribute(file_, path_, object, name));
  Handle type(H5Aget_type(attr));
  if (H5Tget_class(type) != H5T_STRING)
    fail(path_, normalize(object), "attribute '" + name + "' is not a string");
  if (H5Tis_variable_str(type) > 0) {
    Handle mem(H5Tcopy(H5T_C_S1));
    H5Tset_size(mem, H5T_VARIABLE);
    H5Tset_cset(mem, H5Tget_cset(type));
    char* ptr = nullptr;
    if (H5Aread(attr, mem, &ptr) < 0)
      fail(path_, normalize(object), "cannot read attribute '" + name + "'");
    std::string out = ptr ? ptr : "";
    Handle space(H5Aget_space(attr));
    H5Dvlen_reclaim(mem, space, H5P_DEFAULT, &ptr);
    return out;
  }
  const std::size_t size = H5Tget_size(type);
  std::string buf(size, '\0');
  if (H5Aread(attr, type, buf.data()) < 0)
    fail(path_, normalize(object), "cannot read attribute '" + name + "'");
  const auto end = buf.find('\0');
  if (end != std::string::npos) buf.resize(end);
  while (!buf.empty() && buf.back() == ' ') buf.pop_back();  // space-padded strings
  return buf;
}

double H5Reader::read_double_attribute(const std::string& object, const std::string& name) const {
  Handle attr(open_attribute(file_, path_, object, name));
  double v = 0;
  if (H5Aread(attr, H5T_NATIVE_DOUBLE, &v) < 0)
    fail(path_, normalize(object), "cannot read attribute '" + name + "' as a number");
  return v;
}

std::int64_t H5Reader::read_int_attribute(const std::string& object,
                                          const std::string& name) const {
  Handle attr(open_attribute(file_, path_, object, name));
  Handle type(H5Aget_type(attr));
  if (H5Tget_class(type) != H5T_INTEGER)
    fail(path_, normalize(object), "attribute '" + name + "' is not an integer");
  std::int64_t v = 0;
  if (H5Aread(attr, H5T_NATIVE_INT64, &v) < 0)
    fail(path_, normalize(object), "cannot read attribute '" + name + "'");
  return v;
}

std::vector<std::string> H5Reader::list(const std::string& group) const {
  const std::string p = normalize(group);
  if (!link_exists(file_, p)) fail(path_, p, "no such group");
  Handle g(H5Gopen2(file_, p.c_str(), H5P_DEFAULT));
  if (!g.ok()) fail(path_, p, "is not a group");
  std::vector<std::string> names;
  hsize_t idx = 0;
  const herr_t rc = H5Literate(
      g, H5_INDEX_NAME, H5_ITER_INC, &idx,
      [](hid_t, const char* name, const H5L_info_t*, void* data) -> herr_t {
        static_cast<std::vector<std::string>*>(data)->push_back(name);
        return 0;
      },
      &names);
  if (rc < 0) fail(path_, p, "cannot list group");
  return names;
}

}  // namespace common
