// Small RAII layer over the HDF5 C API, for the dataset file and for anyone else's HDF5
// files (SOM maps, ESN models). Every failure becomes one InputError that names the file
// and the object, e.g. "data.h5: /frames: expected 2-D float32, got 1-D int64"; HDF5's own
// error printing is switched off.
//
//   h5::File file = h5::File::Create(out.temp_path(), "som.h5");
//   h5::WriteMatrix(file, "/arm/weights", weights_rowmajor);   // [units, dims] float32
//   h5::WriteStringListAttribute(file, "/", "feature_names", names);
//   file.Close();
//   ...
//   h5::File in = h5::File::OpenReadOnly("som.h5");
//   RowMatrixXf w = h5::Read2D<float>(in, "/arm/weights");
//
// Arrays are row-major (C order, as h5py/numpy see them): a 2-D dataset [rows, cols]
// stores row 0 first. Strings are fixed-length UTF-8, null-padded (h5py returns `bytes`;
// `.decode()` gives `str`); variable-length strings are refused when read (Utf8StringType).
//
// Every file is written in HDF5 1.10's format (superblock version 3, version-2 object
// headers, attributes kept in their object's header), whose metadata carry checksums that
// libhdf5 verifies when it loads them, before decoding them. Reading refuses, before
// libhdf5 decodes it, a file with an older superblock, and any object (group passed
// through, dataset, object whose attributes are read) with a version-1 header: libhdf5
// 1.10.8 decodes those unchecked and reads out of bounds on a damaged one (found by
// fuzzing the dataset reader). datasets/FORMAT.md, Checksums, says what is covered.
// The Debian HDF5 build is not thread-safe: use these from one thread at a time.
#pragma once

