#include "datasets/hdf5_file.h"

#include <algorithm>
#include <cstring>
#include <fstream>
#include <functional>
#include <sstream>

#include "core/common/check.h"
#include "core/common/input_file.h"
#include "core/common/memory_estimate.h"

namespace nicobench::h5 {
namespace {

// HDF5 prints its error stack to stderr by default; we report our own messages instead.
void SilenceHdf5Errors() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

herr_t InnermostError(unsigned n, const H5E_error2_t* error, void* client) {
  if (n == 0 && error->desc != nullptr) *static_cast<std::string*>(client) = error->desc;
  return 0;
}

// The most specific message on HDF5's error stack (or ""), then clears the stack. On one
// line: HDF5's own text has newlines (a failed write lists its arguments on a second line).
std::string Hdf5Detail() {
  std::string detail;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, InnermostError, &detail);
  H5Eclear2(H5E_DEFAULT);
  std::string line;
  for (char c : detail) {
    const bool space = c == '\n' || c == '\r' || c == '\t' || c == ' ';
    if (space && (line.empty() || line.back() == ' ')) continue;
    line += space ? ' ' : c;
  }
  while (!line.empty() && line.back() == ' ') line.pop_back();
  return line;
}

std::string WithDetail(std::string_view what) {
  std::string message(what);
  const std::string detail = Hdf5Detail();
  if (!detail.empty()) message += " (HDF5: " + detail + ")";
  return message;
}

hid_t MemoryType(Element element) {
  switch (element) {
    case Element::kFloat32:
      return H5T_NATIVE_FLOAT;
    case Element::kFloat64:
      return H5T_NATIVE_DOUBLE;
    case Element::kInt32:
      return H5T_NATIVE_INT32;
    case Element::kInt64:
      return H5T_NATIVE_INT64;
    case Element::kUint64:
      return H5T_NATIVE_UINT64;
  }
  NB_DEMAND(false);
  return H5I_INVALID_HID;
}

// Little-endian IEEE / two's complement on disk, whatever the host.
hid_t FileType(Element element) {
  switch (element) {
    case Element::kFloat32:
      return H5T_IEEE_F32LE;
    case Element::kFloat64:
      return H5T_IEEE_F64LE;
    case Element::kInt32:
      return H5T_STD_I32LE;
    case Element::kInt64:
      return H5T_STD_I64LE;
    case Element::kUint64:
      return H5T_STD_U64LE;
  }
  NB_DEMAND(false);
  return H5I_INVALID_HID;
}

// "float32", "int64", "uint8", "string", "compound", ... for a stored type.
std::string DescribeType(hid_t type) {
  const H5T_class_t type_class = H5Tget_class(type);
  const size_t bytes = H5Tget_size(type);
  switch (type_class) {
    case H5T_FLOAT:
      return "float" + std::to_string(8 * bytes);
    case H5T_INTEGER:
      return std::string(H5Tget_sign(type) == H5T_SGN_NONE ? "uint" : "int") +
             std::to_string(8 * bytes);
    case H5T_STRING:
      return H5Tis_variable_str(type) > 0 ? "variable-length string" : "fixed-length string";
    case H5T_COMPOUND:
      return "compound";
    case H5T_ENUM:
      return "enum";
    case H5T_ARRAY:
      return "array";
    case H5T_VLEN:
      return "vlen";
    default:
      return "other type";
  }
}

bool Matches(hid_t type, Element element) {
  const H5T_class_t type_class = H5Tget_class(type);
  const size_t bytes = H5Tget_size(type);
  switch (element) {
    case Element::kFloat32:
      return type_class == H5T_FLOAT && bytes == 4;
    case Element::kFloat64:
      return type_class == H5T_FLOAT && bytes == 8;
    case Element::kInt32:
      return type_class == H5T_INTEGER && bytes == 4 && H5Tget_sign(type) == H5T_SGN_2;
    case Element::kInt64:
      return type_class == H5T_INTEGER && bytes == 8 && H5Tget_sign(type) == H5T_SGN_2;
    case Element::kUint64:
      return type_class == H5T_INTEGER && bytes == 8 && H5Tget_sign(type) == H5T_SGN_NONE;
  }
  return false;
}

std::vector<hsize_t> SpaceDims(hid_t space) {
  const int rank = H5Sget_simple_extent_ndims(space);
  std::vector<hsize_t> dims(rank > 0 ? rank : 0);
  if (rank > 0) H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  return dims;
}

std::string DescribeShape(const std::vector<hsize_t>& dims) {
  if (dims.empty()) return "scalar";
  std::ostringstream out;
  out << dims.size() << "-D [";
  for (size_t i = 0; i < dims.size(); ++i) out << (i ? ", " : "") << dims[i];
  out << "]";
  return out.str();
}

// Fixed-length UTF-8 strings, null-padded, as wide as the longest value (at least 1 byte).
// They are stored inline, so reading them never follows a global-heap reference: libhdf5
// 1.10's global-heap reader crashes on damaged references (found by fuzzing) instead of
// returning an error, so variable-length strings are neither written nor read.
TypeId Utf8StringType(size_t width) {
  TypeId type(H5Tcopy(H5T_C_S1));
  H5Tset_size(type.get(), width > 0 ? width : 1);
  H5Tset_strpad(type.get(), H5T_STR_NULLPAD);
  H5Tset_cset(type.get(), H5T_CSET_UTF8);
  return type;
}

// The values packed into one buffer of `type`'s width each, null-padded.
std::vector<char> PackStrings(const std::vector<std::string>& values, hid_t type) {
  const size_t width = H5Tget_size(type);
  std::vector<char> buffer(width * std::max<size_t>(values.size(), 1), '\0');
  for (size_t i = 0; i < values.size(); ++i) {
    std::copy(values[i].begin(), values[i].end(), buffer.begin() + i * width);
  }
  return buffer;
}

size_t LongestLength(const std::vector<std::string>& values) {
  size_t longest = 0;
  for (const auto& value : values) longest = std::max(longest, value.size());
  return longest;
}

// Object creation (file root, groups, datasets) for format 3. Attributes stay in their
// object's header however many there are (HDF5 moves more than 8 into "dense" storage by
// default, a fractal heap whose objects over 4 KiB are stored without a checksum), so every
// attribute is covered by the header's checksum; one attribute message is limited to 64 KiB,
// ours are far smaller. No access or modification times (version-2 headers would store
// them), so equal content gives equal bytes.
void ChecksummedObjectCreation(hid_t object_creation) {
  constexpr unsigned kMaxCompact = 65535;  // the largest HDF5 accepts (H5O_MAX_CRT_ORDER_IDX)
  H5Pset_attr_phase_change(object_creation, kMaxCompact, 0);
  H5Pset_obj_track_times(object_creation, 0);
}

// Link-creation property list that creates missing parent groups.
PropertyListId IntermediateGroups() {
  PropertyListId lcpl(H5Pcreate(H5P_LINK_CREATE));
  H5Pset_create_intermediate_group(lcpl.get(), 1);
  return lcpl;
}

// Dataset creation of format 3.
PropertyListId DatasetCreation() {
  PropertyListId dcpl(H5Pcreate(H5P_DATASET_CREATE));
  ChecksummedObjectCreation(dcpl.get());
  return dcpl;
}

PropertyListId StrongCloseAccess() {
  // STRONG: H5Fclose really closes (and flushes) the file even if an object id is still open,
  // so a committed file is always complete.
  PropertyListId fapl(H5Pcreate(H5P_FILE_ACCESS));
  H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_STRONG);
  return fapl;
}

