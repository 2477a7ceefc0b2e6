// Static file mapping for the page (static_files.hpp).
#include "static_files.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

namespace bsn::view {

namespace {

struct MimeRow {
  const char* extension;
  const char* type;
};

constexpr MimeRow kMimeTypes[] = {
    {".html", "text/html; charset=utf-8"}, {".js", "text/javascript; charset=utf-8"},
    {".css", "text/css; charset=utf-8"},   {".json", "application/json"},
    {".map", "application/json"},          {".png", "image/png"},
    {".svg", "image/svg+xml"},             {".ico", "image/x-icon"},
};

bool EndsWith(const std::string& aText, const std::string& aSuffix) {
  return aText.size() >= aSuffix.size() && aText.compare(aText.size() - aSuffix.size(), aSuffix.size(), aSuffix) == 0;
}

}  // namespace

std::optional<std::string> MapTarget(const std::string& aWebRoot, const std::string& aTarget) {
  std::string path = aTarget.substr(0, aTarget.find_first_of("?#"));
  if (path.empty() || path[0] != '/' || path.find("..") != std::string::npos ||
      path.find('\\') != std::string::npos || path.find('\0') != std::string::npos) {
    return std::nullopt;
  }
  if (path.back() == '/') {
    path += "index.html";
  }
  return aWebRoot + path;
}

const char* MimeType(const std::string& aPath) {
  for (const MimeRow& row : kMimeTypes) {
    if (EndsWith(aPath, row.extension)) {
      return row.type;
    }
  }
  return "application/octet-stream";
}

std::optional<std::string> ReadWholeFile(const std::string& aPath) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(aPath, error)) {
    return std::nullopt;
  }
  std::ifstream file(aPath, std::ios::binary);
  if (!file) {
    return std::nullopt;
  }
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

}  // namespace bsn::view
