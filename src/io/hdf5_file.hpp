#pragma once
/// A thin RAII layer over the HDF5 C API for superdem's files: whole datasets of doubles,
/// 32/64-bit integers and strings, and scalar attributes. Every failure becomes a
/// superdem::Error naming the file and the object, never an HDF5 error stack on stderr.
/// Datasets are written contiguous and read back whole; shapes are (rows, columns).
#include <hdf5.h>

#include <cstdint>
#include <string>
#include <vector>

namespace superdem {

class Hdf5File {
 public:
  enum class Mode { create, read };
  Hdf5File(const std::string& path, Mode mode);
  ~Hdf5File();
  Hdf5File(const Hdf5File&) = delete;
  Hdf5File& operator=(const Hdf5File&) = delete;

  const std::string& path() const { return path_; }
  void create_group(const std::string& name);
  bool exists(const std::string& name) const;

  void write(const std::string& name, const std::vector<double>& data, std::size_t columns = 1);
  void write(const std::string& name, const std::vector<std::int64_t>& data, std::size_t columns = 1);
  void write(const std::string& name, const std::vector<std::int32_t>& data, std::size_t columns = 1);
  void write_string(const std::string& name, const std::string& text);

  /// Reads a whole dataset; throws if the dataset is missing, of another type, or its column
  /// count differs from `columns`.
  std::vector<double> read_doubles(const std::string& name, std::size_t columns = 1) const;
  std::vector<std::int64_t> read_int64(const std::string& name, std::size_t columns = 1) const;
  std::vector<std::int32_t> read_int32(const std::string& name, std::size_t columns = 1) const;
  std::string read_string(const std::string& name) const;

  void set_attribute(const std::string& name, const std::string& value);
  void set_attribute(const std::string& name, std::int64_t value);
  void set_attribute(const std::string& name, double value);
  bool has_attribute(const std::string& name) const;
  std::string string_attribute(const std::string& name) const;
  std::int64_t int_attribute(const std::string& name) const;
  double double_attribute(const std::string& name) const;

 private:
  template <class T>
  void write_array(const std::string& name, hid_t type, const std::vector<T>& data, std::size_t columns);
  template <class T>
  std::vector<T> read_array(const std::string& name, hid_t type, H5T_class_t cls, std::size_t size,
                            std::size_t columns) const;
  [[noreturn]] void fail(const std::string& object, const std::string& what) const;
  std::string path_;
  hid_t file_ = -1;
};

}  // namespace superdem