// Format 3: HDF5 1.10's file format exactly (superblock version 3, version-2 object
// headers, version-4 layouts with checksummed chunk indexes). Its metadata carry Jenkins
// lookup3 checksums that libhdf5 verifies when it loads them, before decoding.
PropertyListId ChecksummedFormatAccess() {
  PropertyListId fapl = StrongCloseAccess();
  H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V110, H5F_LIBVER_V110);
  return fapl;
}

PropertyListId ChecksummedFileCreation() {
  PropertyListId fcpl(H5Pcreate(H5P_FILE_CREATE));
  ChecksummedObjectCreation(fcpl.get());  // the root group
  return fcpl;
}

PropertyListId ChecksummedGroupCreation() {
  PropertyListId gcpl(H5Pcreate(H5P_GROUP_CREATE));
  ChecksummedObjectCreation(gcpl.get());
  return gcpl;
}

// Reads fixed-length strings; variable-length ones are refused (see Utf8StringType), with
// `where` naming the object. Returns false when the read itself fails.
bool ReadStringData(hid_t type, size_t count, const std::string& where,
                    const std::function<herr_t(hid_t, void*)>& read,
                    std::vector<std::string>& values) {
  NB_THROW_UNLESS(H5Tis_variable_str(type) <= 0,
                  where << ": expected fixed-length strings, got variable-length strings "
                           "(not read: see datasets/FORMAT.md, Strings)");
  values.clear();
  if (count == 0) return true;
  const TypeId memory(H5Tcopy(type));
  const size_t width = H5Tget_size(type);
  std::vector<char> buffer(width * count, '\0');
  if (read(memory.get(), buffer.data()) < 0) return false;
  values.reserve(count);
  for (size_t i = 0; i < count; ++i) {
    const char* begin = buffer.data() + i * width;
    values.emplace_back(begin, strnlen(begin, width));
  }
  return true;
}

}  // namespace

std::string_view ElementName(Element element) {
  switch (element) {
    case Element::kFloat32:
      return "float32";
    case Element::kFloat64:
      return "float64";
    case Element::kInt32:
      return "int32";
    case Element::kInt64:
      return "int64";
    case Element::kUint64:
      return "uint64";
  }
  return "?";
}

// ---------------------------------------------------------------------------------------
// File

File::File(FileId id, std::filesystem::path path, std::string name)
    : id_(std::move(id)), path_(std::move(path)), name_(std::move(name)) {}

File File::Create(const std::filesystem::path& path, std::string name) {
  SilenceHdf5Errors();
  if (name.empty()) name = path.string();
  const PropertyListId fapl = ChecksummedFormatAccess();
  const PropertyListId fcpl = ChecksummedFileCreation();
  FileId id(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl.get(), fapl.get()));
  NB_THROW_UNLESS(id.valid(), WithDetail(name + ": cannot create HDF5 file"));
  return File(std::move(id), path, std::move(name));
}