#include <hdf5.h>

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace nicobench::h5 {

// An HDF5 identifier that closes itself. Move-only.
template <herr_t (*CloseFn)(hid_t)>
class Id {
 public:
  Id() = default;
  explicit Id(hid_t id) : id_(id) {}
  ~Id() { Reset(); }
  Id(Id&& other) noexcept : id_(std::exchange(other.id_, H5I_INVALID_HID)) {}
  Id& operator=(Id&& other) noexcept {
    if (this != &other) {
      Reset();
      id_ = std::exchange(other.id_, H5I_INVALID_HID);
    }
    return *this;
  }
  Id(const Id&) = delete;
  Id& operator=(const Id&) = delete;

  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  // Gives up ownership without closing.
  hid_t Release() { return std::exchange(id_, H5I_INVALID_HID); }
  void Reset() {
    if (id_ >= 0) CloseFn(id_);
    id_ = H5I_INVALID_HID;
  }

 private:
  hid_t id_ = H5I_INVALID_HID;
};

using FileId = Id<H5Fclose>;
using GroupId = Id<H5Gclose>;
using DatasetId = Id<H5Dclose>;
using DataspaceId = Id<H5Sclose>;
using TypeId = Id<H5Tclose>;
using PropertyListId = Id<H5Pclose>;
using AttributeId = Id<H5Aclose>;

// Element types the array helpers support, and their names in messages.
enum class Element { kFloat32, kFloat64, kInt32, kInt64, kUint64 };
template <typename T>
struct ElementOf;
template <>
struct ElementOf<float> {
  static constexpr Element value = Element::kFloat32;
};
template <>
struct ElementOf<double> {
  static constexpr Element value = Element::kFloat64;
};
template <>
struct ElementOf<std::int32_t> {
  static constexpr Element value = Element::kInt32;
};
template <>
struct ElementOf<std::int64_t> {
  static constexpr Element value = Element::kInt64;
};
template <>
struct ElementOf<std::uint64_t> {
  static constexpr Element value = Element::kUint64;
};
std::string_view ElementName(Element element);  // "float32", "int64", ...

// Files of this superblock version or later carry checksums (HDF5 1.10's format).
inline constexpr int kChecksummedSuperblockVersion = 3;

// The superblock version of an HDF5 file, read from its bytes without libhdf5 (the
// signature at offset 0, 512, 1024, ...), or -1 if it has no HDF5 signature.
// @throws InputError if the file cannot be read.
int SuperblockVersion(const std::filesystem::path& path);

// An open HDF5 file. `name()` is what error messages call it (by default the path; a writer
// that writes to a temporary file passes the final name).
class File {
 public:
  // Creates (truncates) `path`. @throws InputError if it cannot.
  static File Create(const std::filesystem::path& path, std::string name = {});
  // Opens an existing file. @throws InputError if it is missing, not HDF5, truncated, or
  // older than HDF5 1.10's checksummed format (superblock < 3, version-1 root header).
  static File OpenReadOnly(const std::filesystem::path& path, std::string name = {});
  static File OpenReadWrite(const std::filesystem::path& path, std::string name = {});

  File(File&&) noexcept = default;
  File& operator=(File&&) noexcept = default;
  ~File() = default;

  hid_t id() const { return id_.get(); }
  const std::string& name() const { return name_; }
  const std::filesystem::path& path() const { return path_; }

  // Flushes and closes the file. @throws InputError if HDF5 reports a failure (disk full).
  void Close();

  // True if `object_path` ("/trials/start") names an existing object, also when
  // intermediate groups are missing (then false). @throws InputError if a link on the way
  // is not a hard link or a group on the way has a version-1 (unchecksummed) header.
  bool Exists(std::string_view object_path) const;
  // Creates `group_path` and any missing parents; no-op if it exists.
  void CreateGroup(std::string_view group_path);
  // Creates the missing groups above `object_path` ("/trials" for "/trials/start").
  void CreateParentGroups(std::string_view object_path);
  // Opens a dataset. @throws InputError "<file>: <path>: missing dataset".
  DatasetId OpenDataset(std::string_view path) const;
  // Shape of a dataset (any rank). @throws InputError if missing.
  std::vector<hsize_t> Shape(std::string_view path) const;
  // "<file>: <object_path>", the prefix of every message about that object.
  std::string Where(std::string_view object_path) const;

 private:
  File(FileId id, std::filesystem::path path, std::string name);
  FileId id_;
  std::filesystem::path path_;
  std::string name_;
};

// Options for datasets written in one go. chunk_rows == 0 means contiguous storage
// (deflate then must be 0).
struct ArrayOptions {
  hsize_t chunk_rows = 0;
  int deflate_level = 0;  // 0..9; level 1 at most is sensible for simulated signals
  // HDF5's Fletcher-32 filter: a checksum per chunk, verified on every read, so that a
  // flipped bit fails to read instead of passing as data. Needs chunk_rows > 0.
  bool checksum = false;
};

namespace internal {
void WriteArray(File& file, std::string_view path, Element element, const void* data,
                const std::vector<hsize_t>& dims, const ArrayOptions& options);
// Checks rank and element type, returns the dims. @throws InputError otherwise.
std::vector<hsize_t> CheckArray(const File& file, std::string_view path, Element element, int rank);
void ReadArray(const File& file, std::string_view path, Element element, void* out);
void ReadRows(const File& file, std::string_view path, Element element, hsize_t begin,
              hsize_t count, void* out);
void WriteRows(File& file, std::string_view path, Element element, hsize_t begin, hsize_t count,
               const void* data);
}  // namespace internal

// Writes a 1-D array. @pre the dataset does not exist yet.
template <typename T>
void Write1D(File& file, std::string_view path, std::span<const T> values,
             const ArrayOptions& options = {}) {
  internal::WriteArray(file, path, ElementOf<T>::value, values.data(), {values.size()}, options);
}
template <typename T>
void Write1D(File& file, std::string_view path, const std::vector<T>& values,
             const ArrayOptions& options = {}) {
  Write1D(file, path, std::span<const T>(values), options);
}

// Writes a 2-D array [rows, cols] from row-major `data` (rows * cols values).
template <typename T>
void Write2D(File& file, std::string_view path, const T* data, hsize_t rows, hsize_t cols,
             const ArrayOptions& options = {}) {
  internal::WriteArray(file, path, ElementOf<T>::value, data, {rows, cols}, options);
}

// Writes any Eigen matrix as [rows, cols] (element (i, j) at row i, column j of the
// dataset, whatever the matrix's storage order; column-major input is copied once).
template <typename Derived>
void WriteMatrix(File& file, std::string_view path, const Eigen::MatrixBase<Derived>& matrix,
                 const ArrayOptions& options = {}) {
  using T = typename Derived::Scalar;
  const Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> row_major = matrix;
  Write2D<T>(file, path, row_major.data(), static_cast<hsize_t>(row_major.rows()),
             static_cast<hsize_t>(row_major.cols()), options);
}

// Reads a 1-D array. @throws InputError if missing, not 1-D, or not of type T.
template <typename T>
std::vector<T> Read1D(const File& file, std::string_view path) {
  const auto dims = internal::CheckArray(file, path, ElementOf<T>::value, 1);
  std::vector<T> values(dims[0]);
  internal::ReadArray(file, path, ElementOf<T>::value, values.data());
  return values;
}

// Reads a 2-D array [rows, cols] into a row-major matrix. @throws InputError if missing,
// not 2-D, or not of type T.
template <typename T>
Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> Read2D(const File& file,
                                                                         std::string_view path) {
  const auto dims = internal::CheckArray(file, path, ElementOf<T>::value, 2);
  Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> matrix(
      static_cast<Eigen::Index>(dims[0]), static_cast<Eigen::Index>(dims[1]));
  internal::ReadArray(file, path, ElementOf<T>::value, matrix.data());
  return matrix;
}

// Reads rows [begin, begin + count) of a 1-D or 2-D array of type T into `out`
// (count * cols values, row-major). @throws InputError if out of range or mistyped.
template <typename T>
void ReadRows(const File& file, std::string_view path, hsize_t begin, hsize_t count, T* out) {
  internal::ReadRows(file, path, ElementOf<T>::value, begin, count, out);
}

// An array of its final size, written later row range by row range (WriteRows), so that
// no one needs all of it at once. A 1-D ([dims[0]]) or 2-D ([dims[0], dims[1]]) contiguous
// dataset, like Write1D/Write2D's without options; its storage is allocated now, at the
// place in the file that a Write1D/Write2D at this point would give it, so that writing it
// in parts gives the same file as writing it in one go. @pre the dataset does not exist.
void CreateArray(File& file, std::string_view path, Element element,
                 const std::vector<hsize_t>& dims);

// Writes rows [begin, begin + count) of an existing 1-D or 2-D array of type T from `data`
// (count * cols values, row-major). @throws InputError if out of range or mistyped.
template <typename T>
void WriteRows(File& file, std::string_view path, hsize_t begin, hsize_t count, const T* data) {
  internal::WriteRows(file, path, ElementOf<T>::value, begin, count, data);
}

// A chunked 1-D ([n]) or 2-D ([n, cols]) dataset with an unlimited first dimension that
// grows by appending rows: streaming without holding the whole array.
class AppendableArray {
 public:
  // cols == 0 makes a 1-D array. chunk_rows > 0 (options.chunk_rows is ignored).
  // @pre the dataset does not exist yet.
  AppendableArray(File& file, std::string_view path, Element element, hsize_t cols,
                  hsize_t chunk_rows, const ArrayOptions& options = {});
  // Appends `count` rows from `data` (count * max(cols, 1) values of the element type).
  void Append(const void* data, hsize_t count);
  template <typename T>
  void Append(std::span<const T> values) {
    CheckElement(ElementOf<T>::value);
    Append(values.data(), values.size() / (cols_ == 0 ? 1 : cols_));
  }
  hsize_t rows() const { return rows_; }
  hsize_t cols() const { return cols_; }

 private:
  void CheckElement(Element element) const;
  const File* file_;
  std::string path_;
  Element element_;
  hsize_t cols_;
  hsize_t rows_ = 0;
  DatasetId dataset_;
};

// Virtual datasets (HDF5 1.10 VDS): a dataset whose rows are other files' datasets, read
// through HDF5 as if they were stored here. `file` names the source as written into the
// mapping; a relative name is looked up beside the virtual file first (HDF5's rule).
struct VirtualSource {
  std::string file;
  std::string dataset;  // "/frames"
  hsize_t rows = 0;     // the source's rows, mapped one source after another
};
// Creates `path` [sum of rows, cols] (cols == 0: 1-D [sum of rows]) of `element`, rows of the
// sources in order. The sources need not exist yet. @pre `path` does not exist.
void WriteVirtualRows(File& file, std::string_view path, Element element, hsize_t cols,
                      const std::vector<VirtualSource>& sources);
// The source file names of a virtual dataset as stored (empty: `path` is not virtual).
std::vector<std::string> VirtualSourceFiles(const File& file, std::string_view path);

// Variable-length UTF-8 string lists (h5py: an array of `str` after .asstr(), or of
// bytes/str objects depending on the h5py version; attributes come back as `str`).
void WriteStrings(File& file, std::string_view path, const std::vector<std::string>& values);
std::vector<std::string> ReadStrings(const File& file, std::string_view path);

// Attributes on the object at `object_path` ("/" for the file itself). Writing replaces an
// existing attribute of that name. Reading @throws InputError if the object or attribute
// is missing or of the wrong kind; integer attributes of any integer type convert.
bool HasAttribute(const File& file, std::string_view object_path, std::string_view name);
void WriteIntAttribute(File& file, std::string_view object_path, std::string_view name,
                       std::int64_t value);
void WriteUint64Attribute(File& file, std::string_view object_path, std::string_view name,
                          std::uint64_t value);
void WriteDoubleAttribute(File& file, std::string_view object_path, std::string_view name,
                          double value);
void WriteStringAttribute(File& file, std::string_view object_path, std::string_view name,
                          std::string_view value);
void WriteStringListAttribute(File& file, std::string_view object_path, std::string_view name,
                              const std::vector<std::string>& values);
std::int64_t ReadIntAttribute(const File& file, std::string_view object_path,
                              std::string_view name);
std::uint64_t ReadUint64Attribute(const File& file, std::string_view object_path,
                                  std::string_view name);
double ReadDoubleAttribute(const File& file, std::string_view object_path, std::string_view name);
std::string ReadStringAttribute(const File& file, std::string_view object_path,
                                std::string_view name);
std::vector<std::string> ReadStringListAttribute(const File& file, std::string_view object_path,
                                                 std::string_view name);

// Checks the root attributes of a nicobench file: `format_version` == version first (an
// older version may hold strings this code does not read), then `format` == format.
// @throws InputError "FILE: format_version: expected V, got N (...)" or
// "FILE: not a <description> (root attribute format: expected \"<format>\")".
void RequireFormat(const File& file, std::string_view format, std::int64_t version,
                   std::string_view description);

}  // namespace nicobench::h5
