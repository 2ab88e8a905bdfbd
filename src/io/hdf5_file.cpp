#include "io/hdf5_file.hpp"

#include "io/error.hpp"

namespace superdem {

namespace {

/// HDF5 prints its error stack by default; superdem reports its own one-line errors.
struct SilenceHdf5 {
  SilenceHdf5() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }
};
const SilenceHdf5 silence;

struct Handle {
  hid_t id;
  herr_t (*close)(hid_t);
  ~Handle() {
    if (id >= 0) close(id);
  }
};

hid_t string_type(std::size_t length) {
  const hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, std::max<std::size_t>(1, length));
  H5Tset_strpad(t, H5T_STR_NULLPAD);
  return t;
}

}  // namespace

Hdf5File::Hdf5File(const std::string& path, Mode mode) : path_(path) {
  if (mode == Mode::create) {
    file_ = H5Fcreate(path.c_str(), H5F_ACC_EXCL, H5P_DEFAULT, H5P_DEFAULT);
    if (file_ < 0) fail("", "cannot create the HDF5 file (does it exist already?)");
  } else {
    if (H5Fis_hdf5(path.c_str()) <= 0) fail("", "not a readable HDF5 file (missing, truncated or foreign)");
    file_ = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (file_ < 0) fail("", "cannot open the HDF5 file (damaged?)");
  }
}

Hdf5File::~Hdf5File() {
  if (file_ >= 0) H5Fclose(file_);
}

void Hdf5File::fail(const std::string& object, const std::string& what) const {
  throw Error(object.empty() ? path_ : path_ + ":" + object, what);
}