int SuperblockVersion(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  NB_THROW_UNLESS(in.good(), path.string() << ": cannot read");
  in.seekg(0, std::ios::end);
  const auto size = static_cast<std::uint64_t>(in.tellg());
  // HDF5 looks for its signature at 0, 512, 1024, 2048, ... (a user block may precede it);
  // the superblock's version byte follows the 8-byte signature.
  constexpr char kSignature[8] = {'\x89', 'H', 'D', 'F', '\r', '\n', '\x1a', '\n'};
  for (std::uint64_t offset = 0; offset + 9 <= size; offset = offset == 0 ? 512 : 2 * offset) {
    char bytes[9];
    in.seekg(static_cast<std::streamoff>(offset));
    if (!in.read(bytes, sizeof(bytes))) break;
    if (std::memcmp(bytes, kSignature, sizeof(kSignature)) == 0) {
      return static_cast<unsigned char>(bytes[8]);
    }
  }
  return -1;
}

namespace {

void RequireChecksummedSuperblock(int version, const std::string& name) {
  NB_THROW_UNLESS(version >= kChecksummedSuperblockVersion,
                  name << ": expected HDF5 metadata with checksums (superblock version "
                       << kChecksummedSuperblockVersion << ", nicobench format_version 3), got "
                       << "superblock version " << version
                       << " (an older nicobench's file, or another program's: not read; "
                          "regenerate it with this nicobench)");
}

// Version-2 object headers carry a checksum that libhdf5 verifies when it loads them;
// version-1 headers do not, and their messages are decoded unchecked. Checked before the
// object is opened, its attributes looked up or its links followed. Loading the header
// to learn its version decodes none of its messages.
void RequireChecksummedHeader(hid_t file, const std::string& where, std::string_view path) {
  H5O_info_t info{};
  NB_THROW_UNLESS(
      H5Oget_info_by_name2(file, std::string(path).c_str(), &info, H5O_INFO_HDR, H5P_DEFAULT) >= 0,
      WithDetail(where + ": cannot read object header (damaged file?)"));
  NB_THROW_UNLESS(info.hdr.version >= 2,
                  where << ": expected a version-2 object header (checksummed), got version "
                        << info.hdr.version << " (not read: see datasets/FORMAT.md, Checksums)");
}

FileId OpenExisting(const std::filesystem::path& path, const std::string& name, unsigned flags) {
  SilenceHdf5Errors();
  // A directory, FIFO or device is said to be one, not "missing".
  RequireRegularFile(path, "an HDF5 file", name);
  const htri_t is_hdf5 = H5Fis_hdf5(path.c_str());
  NB_THROW_UNLESS(is_hdf5 > 0, WithDetail(name + ": not an HDF5 file"));
  // Before libhdf5 decodes anything: an older superblock has no checksum, nor has the
  // metadata it points to.
  RequireChecksummedSuperblock(SuperblockVersion(path), name);
  const PropertyListId fapl = StrongCloseAccess();
  FileId id(H5Fopen(path.c_str(), flags, fapl.get()));
  NB_THROW_UNLESS(id.valid(), WithDetail(name + ": cannot open: truncated or damaged HDF5 file"));
  H5F_info2_t info{};
  NB_THROW_UNLESS(H5Fget_info2(id.get(), &info) >= 0,
                  WithDetail(name + ": cannot open: truncated or damaged HDF5 file"));
  RequireChecksummedSuperblock(static_cast<int>(info.super.version), name);
  RequireChecksummedHeader(id.get(), name + ": /", "/");
  return id;
}

}  // namespace

File File::OpenReadOnly(const std::filesystem::path& path, std::string name) {
  if (name.empty()) name = path.string();
  FileId id = OpenExisting(path, name, H5F_ACC_RDONLY);
  return File(std::move(id), path, std::move(name));
}

File File::OpenReadWrite(const std::filesystem::path& path, std::string name) {
  if (name.empty()) name = path.string();
  FileId id = OpenExisting(path, name, H5F_ACC_RDWR);
  return File(std::move(id), path, std::move(name));
}

void File::Close() {
  if (!id_.valid()) return;
  const hid_t id = id_.Release();
  const herr_t flushed = H5Fflush(id, H5F_SCOPE_GLOBAL);
  const herr_t closed = H5Fclose(id);
  NB_THROW_UNLESS(flushed >= 0 && closed >= 0, WithDetail(name_ + ": cannot write HDF5 file"));
}

