// Static files of the page: a request target mapped into the web root
// without escaping it, and the Content-Type of each file kind the build
// produces.
#pragma once

#include <optional>
#include <string>

namespace bsn::view {

// The file for aTarget ("/" -> index.html; query strings dropped), or
// nullopt for a target that tries to leave the root ("..", NUL, backslash).
std::optional<std::string> MapTarget(const std::string& aWebRoot, const std::string& aTarget);
const char* MimeType(const std::string& aPath);
// The whole file, or nullopt if it cannot be read.
std::optional<std::string> ReadWholeFile(const std::string& aPath);

}  // namespace bsn::view