void Hdf5File::create_group(const std::string& name) {
  const hid_t g = H5Gcreate2(file_, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (g < 0) fail(name, "cannot create the group");
  H5Gclose(g);
}

bool Hdf5File::exists(const std::string& name) const { return H5Lexists(file_, name.c_str(), H5P_DEFAULT) > 0; }

template <class T>
void Hdf5File::write_array(const std::string& name, hid_t type, const std::vector<T>& data, std::size_t columns) {
  const hsize_t dims[2] = {columns ? data.size() / columns : 0, columns};
  Handle space{H5Screate_simple(columns == 1 ? 1 : 2, dims, nullptr), H5Sclose};
  Handle set{H5Dcreate2(file_, name.c_str(), type, space.id, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose};
  if (set.id < 0) fail(name, "cannot create the dataset");
  if (!data.empty() && H5Dwrite(set.id, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()) < 0)
    fail(name, "cannot write the dataset");
}

void Hdf5File::write(const std::string& name, const std::vector<double>& d, std::size_t c) {
  write_array(name, H5T_NATIVE_DOUBLE, d, c);
}
void Hdf5File::write(const std::string& name, const std::vector<std::int64_t>& d, std::size_t c) {
  write_array(name, H5T_NATIVE_INT64, d, c);
}
void Hdf5File::write(const std::string& name, const std::vector<std::int32_t>& d, std::size_t c) {
  write_array(name, H5T_NATIVE_INT32, d, c);
}

void Hdf5File::write_string(const std::string& name, const std::string& text) {
  Handle type{string_type(text.size()), H5Tclose};
  Handle space{H5Screate(H5S_SCALAR), H5Sclose};
  Handle set{H5Dcreate2(file_, name.c_str(), type.id, space.id, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose};
  if (set.id < 0 || H5Dwrite(set.id, type.id, H5S_ALL, H5S_ALL, H5P_DEFAULT, text.data()) < 0)
    fail(name, "cannot write the string");
}

template <class T>
std::vector<T> Hdf5File::read_array(const std::string& name, hid_t type, H5T_class_t cls, std::size_t size,
                                    std::size_t columns) const {
  if (!exists(name)) fail(name, "missing dataset");
  Handle set{H5Dopen2(file_, name.c_str(), H5P_DEFAULT), H5Dclose};
  if (set.id < 0) fail(name, "cannot open the dataset");
  Handle file_type{H5Dget_type(set.id), H5Tclose};
  if (H5Tget_class(file_type.id) != cls || H5Tget_size(file_type.id) != size) fail(name, "unexpected data type");
  Handle space{H5Dget_space(set.id), H5Sclose};
  hsize_t dims[2] = {0, 1};
  const int rank = H5Sget_simple_extent_dims(space.id, dims, nullptr);
  if (rank < 1 || rank > 2 || (rank == 2 ? dims[1] : 1) != columns)
    fail(name, "unexpected shape (expected " + std::to_string(columns) + " columns)");
  std::vector<T> out(dims[0] * columns);
  if (!out.empty() && H5Dread(set.id, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    fail(name, "cannot read the dataset (damaged?)");
  return out;
}

std::vector<double> Hdf5File::read_doubles(const std::string& name, std::size_t c) const {
  return read_array<double>(name, H5T_NATIVE_DOUBLE, H5T_FLOAT, sizeof(double), c);
}
std::vector<std::int64_t> Hdf5File::read_int64(const std::string& name, std::size_t c) const {
  return read_array<std::int64_t>(name, H5T_NATIVE_INT64, H5T_INTEGER, 8, c);
}
std::vector<std::int32_t> Hdf5File::read_int32(const std::string& name, std::size_t c) const {
  return read_array<std::int32_t>(name, H5T_NATIVE_INT32, H5T_INTEGER, 4, c);
}

std::string Hdf5File::read_string(const std::string& name) const {
  if (!exists(name)) fail(name, "missing dataset");
  Handle set{H5Dopen2(file_, name.c_str(), H5P_DEFAULT), H5Dclose};
  Handle type{H5Dget_type(set.id), H5Tclose};
  if (set.id < 0 || H5Tget_class(type.id) != H5T_STRING) fail(name, "not a string dataset");
  std::string text(H5Tget_size(type.id), '\0');
  if (H5Dread(set.id, type.id, H5S_ALL, H5S_ALL, H5P_DEFAULT, text.data()) < 0) fail(name, "cannot read the string");
  while (!text.empty() && text.back() == '\0') text.pop_back();
  return text;
}

void Hdf5File::set_attribute(const std::string& name, const std::string& value) {
  Handle type{string_type(value.size()), H5Tclose};
  Handle space{H5Screate(H5S_SCALAR), H5Sclose};
  Handle a{H5Acreate2(file_, name.c_str(), type.id, space.id, H5P_DEFAULT, H5P_DEFAULT), H5Aclose};
  if (a.id < 0 || H5Awrite(a.id, type.id, value.data()) < 0) fail("@" + name, "cannot write the attribute");
}

void Hdf5File::set_attribute(const std::string& name, std::int64_t value) {
  Handle space{H5Screate(H5S_SCALAR), H5Sclose};
  Handle a{H5Acreate2(file_, name.c_str(), H5T_NATIVE_INT64, space.id, H5P_DEFAULT, H5P_DEFAULT), H5Aclose};
  if (a.id < 0 || H5Awrite(a.id, H5T_NATIVE_INT64, &value) < 0) fail("@" + name, "cannot write the attribute");
}

void Hdf5File::set_attribute(const std::string& name, double value) {
  Handle space{H5Screate(H5S_SCALAR), H5Sclose};
  Handle a{H5Acreate2(file_, name.c_str(), H5T_NATIVE_DOUBLE, space.id, H5P_DEFAULT, H5P_DEFAULT), H5Aclose};
  if (a.id < 0 || H5Awrite(a.id, H5T_NATIVE_DOUBLE, &value) < 0) fail("@" + name, "cannot write the attribute");
}

bool Hdf5File::has_attribute(const std::string& name) const { return H5Aexists(file_, name.c_str()) > 0; }

std::string Hdf5File::string_attribute(const std::string& name) const {
  if (!has_attribute(name)) fail("@" + name, "missing attribute");
  Handle a{H5Aopen(file_, name.c_str(), H5P_DEFAULT), H5Aclose};
  Handle type{H5Aget_type(a.id), H5Tclose};
  if (H5Tget_class(type.id) != H5T_STRING) fail("@" + name, "not a string attribute");
  std::string text(H5Tget_size(type.id), '\0');
  if (H5Aread(a.id, type.id, text.data()) < 0) fail("@" + name, "cannot read the attribute");
  while (!text.empty() && text.back() == '\0') text.pop_back();
  return text;
}

std::int64_t Hdf5File::int_attribute(const std::string& name) const {
  if (!has_attribute(name)) fail("@" + name, "missing attribute");
  Handle a{H5Aopen(file_, name.c_str(), H5P_DEFAULT), H5Aclose};
  std::int64_t v = 0;
  if (H5Aread(a.id, H5T_NATIVE_INT64, &v) < 0) fail("@" + name, "cannot read the attribute");
  return v;
}

double Hdf5File::double_attribute(const std::string& name) const {
  if (!has_attribute(name)) fail("@" + name, "missing attribute");
  Handle a{H5Aopen(file_, name.c_str(), H5P_DEFAULT), H5Aclose};
  double v = 0;
  if (H5Aread(a.id, H5T_NATIVE_DOUBLE, &v) < 0) fail("@" + name, "cannot read the attribute");
  return v;
}

}  // namespace superdem