bool File::Exists(std::string_view object_path) const {
  if (object_path.empty()) return false;
  if (object_path == "/") return true;
  // H5Lexists fails (not false) when a parent is missing, so test every prefix. Each group
  // passed through must have a checksummed header, and each link must be a hard link: a
  // soft or external link would lead libhdf5 elsewhere (another file) unchecked.
  size_t position = object_path[0] == '/' ? 1 : 0;
  while (true) {
    const size_t slash = object_path.find('/', position);
    const std::string prefix(object_path.substr(0, slash));
    if (H5Lexists(id_.get(), prefix.c_str(), H5P_DEFAULT) <= 0) {
      H5Eclear2(H5E_DEFAULT);
      return false;
    }
    H5L_info_t link{};
    NB_THROW_UNLESS(H5Lget_info(id_.get(), prefix.c_str(), &link, H5P_DEFAULT) >= 0 &&
                        link.type == H5L_TYPE_HARD,
                    WithDetail(Where(prefix) + ": expected a hard link (nicobench writes no "
                                               "soft or external links)"));
    if (slash == std::string_view::npos || slash + 1 == object_path.size()) return true;
    RequireChecksummedHeader(id_.get(), Where(prefix), prefix);
    position = slash + 1;
  }
}

void File::CreateGroup(std::string_view group_path) {
  if (Exists(group_path)) return;
  // Level by level, so that every group gets the creation properties of format 3.
  const size_t slash = group_path.rfind('/');
  if (slash != std::string_view::npos && slash > 0) CreateGroup(group_path.substr(0, slash));
  const PropertyListId gcpl = ChecksummedGroupCreation();
  GroupId group(H5Gcreate2(id_.get(), std::string(group_path).c_str(), H5P_DEFAULT, gcpl.get(),
                           H5P_DEFAULT));
  NB_THROW_UNLESS(group.valid(), WithDetail(Where(group_path) + ": cannot create group"));
}

void File::CreateParentGroups(std::string_view object_path) {
  const size_t slash = object_path.rfind('/');
  if (slash != std::string_view::npos && slash > 0) CreateGroup(object_path.substr(0, slash));
}

DatasetId File::OpenDataset(std::string_view path) const {
  NB_THROW_UNLESS(Exists(path), Where(path) << ": missing dataset");
  RequireChecksummedHeader(id_.get(), Where(path), path);
  DatasetId dataset(H5Dopen2(id_.get(), std::string(path).c_str(), H5P_DEFAULT));
  NB_THROW_UNLESS(dataset.valid(), WithDetail(Where(path) + ": not a readable dataset"));
  return dataset;
}

std::vector<hsize_t> File::Shape(std::string_view path) const {
  const DatasetId dataset = OpenDataset(path);
  const DataspaceId space(H5Dget_space(dataset.get()));
  return SpaceDims(space.get());
}

std::string File::Where(std::string_view object_path) const {
  return name_ + ": " + std::string(object_path);
}

// ---------------------------------------------------------------------------------------
// Arrays

namespace {

// Creates the dataset `path` [dims] of `element`, laid out as `options` say.
DatasetId CreateDataset(File& file, std::string_view path, Element element,
                        const std::vector<hsize_t>& dims, const ArrayOptions& options) {
  NB_DEMAND(dims.size() == 1 || dims.size() == 2);
  NB_DEMAND(options.deflate_level >= 0 && options.deflate_level <= 9);
  const DataspaceId space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr));
  PropertyListId dcpl = DatasetCreation();
  if (options.chunk_rows > 0 && dims[0] > 0) {
    std::vector<hsize_t> chunk = dims;
    chunk[0] = std::min(options.chunk_rows, dims[0]);
    if (chunk.size() == 2 && chunk[1] == 0) chunk[1] = 1;
    H5Pset_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data());
    if (options.deflate_level > 0) H5Pset_deflate(dcpl.get(), options.deflate_level);
    if (options.checksum) H5Pset_fletcher32(dcpl.get());
  }
  file.CreateParentGroups(path);
  const PropertyListId lcpl = IntermediateGroups();
  DatasetId dataset(H5Dcreate2(file.id(), std::string(path).c_str(), FileType(element), space.get(),
                               lcpl.get(), dcpl.get(), H5P_DEFAULT));
  NB_THROW_UNLESS(dataset.valid(), WithDetail(file.Where(path) + ": cannot create dataset"));
  return dataset;
}

// The file and memory dataspaces of rows [begin, begin + count) of the 1-D or 2-D
// `dataset` at `path` of `element` (nothing selected when count == 0).
// @throws InputError if out of range or mistyped.
std::pair<DataspaceId, DataspaceId> SelectRows(const File& file, std::string_view path,
                                               const DatasetId& dataset, Element element,
                                               hsize_t begin, hsize_t count) {
  const TypeId type(H5Dget_type(dataset.get()));
  DataspaceId space(H5Dget_space(dataset.get()));
  const std::vector<hsize_t> dims = SpaceDims(space.get());
  NB_THROW_UNLESS((dims.size() == 1 || dims.size() == 2) && Matches(type.get(), element),
                  file.Where(path) << ": expected 1-D or 2-D " << ElementName(element) << ", got "
                                   << DescribeShape(dims) << " " << DescribeType(type.get()));
  NB_THROW_UNLESS(begin <= dims[0] && count <= dims[0] - begin,
                  file.Where(path) << ": expected rows [" << begin << ", " << begin + count
                                   << ") within " << dims[0] << " rows");
  std::vector<hsize_t> start(dims.size(), 0);
  std::vector<hsize_t> block = dims;
  start[0] = begin;
  block[0] = count;
  DataspaceId memory(H5Screate_simple(static_cast<int>(block.size()), block.data(), nullptr));
  if (count > 0) {
    H5Sselect_hyperslab(space.get(), H5S_SELECT_SET, start.data(), nullptr, block.data(), nullptr);
  }
  return {std::move(space), std::move(memory)};
}

}  // namespace

