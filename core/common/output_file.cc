#include "core/common/output_file.h"

#include <unistd.h>

#include <fstream>
#include <system_error>

#include "core/common/check.h"

namespace nicobench {

OutputFile::OutputFile(std::filesystem::path final_path) : final_path_(std::move(final_path)) {
  const auto parent = final_path_.parent_path();
  if (!parent.empty()) {
    std::error_code error;
    std::filesystem::create_directories(parent, error);
    NB_THROW_UNLESS(!error, parent.string() << ": cannot create directory: " << error.message());
  }
  // Hidden, pid-tagged name: never mistaken for the real file, and unique per process.
  std::string temp_name = ".";
  temp_name += final_path_.filename().string();
  temp_name += ".tmp-";
  temp_name += std::to_string(getpid());
  temp_path_ = final_path_.parent_path() / temp_name;
}

OutputFile::~OutputFile() {
  if (!committed_) {
    std::error_code ignored;
    std::filesystem::remove(temp_path_, ignored);
  }
}

void OutputFile::Commit() {
  NB_THROW_UNLESS(std::filesystem::exists(temp_path_),
                  final_path_.string() << ": nothing was written to " << temp_path_.string());
  std::error_code error;
  std::filesystem::rename(temp_path_, final_path_, error);
  NB_THROW_UNLESS(!error, final_path_.string() << ": cannot rename into place: " << error.message());
  committed_ = true;
}

void WriteFileAtomically(const std::filesystem::path& path, const std::string& contents) {
  OutputFile out(path);
  {
    std::ofstream stream(out.temp_path(), std::ios::binary);
    NB_THROW_UNLESS(stream.good(), path.string() << ": cannot open for writing");
    stream << contents;
    stream.close();
    NB_THROW_UNLESS(stream.good(), path.string() << ": write failed");
  }
  out.Commit();
}

}  // namespace nicobench
