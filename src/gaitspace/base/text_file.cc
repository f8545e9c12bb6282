#include "gaitspace/base/text_file.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>

namespace gaitspace::base {

Expected<std::string> ReadTextFile(const std::string& path, long long max_bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{path + ": cannot open: " + std::strerror(errno)};
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) return Error{path + ": cannot read (not a regular file?)"};
  if (size > max_bytes) return Error{path + ": file is larger than " + std::to_string(max_bytes) + " bytes"};
  in.seekg(0, std::ios::beg);
  std::string text(static_cast<size_t>(size), '\0');
  if (!in.read(text.data(), size)) return Error{path + ": read error"};
  return text;
}

Status WriteTextFile(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) return Error{path + ": cannot write: " + std::strerror(errno)};
    f.write(text.data(), static_cast<std::streamsize>(text.size()));
    f.flush();
    if (!f) {
      std::remove(tmp.c_str());
      return Error{path + ": write failed: " + std::strerror(errno)};
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(tmp.c_str());
    return Error{path + ": cannot rename into place: " + why};
  }
  return Status::Ok();
}

}  // namespace gaitspace::base