void CreateArray(File& file, std::string_view path, Element element,
                 const std::vector<hsize_t>& dims) {
  const DatasetId dataset = CreateDataset(file, path, element, dims, {});
  hsize_t count = 1;
  for (hsize_t d : dims) count *= d;
  if (count == 0) return;  // as WriteArray: an empty array has no storage
  // A contiguous dataset gets its storage at its first write (HDF5's default, late
  // allocation, which the file records): write one zero now, so that the storage is placed
  // where writing the whole array at this point would have placed it.
  const std::vector<hsize_t> one(dims.size(), 1);
  const DataspaceId space(H5Dget_space(dataset.get()));
  const std::vector<hsize_t> origin(dims.size(), 0);
  H5Sselect_hyperslab(space.get(), H5S_SELECT_SET, origin.data(), nullptr, one.data(), nullptr);
  const DataspaceId memory(H5Screate_simple(static_cast<int>(one.size()), one.data(), nullptr));
  const std::uint64_t zero = 0;  // wide enough for every Element, all bits 0
  NB_THROW_UNLESS(H5Dwrite(dataset.get(), MemoryType(element), memory.get(), space.get(),
                           H5P_DEFAULT, &zero) >= 0,
                  WithDetail(file.Where(path) + ": write failed"));
}

namespace internal {

void WriteArray(File& file, std::string_view path, Element element, const void* data,
                const std::vector<hsize_t>& dims, const ArrayOptions& options) {
  const DatasetId dataset = CreateDataset(file, path, element, dims, options);
  hsize_t count = 1;
  for (hsize_t d : dims) count *= d;
  if (count == 0) return;
  NB_THROW_UNLESS(
      H5Dwrite(dataset.get(), MemoryType(element), H5S_ALL, H5S_ALL, H5P_DEFAULT, data) >= 0,
      WithDetail(file.Where(path) + ": write failed"));
}

void WriteRows(File& file, std::string_view path, Element element, hsize_t begin, hsize_t count,
               const void* data) {
  const DatasetId dataset = file.OpenDataset(path);
  const auto [space, memory] = SelectRows(file, path, dataset, element, begin, count);
  if (count == 0) return;
  NB_THROW_UNLESS(H5Dwrite(dataset.get(), MemoryType(element), memory.get(), space.get(),
                           H5P_DEFAULT, data) >= 0,
                  WithDetail(file.Where(path) + ": write failed"));
}

std::vector<hsize_t> CheckArray(const File& file, std::string_view path, Element element,
                                int rank) {
  const DatasetId dataset = file.OpenDataset(path);
  const TypeId type(H5Dget_type(dataset.get()));
  const DataspaceId space(H5Dget_space(dataset.get()));
  const std::vector<hsize_t> dims = SpaceDims(space.get());
  NB_THROW_UNLESS(static_cast<int>(dims.size()) == rank && Matches(type.get(), element),
                  file.Where(path)
                      << ": expected " << rank << "-D " << ElementName(element) << ", got "
                      << DescribeShape(dims) << " " << DescribeType(type.get()));
  // A damaged or hostile header may claim any size: refuse before allocating it.
  std::uint64_t bytes = H5Tget_size(type.get());
  for (hsize_t d : dims) bytes = ProductSaturated({bytes, d});
  RequireFitsInMemory(file.Where(path), "a " + DescribeShape(dims) + " array", bytes);
  return dims;
}

void ReadArray(const File& file, std::string_view path, Element element, void* out) {
  const DatasetId dataset = file.OpenDataset(path);
  const DataspaceId space(H5Dget_space(dataset.get()));
  if (H5Sget_simple_extent_npoints(space.get()) == 0) return;
  NB_THROW_UNLESS(
      H5Dread(dataset.get(), MemoryType(element), H5S_ALL, H5S_ALL, H5P_DEFAULT, out) >= 0,
      WithDetail(file.Where(path) + ": read failed (truncated or damaged file?)"));
}

void ReadRows(const File& file, std::string_view path, Element element, hsize_t begin,
              hsize_t count, void* out) {
  const DatasetId dataset = file.OpenDataset(path);
  const auto [space, memory] = SelectRows(file, path, dataset, element, begin, count);
  if (count == 0) return;
  NB_THROW_UNLESS(
      H5Dread(dataset.get(), MemoryType(element), memory.get(), space.get(), H5P_DEFAULT, out) >= 0,
      WithDetail(file.Where(path) + ": read failed (truncated or damaged file?)"));
}

}  // namespace internal

