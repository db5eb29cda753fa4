#include "datasets/hdf5_file.h"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include "core/common/check.h"
#include "core/common/eigen_types.h"
#include "tests/common/input_error.h"
#include "tests/datasets/test_directory.h"

namespace nicobench::h5 {
namespace {

using Hdf5FileTest = nicobench::testing::TempDirTest;


TEST_F(Hdf5FileTest, ArraysOfEveryTypeRoundTrip) {
  const auto path = Path("a.h5");
  const std::vector<float> f = {1.5f, -2.25f, 3e-8f};
  const std::vector<double> d = {1.0 / 3.0, -1e300};
  const std::vector<std::int32_t> i32 = {-7, 0, 2147483647};
  const std::vector<std::int64_t> i64 = {-9000000000000LL, 5};
  const std::vector<std::uint64_t> u64 = {18446744073709551615ULL, 0};
  const std::vector<float> empty;
  {
    File file = File::Create(path);
    Write1D(file, "/f", f);
    Write1D(file, "/nested/deeper/d", d);
    Write1D(file, "/i32", i32, {.chunk_rows = 2, .deflate_level = 1});
    Write1D(file, "/i64", i64);
    Write1D(file, "/u64", u64);
    Write1D(file, "/empty", empty);
    file.Close();
  }
  const File file = File::OpenReadOnly(path);
  EXPECT_EQ(Read1D<float>(file, "/f"), f);
  EXPECT_EQ(Read1D<double>(file, "/nested/deeper/d"), d);
  EXPECT_EQ(Read1D<std::int32_t>(file, "/i32"), i32);
  EXPECT_EQ(Read1D<std::int64_t>(file, "/i64"), i64);
  EXPECT_EQ(Read1D<std::uint64_t>(file, "/u64"), u64);
  EXPECT_TRUE(Read1D<float>(file, "/empty").empty());
  EXPECT_TRUE(file.Exists("/nested/deeper"));
  EXPECT_FALSE(file.Exists("/nested/missing/d"));
  EXPECT_FALSE(file.Exists("/missing/deeper"));
}

TEST_F(Hdf5FileTest, MatricesAreStoredRowMajorWhateverTheirStorageOrder) {
  const auto path = Path("m.h5");
  Eigen::MatrixXd column_major(2, 3);
  column_major << 1, 2, 3, 4, 5, 6;
  Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> row_major(3, 2);
  row_major << 1, 2, 3, 4, 5, 6;
  {
    File file = File::Create(path);
    WriteMatrix(file, "/cm", column_major);
    WriteMatrix(file, "/rm", row_major, {.chunk_rows = 2});
    WriteMatrix(file, "/block", column_major.rightCols(2));
    file.Close();
  }
  const File file = File::OpenReadOnly(path);
  EXPECT_EQ(file.Shape("/cm"), (std::vector<hsize_t>{2, 3}));
  const auto cm = Read2D<double>(file, "/cm");
  EXPECT_EQ(cm, column_major);
  // Row-major on disk: the flat order is 1 2 3 4 5 6 as numpy would see it.
  std::vector<double> flat(6);
  ReadRows(file, "/cm", 0, 2, flat.data());
  EXPECT_EQ(flat, (std::vector<double>{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(Read2D<float>(file, "/rm"), row_major);
  EXPECT_EQ(Read2D<double>(file, "/block"), column_major.rightCols(2));
  std::vector<float> rows(4);
  ReadRows(file, "/rm", 1, 2, rows.data());
  EXPECT_EQ(rows, (std::vector<float>{3, 4, 5, 6}));
  const std::string error = testing::InputErrorOf([&] { ReadRows(file, "/rm", 2, 2, rows.data()); });
  EXPECT_NE(error.find("m.h5: /rm: expected rows [2, 4) within 3 rows"), std::string::npos)
      << error;
}

TEST_F(Hdf5FileTest, AppendableArrayEqualsTheConcatenation) {
  const auto path = Path("append.h5");
  std::vector<float> all;
  {
    File file = File::Create(path);
    AppendableArray rows(file, "/g/rows", Element::kFloat32, 3, 4);
    AppendableArray values(file, "/values", Element::kInt64, 0, 2);
    for (int chunk = 0; chunk < 5; ++chunk) {
      std::vector<float> block;
      for (int i = 0; i < 3 * (chunk + 1); ++i) block.push_back(static_cast<float>(all.size() + i));
      rows.Append(std::span<const float>(block));
      all.insert(all.end(), block.begin(), block.end());
      const std::vector<std::int64_t> v = {chunk, -chunk};
      values.Append(std::span<const std::int64_t>(v));
    }
    EXPECT_EQ(rows.rows(), 15u);
    EXPECT_EQ(values.rows(), 10u);
    file.Close();
  }
  const File file = File::OpenReadOnly(path);
  const auto matrix = Read2D<float>(file, "/g/rows");
  ASSERT_EQ(matrix.rows(), 15);
  ASSERT_EQ(matrix.cols(), 3);
  EXPECT_EQ(std::vector<float>(matrix.data(), matrix.data() + matrix.size()), all);
  EXPECT_EQ(Read1D<std::int64_t>(file, "/values"),
            (std::vector<std::int64_t>{0, 0, 1, -1, 2, -2, 3, -3, 4, -4}));
}

std::string FileBytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// CreateArray then WriteRows in parts gives the file that Write2D/Write1D at the same point
// give, byte for byte, whatever comes between creation and the rows.
TEST_F(Hdf5FileTest, ArraysWrittenByRowRangesEqualArraysWrittenInOneGo) {
  RowMatrixXf matrix(7, 3);
  for (Eigen::Index i = 0; i < matrix.size(); ++i) matrix.data()[i] = 0.5f * i - 3;
  const std::vector<std::int32_t> labels = {4, -1, 9, 16, 25, 36, 49};
  const std::vector<double> after = {1.0, 2.0};
  {
    File file = File::Create(Path("whole.h5"));
    WriteMatrix(file, "/g/matrix", matrix);
    Write1D(file, "/g/labels", labels);
    Write1D(file, "/after", after);
    WriteIntAttribute(file, "/g", "rows", 7);
    Write1D(file, "/empty", std::vector<float>{});
    file.Close();
  }
  {
    File file = File::Create(Path("parts.h5"));
    CreateArray(file, "/g/matrix", Element::kFloat32, {7, 3});
    CreateArray(file, "/g/labels", Element::kInt32, {7});
    Write1D(file, "/after", after);
    WriteIntAttribute(file, "/g", "rows", 7);
    CreateArray(file, "/empty", Element::kFloat32, {0});
    for (const auto& [begin, count] : {std::pair<hsize_t, hsize_t>{5, 2}, {0, 0}, {0, 4}, {4, 1}}) {
      WriteRows(file, "/g/matrix", begin, count, matrix.data() + begin * 3);
      WriteRows(file, "/g/labels", begin, count, labels.data() + begin);
    }
    WriteRows(file, "/empty", 0, 0, static_cast<const float*>(nullptr));
    file.Close();
  }
  EXPECT_TRUE(FileBytes(Path("parts.h5")) == FileBytes(Path("whole.h5")));
  const File file = File::OpenReadOnly(Path("parts.h5"));
  EXPECT_EQ(Read2D<float>(file, "/g/matrix"), matrix);
  EXPECT_EQ(Read1D<std::int32_t>(file, "/g/labels"), labels);
}

TEST_F(Hdf5FileTest, WritingRowsOutOfRangeOrOfAnotherTypeNamesTheFileAndObject) {
  File file = File::Create(Path("rows.h5"));
  CreateArray(file, "/matrix", Element::kFloat32, {4, 2});
  const std::vector<float> values(8, 1.0f);
  const std::vector<double> doubles(8, 1.0);
  std::string error =
      testing::InputErrorOf([&] { WriteRows(file, "/matrix", 3, 2, values.data()); });
  EXPECT_NE(error.find("rows.h5: /matrix: expected rows [3, 5) within 4 rows"), std::string::npos)
      << error;
  error = testing::InputErrorOf([&] { WriteRows(file, "/matrix", 0, 1, doubles.data()); });
  EXPECT_NE(error.find("rows.h5: /matrix: expected 1-D or 2-D float64"), std::string::npos)
      << error;
  error = testing::InputErrorOf([&] { WriteRows(file, "/missing", 0, 1, values.data()); });
  EXPECT_NE(error.find("rows.h5: /missing"), std::string::npos) << error;
}

TEST_F(Hdf5FileTest, Utf8StringsAndAttributesRoundTrip) {
  const auto path = Path("s.h5");
  const std::vector<std::string> names = {"pick", "", "Größe ✓", "a longer string with spaces"};
  {
    File file = File::Create(path);
    WriteStrings(file, "/names", names);
    WriteStrings(file, "/none", {});
    WriteIntAttribute(file, "/", "version", 1);
    WriteIntAttribute(file, "/", "version", 2);  // replaces
    WriteUint64Attribute(file, "/", "seed", 18446744073709551615ULL);
    WriteDoubleAttribute(file, "/", "rate", 60.0);
    WriteStringAttribute(file, "/", "commit", "abc ✓");
    WriteStringListAttribute(file, "/names", "list", names);
    WriteStringListAttribute(file, "/names", "empty_list", {});
    file.Close();
  }
  const File file = File::OpenReadOnly(path);
  EXPECT_EQ(ReadStrings(file, "/names"), names);
  EXPECT_TRUE(ReadStrings(file, "/none").empty());
  EXPECT_EQ(ReadIntAttribute(file, "/", "version"), 2);
  EXPECT_EQ(ReadUint64Attribute(file, "/", "seed"), 18446744073709551615ULL);
  EXPECT_EQ(ReadDoubleAttribute(file, "/", "rate"), 60.0);
  EXPECT_EQ(ReadDoubleAttribute(file, "/", "version"), 2.0);  // integers convert to double
  EXPECT_EQ(ReadStringAttribute(file, "/", "commit"), "abc ✓");
  EXPECT_EQ(ReadStringListAttribute(file, "/names", "list"), names);
  EXPECT_TRUE(ReadStringListAttribute(file, "/names", "empty_list").empty());
  EXPECT_TRUE(HasAttribute(file, "/", "seed"));
  EXPECT_FALSE(HasAttribute(file, "/", "nope"));
  EXPECT_FALSE(HasAttribute(file, "/missing", "seed"));
  // Strings are fixed-length UTF-8, as wide as the longest value.
  const DatasetId dataset = file.OpenDataset("/names");
  const TypeId type(H5Dget_type(dataset.get()));
  EXPECT_EQ(H5Tget_cset(type.get()), H5T_CSET_UTF8);
  EXPECT_EQ(H5Tis_variable_str(type.get()), 0);
  size_t longest = 0;
  for (const auto& name : names) longest = std::max(longest, name.size());
  EXPECT_EQ(H5Tget_size(type.get()), longest);
}

// Variable-length strings live in the global heap, whose reader in libhdf5 1.10 crashes on
// damaged references; they are refused by type, before any of their data is read.
TEST_F(Hdf5FileTest, VariableLengthStringsAreRefusedUnread) {
  const auto path = Path("vlen.h5");
  {
    File file = File::Create(path, "vlen.h5");
    TypeId type(H5Tcopy(H5T_C_S1));
    H5Tset_size(type.get(), H5T_VARIABLE);
    const DataspaceId scalar(H5Screate(H5S_SCALAR));
    const char* text = "abc";
    Id<H5Aclose> attribute(
        H5Acreate2(file.id(), "text", type.get(), scalar.get(), H5P_DEFAULT, H5P_DEFAULT));
    ASSERT_GE(H5Awrite(attribute.get(), type.get(), &text), 0);
    const hsize_t dims[1] = {1};
    const DataspaceId space(H5Screate_simple(1, dims, nullptr));
    const DatasetId dataset(H5Dcreate2(file.id(), "/names", type.get(), space.get(), H5P_DEFAULT,
                                       H5P_DEFAULT, H5P_DEFAULT));
    ASSERT_GE(H5Dwrite(dataset.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, &text), 0);
    attribute.Reset();
    file.Close();
  }
  const File file = File::OpenReadOnly(path, "vlen.h5");
  EXPECT_EQ(testing::InputErrorOf([&] { ReadStringAttribute(file, "/", "text"); }),
            "vlen.h5: /: attribute 'text': expected fixed-length strings, got variable-length "
            "strings (not read: see datasets/FORMAT.md, Strings)");
  EXPECT_EQ(testing::InputErrorOf([&] { ReadStrings(file, "/names"); }),
            "vlen.h5: /names: expected fixed-length strings, got variable-length strings (not "
            "read: see datasets/FORMAT.md, Strings)");
}

TEST_F(Hdf5FileTest, ErrorsNameTheFileTheObjectAndWhatWasExpected) {
  const auto path = Path("data.h5");
  {
    File file = File::Create(path, "data.h5");
    Write1D(file, "/frames", std::vector<std::int64_t>{1, 2, 3});
    WriteStringAttribute(file, "/", "text", "x");
    file.Close();
  }
  const File file = File::OpenReadOnly(path, "data.h5");
  EXPECT_EQ(testing::InputErrorOf([&] { Read2D<float>(file, "/frames"); }),
            "data.h5: /frames: expected 2-D float32, got 1-D [3] int64");
  EXPECT_EQ(testing::InputErrorOf([&] { Read1D<std::int32_t>(file, "/frames"); }),
            "data.h5: /frames: expected 1-D int32, got 1-D [3] int64");
  EXPECT_EQ(testing::InputErrorOf([&] { Read1D<float>(file, "/trials/start"); }),
            "data.h5: /trials/start: missing dataset");
  EXPECT_EQ(testing::InputErrorOf([&] { ReadStrings(file, "/frames"); }),
            "data.h5: /frames: expected 1-D string list, got 1-D [3] int64");
  EXPECT_EQ(testing::InputErrorOf([&] { ReadIntAttribute(file, "/", "format_version"); }),
            "data.h5: /: attribute 'format_version': missing");
  EXPECT_EQ(testing::InputErrorOf([&] { ReadIntAttribute(file, "/", "text"); }),
            "data.h5: /: attribute 'text': expected scalar integer, got scalar "
            "fixed-length string");
  EXPECT_EQ(testing::InputErrorOf([&] { ReadStringAttribute(file, "/frames/x", "a"); }),
            "data.h5: /frames/x: missing object");
}

TEST_F(Hdf5FileTest, AnArrayLargerThanMemoryIsRefusedBeforeAllocating) {
  const auto path = Path("huge.h5");
  {
    File file = File::Create(path, "huge.h5");
    // Chunked and never written: a header that claims 10^13 rows costs nothing on disk.
    {
      AppendableArray array(file, "/frames", Element::kFloat32, 108, 1024);
      array.Append(std::vector<float>(108, 1.0f).data(), 1);
    }
    const hid_t set = H5Dopen2(file.id(), "/frames", H5P_DEFAULT);
    const hsize_t dims[2] = {10'000'000'000'000ull, 108};
    ASSERT_GE(H5Dset_extent(set, dims), 0);
    H5Dclose(set);
    file.Close();
  }
  const File file = File::OpenReadOnly(path, "huge.h5");
  const std::string error = testing::InputErrorOf([&] { Read2D<float>(file, "/frames"); });
  EXPECT_NE(error.find("huge.h5: /frames: a 2-D [10000000000000, 108] array needs 4.32 PB of "
                       "memory, more than this machine's"),
            std::string::npos)
      << error;
}

// Format 3: HDF5 1.10's format, whose metadata libhdf5 checksums.
TEST_F(Hdf5FileTest, FilesAreWrittenWithChecksummedMetadata) {
  const auto path = Path("v3.h5");
  {
    File file = File::Create(path);
    Write1D(file, "/group/values", std::vector<std::int64_t>{1, 2, 3});
    AppendableArray rows(file, "/rows", Element::kFloat32, 2, 4);
    rows.Append(std::vector<float>{1, 2, 3, 4}.data(), 2);
    // More attributes than HDF5 keeps in the header by default (8).
    for (int i = 0; i < 20; ++i) WriteIntAttribute(file, "/", std::to_string(i) + "a", i);
    for (int i = 0; i < 12; ++i) WriteIntAttribute(file, "/group", std::to_string(i) + "b", i);
    file.Close();
  }
  EXPECT_EQ(SuperblockVersion(path), 3);
  const hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(id, 0);
  H5F_info2_t info{};
  ASSERT_GE(H5Fget_info2(id, &info), 0);
  EXPECT_EQ(info.super.version, 3u);
  for (const char* object : {"/", "/group", "/group/values", "/rows"}) {
    H5O_info_t object_info{};
    ASSERT_GE(H5Oget_info_by_name2(id, object, &object_info, H5O_INFO_HDR | H5O_INFO_NUM_ATTRS,
                                   H5P_DEFAULT),
              0);
    EXPECT_EQ(object_info.hdr.version, 2u) << object;
    // Every attribute is a message of the (checksummed) header: in dense storage none
    // would be (the attribute message's type is 0x000C in the HDF5 file format spec).
    constexpr std::uint64_t kAttributeMessage = 1ull << 0x000C;
    EXPECT_GE(object_info.hdr.nmesgs, object_info.num_attrs) << object;
    if (object_info.num_attrs > 0) {
      EXPECT_NE(object_info.hdr.mesg.present & kAttributeMessage, 0u) << object;
    }
  }
  H5Fclose(id);
  const File file = File::OpenReadOnly(path);
  EXPECT_EQ(ReadIntAttribute(file, "/", "19a"), 19);
  EXPECT_EQ(ReadIntAttribute(file, "/group", "11b"), 11);
  EXPECT_EQ(Read1D<std::int64_t>(file, "/group/values"), (std::vector<std::int64_t>{1, 2, 3}));
}

// A file in HDF5's oldest format (what nicobench wrote before format 3, and what HDF5 writes
// by default): refused from its superblock's version byte, before libhdf5 decodes it.
TEST_F(Hdf5FileTest, FilesWithoutMetadataChecksumsAreRefusedUnread) {
  const auto path = Path("v0.h5");
  {
    const hid_t id = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    ASSERT_GE(id, 0);
    const DataspaceId scalar(H5Screate(H5S_SCALAR));
    const std::int64_t version = 2;
    const hid_t attribute =
        H5Acreate2(id, "format_version", H5T_STD_I64LE, scalar.get(), H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(attribute, H5T_NATIVE_INT64, &version);
    H5Aclose(attribute);
    H5Fclose(id);
  }
  EXPECT_EQ(SuperblockVersion(path), 0);
  const std::string error = testing::InputErrorOf([&] { File::OpenReadOnly(path, "v0.h5"); });
  EXPECT_EQ(error,
            "v0.h5: expected HDF5 metadata with checksums (superblock version 3, nicobench "
            "format_version 3), got superblock version 0 (an older nicobench's file, or another "
            "program's: not read; regenerate it with this nicobench)");
  {
    std::ofstream text(Path("text.h5"));
    text << "not hdf5 at all\n";
  }
  EXPECT_EQ(SuperblockVersion(Path("text.h5")), -1);
}

// A superblock-3 file whose objects were written with version-1 headers (HDF5 allows
// lowering the format of a file's later objects): the object is refused before it is
// opened, a group before its links are followed.
TEST_F(Hdf5FileTest, ObjectsWithVersion1HeadersAreRefused) {
  const auto path = Path("mixed.h5");
  {
    File file = File::Create(path, "mixed.h5");
    Write1D(file, "/new", std::vector<std::int64_t>{1});
    ASSERT_GE(H5Fset_libver_bounds(file.id(), H5F_LIBVER_EARLIEST, H5F_LIBVER_V110), 0);
    const std::int64_t one = 1;
    const hsize_t dims[1] = {1};
    const DataspaceId space(H5Screate_simple(1, dims, nullptr));
    const DatasetId old(H5Dcreate2(file.id(), "/old", H5T_STD_I64LE, space.get(), H5P_DEFAULT,
                                   H5P_DEFAULT, H5P_DEFAULT));
    H5Dwrite(old.get(), H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, &one);
    const GroupId group(H5Gcreate2(file.id(), "/g", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    H5Lcreate_external("other.h5", "/x", file.id(), "/link", H5P_DEFAULT, H5P_DEFAULT);
    file.Close();
  }
  EXPECT_EQ(SuperblockVersion(path), 3);
  const File file = File::OpenReadOnly(path, "mixed.h5");
  EXPECT_EQ(Read1D<std::int64_t>(file, "/new"), std::vector<std::int64_t>{1});
  EXPECT_EQ(testing::InputErrorOf([&] { Read1D<std::int64_t>(file, "/old"); }),
            "mixed.h5: /old: expected a version-2 object header (checksummed), got version 1 "
            "(not read: see datasets/FORMAT.md, Checksums)");
  EXPECT_EQ(testing::InputErrorOf([&] { ReadIntAttribute(file, "/old", "a"); }),
            "mixed.h5: /old: expected a version-2 object header (checksummed), got version 1 "
            "(not read: see datasets/FORMAT.md, Checksums)");
  EXPECT_EQ(testing::InputErrorOf([&] { file.Exists("/g/x"); }),
            "mixed.h5: /g: expected a version-2 object header (checksummed), got version 1 "
            "(not read: see datasets/FORMAT.md, Checksums)");
  EXPECT_EQ(testing::InputErrorOf([&] { file.Exists("/link"); }),
            "mixed.h5: /link: expected a hard link (nicobench writes no soft or external links)");
}

// The finding that format 3 answers: a damaged attribute message. In a version-2 header the
// header's checksum fails when libhdf5 loads it, before any message is decoded.
TEST_F(Hdf5FileTest, ADamagedAttributeIsRefusedByTheHeaderChecksum) {
  for (const char* object : {"/", "/values"}) {
    const auto path = Path("damaged.h5");
    const std::string marker = "attribute-value-to-damage";
    {
      File file = File::Create(path, "damaged.h5");
      Write1D(file, "/values", std::vector<std::int64_t>{1, 2});
      WriteStringAttribute(file, object, "text", marker);
      WriteIntAttribute(file, object, "number", 7);
      file.Close();
    }
    std::string bytes;
    {
      std::ifstream in(path, std::ios::binary);
      bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    const size_t at = bytes.find(marker);
    ASSERT_NE(at, std::string::npos);
    bytes[at + 3] ^= 0x20;
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
    const std::string error = testing::InputErrorOf([&] {
      const File file = File::OpenReadOnly(path, "damaged.h5");
      ReadStringAttribute(file, object, "text");
    });
    EXPECT_NE(error.find("damaged.h5: "), std::string::npos) << error;
    EXPECT_NE(error.find("checksum"), std::string::npos) << error;
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
  }
}

TEST_F(Hdf5FileTest, MissingAndForeignFilesAreRejectedSilently) {
  ::testing::internal::CaptureStderr();
  const std::string missing = testing::InputErrorOf([&] { File::OpenReadOnly(Path("nope.h5")); });
  EXPECT_NE(missing.find("nope.h5: missing file"), std::string::npos) << missing;
  {
    std::ofstream text(Path("text.h5"));
    text << "not hdf5 at all\n";
  }
  const std::string foreign = testing::InputErrorOf([&] { File::OpenReadOnly(Path("text.h5")); });
  EXPECT_NE(foreign.find("text.h5: not an HDF5 file"), std::string::npos) << foreign;
  const std::string no_dir = testing::InputErrorOf([&] { File::Create(Path("no/such/dir/x.h5")); });
  EXPECT_NE(no_dir.find("x.h5: cannot create HDF5 file"), std::string::npos) << no_dir;
  // HDF5's own error stack printing is off: nothing reached stderr.
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
}

}  // namespace
}  // namespace nicobench::h5
