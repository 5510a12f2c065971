#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <hdf5.h>

namespace common {

// Thin RAII writer over the HDF5 C API (Debian's libhdf5-dev 1.10). Datasets are 1-D
// (or 2-D with `cols`) contiguous arrays; groups are created on demand from '/'-paths.
// Files are readable by h5py and by ParaView through the XDMF index we write beside them.
class H5Writer {
 public:
  explicit H5Writer(const std::string& path);  // truncates; throws RunError on failure
  ~H5Writer();
  H5Writer(const H5Writer&) = delete;
  H5Writer& operator=(const H5Writer&) = delete;

  void write(const std::string& path, const std::vector<double>& data, std::size_t cols = 1);
  void write(const std::string& path, const std::vector<std::int64_t>& data, std::size_t cols = 1);
  void write(const std::string& path, const std::vector<std::int32_t>& data, std::size_t cols = 1);
  // Attributes on a group or dataset ("/" for the root). The object must exist (groups are
  // created when missing).
  void attribute(const std::string& object, const std::string& name, const std::string& value);
  void attribute(const std::string& object, const std::string& name, double value);
  void attribute(const std::string& object, const std::string& name, std::int64_t value);
  void close();

 private:
  hid_t group_for(const std::string& dataset_path);  // creates parents
  void ensure_group(const std::string& group_path);
  hid_t file_ = -1;
  std::string path_;
};

// Reader used by tests and later stages.
class H5Reader {
 public:
  explicit H5Reader(const std::string& path);  // throws RunError
  ~H5Reader();
  H5Reader(const H5Reader&) = delete;
  H5Reader& operator=(const H5Reader&) = delete;
  bool exists(const std::string& path) const;
  std::vector<double> read_double(const std::string& path) const;
  std::vector<std::int64_t> read_int(const std::string& path) const;
  std::string read_string_attribute(const std::string& object, const std::string& name) const;
  double read_double_attribute(const std::string& object, const std::string& name) const;
  std::int64_t read_int_attribute(const std::string& object, const std::string& name) const;
  std::vector<std::size_t> shape(const std::string& path) const;  // dataset dimensions
  std::vector<std::string> list(const std::string& group) const;  // member names

 private:
  hid_t file_ = -1;
  std::string path_;
};

}  // namespace common