AppendableArray::AppendableArray(File& file, std::string_view path, Element element, hsize_t cols,
                                 hsize_t chunk_rows, const ArrayOptions& options)
    : file_(&file), path_(path), element_(element), cols_(cols) {
  NB_DEMAND(chunk_rows > 0);
  NB_DEMAND(options.deflate_level >= 0 && options.deflate_level <= 9);
  const int rank = cols == 0 ? 1 : 2;
  const hsize_t dims[2] = {0, cols};
  const hsize_t max_dims[2] = {H5S_UNLIMITED, cols};
  const hsize_t chunk[2] = {chunk_rows, cols};
  const DataspaceId space(H5Screate_simple(rank, dims, max_dims));
  const PropertyListId dcpl = DatasetCreation();
  H5Pset_chunk(dcpl.get(), rank, chunk);
  if (options.deflate_level > 0) H5Pset_deflate(dcpl.get(), options.deflate_level);
  if (options.checksum) H5Pset_fletcher32(dcpl.get());
  file.CreateParentGroups(path);
  const PropertyListId lcpl = IntermediateGroups();
  dataset_ = DatasetId(H5Dcreate2(file.id(), path_.c_str(), FileType(element), space.get(),
                                  lcpl.get(), dcpl.get(), H5P_DEFAULT));
  NB_THROW_UNLESS(dataset_.valid(), WithDetail(file.Where(path) + ": cannot create dataset"));
}

void AppendableArray::CheckElement(Element element) const { NB_DEMAND(element == element_); }

void AppendableArray::Append(const void* data, hsize_t count) {
  if (count == 0) return;
  const int rank = cols_ == 0 ? 1 : 2;
  const hsize_t new_dims[2] = {rows_ + count, cols_};
  NB_THROW_UNLESS(H5Dset_extent(dataset_.get(), new_dims) >= 0,
                  WithDetail(file_->Where(path_) + ": cannot extend dataset"));
  const DataspaceId space(H5Dget_space(dataset_.get()));
  const hsize_t start[2] = {rows_, 0};
  const hsize_t block[2] = {count, cols_};
  H5Sselect_hyperslab(space.get(), H5S_SELECT_SET, start, nullptr, block, nullptr);
  const DataspaceId memory(H5Screate_simple(rank, block, nullptr));
  NB_THROW_UNLESS(H5Dwrite(dataset_.get(), MemoryType(element_), memory.get(), space.get(),
                           H5P_DEFAULT, data) >= 0,
                  WithDetail(file_->Where(path_) + ": write failed"));
  rows_ += count;
}

// ---------------------------------------------------------------------------------------
// Strings

void WriteStrings(File& file, std::string_view path, const std::vector<std::string>& values) {
  const TypeId type = Utf8StringType(LongestLength(values));
  const hsize_t dims[1] = {values.size()};
  const DataspaceId space(H5Screate_simple(1, dims, nullptr));
  file.CreateParentGroups(path);
  const PropertyListId lcpl = IntermediateGroups();
  const PropertyListId dcpl = DatasetCreation();
  const DatasetId dataset(H5Dcreate2(file.id(), std::string(path).c_str(), type.get(), space.get(),
                                     lcpl.get(), dcpl.get(), H5P_DEFAULT));
  NB_THROW_UNLESS(dataset.valid(), WithDetail(file.Where(path) + ": cannot create dataset"));
  if (values.empty()) return;
  const std::vector<char> buffer = PackStrings(values, type.get());
  NB_THROW_UNLESS(
      H5Dwrite(dataset.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer.data()) >= 0,
      WithDetail(file.Where(path) + ": write failed"));
}

std::vector<std::string> ReadStrings(const File& file, std::string_view path) {
  const DatasetId dataset = file.OpenDataset(path);
  const TypeId type(H5Dget_type(dataset.get()));
  const DataspaceId space(H5Dget_space(dataset.get()));
  const std::vector<hsize_t> dims = SpaceDims(space.get());
  NB_THROW_UNLESS(dims.size() == 1 && H5Tget_class(type.get()) == H5T_STRING,
                  file.Where(path) << ": expected 1-D string list, got " << DescribeShape(dims)
                                   << " " << DescribeType(type.get()));
  std::vector<std::string> values;
  const bool ok = ReadStringData(
      type.get(), dims[0], file.Where(path),
      [&](hid_t memory, void* out) {
        return H5Dread(dataset.get(), memory, H5S_ALL, H5S_ALL, H5P_DEFAULT, out);
      },
      values);
  NB_THROW_UNLESS(ok, WithDetail(file.Where(path) + ": read failed"));
  return values;
}

// ---------------------------------------------------------------------------------------
// Attributes

namespace {

Id<H5Oclose> OpenObject(const File& file, std::string_view object_path) {
  NB_THROW_UNLESS(file.Exists(object_path), file.Where(object_path) << ": missing object");
  if (object_path != "/") RequireChecksummedHeader(file.id(), file.Where(object_path), object_path);
  Id<H5Oclose> object(H5Oopen(file.id(), std::string(object_path).c_str(), H5P_DEFAULT));
  NB_THROW_UNLESS(object.valid(), WithDetail(file.Where(object_path) + ": cannot open object"));
  return object;
}

std::string AttributeWhere(const File& file, std::string_view object_path, std::string_view name) {
  return file.Where(object_path) + ": attribute '" + std::string(name) + "'";
}

void WriteAttribute(File& file, std::string_view object_path, std::string_view name, hid_t type,
                    hid_t space, const void* data) {
  const auto object = OpenObject(file, object_path);
  const std::string attribute_name(name);
  if (H5Aexists(object.get(), attribute_name.c_str()) > 0) {
    H5Adelete(object.get(), attribute_name.c_str());
  }
  const AttributeId attribute(
      H5Acreate2(object.get(), attribute_name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT));
  NB_THROW_UNLESS(attribute.valid() && H5Awrite(attribute.get(), type, data) >= 0,
                  WithDetail(AttributeWhere(file, object_path, name) + ": cannot write"));
}

struct OpenedAttribute {
  AttributeId attribute;
  TypeId type;
  DataspaceId space;
  std::vector<hsize_t> dims;
};

OpenedAttribute OpenAttribute(const File& file, std::string_view object_path,
                              std::string_view name) {
  const auto object = OpenObject(file, object_path);
  const std::string attribute_name(name);
  NB_THROW_UNLESS(H5Aexists(object.get(), attribute_name.c_str()) > 0,
                  AttributeWhere(file, object_path, name) << ": missing");
  OpenedAttribute opened;
  opened.attribute = AttributeId(H5Aopen(object.get(), attribute_name.c_str(), H5P_DEFAULT));
  NB_THROW_UNLESS(opened.attribute.valid(),
                  WithDetail(AttributeWhere(file, object_path, name) + ": cannot open"));
  opened.type = TypeId(H5Aget_type(opened.attribute.get()));
  opened.space = DataspaceId(H5Aget_space(opened.attribute.get()));
  opened.dims = SpaceDims(opened.space.get());
  return opened;
}

// Scalar (or one-element) numeric attribute read with HDF5's conversion to `memory`.
template <typename T>
T ReadNumberAttribute(const File& file, std::string_view object_path, std::string_view name,
                      hid_t memory, bool allow_float, std::string_view expected) {
  const OpenedAttribute a = OpenAttribute(file, object_path, name);
  const H5T_class_t type_class = H5Tget_class(a.type.get());
  const bool numeric = type_class == H5T_INTEGER || (allow_float && type_class == H5T_FLOAT);
  hssize_t points = H5Sget_simple_extent_npoints(a.space.get());
  NB_THROW_UNLESS(numeric && points == 1, AttributeWhere(file, object_path, name)
                                              << ": expected scalar " << expected << ", got "
                                              << DescribeShape(a.dims) << " "
                                              << DescribeType(a.type.get()));
  T value{};
  NB_THROW_UNLESS(H5Aread(a.attribute.get(), memory, &value) >= 0,
                  WithDetail(AttributeWhere(file, object_path, name) + ": cannot read as " +
                             std::string(expected)));
  return value;
}

std::vector<std::string> ReadStringsAttribute(const File& file, std::string_view object_path,
                                              std::string_view name, bool scalar) {
  const OpenedAttribute a = OpenAttribute(file, object_path, name);
  const bool shape_ok =
      scalar ? H5Sget_simple_extent_npoints(a.space.get()) == 1 : a.dims.size() == 1;
  NB_THROW_UNLESS(H5Tget_class(a.type.get()) == H5T_STRING && shape_ok,
                  AttributeWhere(file, object_path, name)
                      << ": expected " << (scalar ? "a string" : "a 1-D string list") << ", got "
                      << DescribeShape(a.dims) << " " << DescribeType(a.type.get()));
  const size_t count = static_cast<size_t>(H5Sget_simple_extent_npoints(a.space.get()));
  std::vector<std::string> values;
  const bool ok = ReadStringData(
      a.type.get(), count, AttributeWhere(file, object_path, name),
      [&](hid_t memory, void* out) { return H5Aread(a.attribute.get(), memory, out); }, values);
  NB_THROW_UNLESS(ok, WithDetail(AttributeWhere(file, object_path, name) + ": cannot read"));
  return values;
}

}  // namespace

bool HasAttribute(const File& file, std::string_view object_path, std::string_view name) {
  if (!file.Exists(object_path)) return false;
  const auto object = OpenObject(file, object_path);
  return H5Aexists(object.get(), std::string(name).c_str()) > 0;
}

void WriteIntAttribute(File& file, std::string_view object_path, std::string_view name,
                       std::int64_t value) {
  const DataspaceId space(H5Screate(H5S_SCALAR));
  WriteAttribute(file, object_path, name, H5T_NATIVE_INT64, space.get(), &value);
}

void WriteUint64Attribute(File& file, std::string_view object_path, std::string_view name,
                          std::uint64_t value) {
  const DataspaceId space(H5Screate(H5S_SCALAR));
  WriteAttribute(file, object_path, name, H5T_NATIVE_UINT64, space.get(), &value);
}

void WriteDoubleAttribute(File& file, std::string_view object_path, std::string_view name,
                          double value) {
  const DataspaceId space(H5Screate(H5S_SCALAR));
  WriteAttribute(file, object_path, name, H5T_NATIVE_DOUBLE, space.get(), &value);
}

void WriteStringAttribute(File& file, std::string_view object_path, std::string_view name,
                          std::string_view value) {
  const DataspaceId space(H5Screate(H5S_SCALAR));
  const std::vector<std::string> values = {std::string(value)};
  const TypeId type = Utf8StringType(value.size());
  const std::vector<char> buffer = PackStrings(values, type.get());
  WriteAttribute(file, object_path, name, type.get(), space.get(), buffer.data());
}

void WriteStringListAttribute(File& file, std::string_view object_path, std::string_view name,
                              const std::vector<std::string>& values) {
  const hsize_t dims[1] = {values.size()};
  const DataspaceId space(H5Screate_simple(1, dims, nullptr));
  const TypeId type = Utf8StringType(LongestLength(values));
  const std::vector<char> buffer = PackStrings(values, type.get());
  WriteAttribute(file, object_path, name, type.get(), space.get(), buffer.data());
}

std::int64_t ReadIntAttribute(const File& file, std::string_view object_path,
                              std::string_view name) {
  return ReadNumberAttribute<std::int64_t>(file, object_path, name, H5T_NATIVE_INT64, false,
                                           "integer");
}

std::uint64_t ReadUint64Attribute(const File& file, std::string_view object_path,
                                  std::string_view name) {
  return ReadNumberAttribute<std::uint64_t>(file, object_path, name, H5T_NATIVE_UINT64, false,
                                            "unsigned integer");
}

double ReadDoubleAttribute(const File& file, std::string_view object_path, std::string_view name) {
  return ReadNumberAttribute<double>(file, object_path, name, H5T_NATIVE_DOUBLE, true, "number");
}

std::string ReadStringAttribute(const File& file, std::string_view object_path,
                                std::string_view name) {
  return ReadStringsAttribute(file, object_path, name, true).at(0);
}

std::vector<std::string> ReadStringListAttribute(const File& file, std::string_view object_path,
                                                 std::string_view name) {
  return ReadStringsAttribute(file, object_path, name, false);
}

void RequireFormat(const File& file, std::string_view format, std::int64_t version,
                   std::string_view description) {
  NB_THROW_UNLESS(HasAttribute(file, "/", "format_version"),
                  file.name() << ": not a " << description << " (no root attribute format_version)");
  const std::int64_t found = ReadIntAttribute(file, "/", "format_version");
  NB_THROW_UNLESS(found == version, file.name() << ": format_version: expected " << version
                                                << ", got " << found << " (this nicobench reads "
                                                << "version " << version << " only)");
  NB_THROW_UNLESS(HasAttribute(file, "/", "format") &&
                      ReadStringAttribute(file, "/", "format") == format,
                  file.name() << ": not a " << description << " (root attribute format: expected \""
                              << format << "\")");
}

// ---------------------------------------------------------------------------------------
// Virtual datasets

void WriteVirtualRows(File& file, std::string_view path, Element element, hsize_t cols,
                      const std::vector<VirtualSource>& sources) {
  hsize_t total = 0;
  for (const VirtualSource& source : sources) total += source.rows;
  const int rank = cols == 0 ? 1 : 2;
  const hsize_t dims[2] = {total, cols};
  const DataspaceId space(H5Screate_simple(rank, dims, nullptr));
  PropertyListId dcpl = DatasetCreation();
  hsize_t offset = 0;
  for (const VirtualSource& source : sources) {
    const hsize_t source_dims[2] = {source.rows, cols};
    const DataspaceId source_space(H5Screate_simple(rank, source_dims, nullptr));
    const hsize_t start[2] = {offset, 0};
    H5Sselect_hyperslab(space.get(), H5S_SELECT_SET, start, nullptr, source_dims, nullptr);
    NB_THROW_UNLESS(H5Pset_virtual(dcpl.get(), space.get(), source.file.c_str(),
                                   source.dataset.c_str(), source_space.get()) >= 0,
                    WithDetail(file.Where(path) + ": cannot map " + source.file));
    offset += source.rows;
  }
  H5Sselect_all(space.get());
  file.CreateParentGroups(path);
  const PropertyListId lcpl = IntermediateGroups();
  const DatasetId dataset(H5Dcreate2(file.id(), std::string(path).c_str(), FileType(element),
                                     space.get(), lcpl.get(), dcpl.get(), H5P_DEFAULT));
  NB_THROW_UNLESS(dataset.valid(), WithDetail(file.Where(path) + ": cannot create dataset"));
}

std::vector<std::string> VirtualSourceFiles(const File& file, std::string_view path) {
  const DatasetId dataset = file.OpenDataset(path);
  const PropertyListId dcpl(H5Dget_create_plist(dataset.get()));
  std::vector<std::string> names;
  if (H5Pget_layout(dcpl.get()) != H5D_VIRTUAL) return names;
  size_t count = 0;
  H5Pget_virtual_count(dcpl.get(), &count);
  for (size_t i = 0; i < count; ++i) {
    const ssize_t length = H5Pget_virtual_filename(dcpl.get(), i, nullptr, 0);
    NB_THROW_UNLESS(length >= 0, WithDetail(file.Where(path) + ": unreadable virtual mapping"));
    std::string name(static_cast<size_t>(length) + 1, '\0');
    H5Pget_virtual_filename(dcpl.get(), i, name.data(), name.size());
    name.resize(static_cast<size_t>(length));
    names.push_back(std::move(name));
  }
  return names;
}

}  // namespace nicobench::h5
