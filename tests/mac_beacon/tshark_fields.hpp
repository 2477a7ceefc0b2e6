// Running tshark (Wireshark's dissectors, not ours) on a capture from a
// test and reading its `-T fields` output as rows of tab-separated cells.
#pragma once

#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

namespace bsn::mac::test {

inline std::string RunCapture(const std::string& aCommand) {
  std::string out;
  FILE* pipe = popen(aCommand.c_str(), "r");
  if (pipe == nullptr) return out;
  char buffer[4096];
  size_t n;
  while ((n = fread(buffer, 1, sizeof(buffer), pipe)) > 0) out.append(buffer, n);
  pclose(pipe);
  return out;
}

// tshark prints flags as 1/0 (newer) or True/False (older).
inline bool IsSet(const std::string& aCell) { return aCell == "1" || aCell == "True"; }

// One row per line; a trailing empty cell is kept, and rows are padded to
// aMinCells so a missing last field reads as empty.
inline std::vector<std::vector<std::string>> Rows(const std::string& aText, size_t aMinCells = 0) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream lines(aText);
  std::string line;
  while (std::getline(lines, line)) {
    std::vector<std::string> cells;
    std::istringstream fields(line);
    std::string cell;
    while (std::getline(fields, cell, '\t')) cells.push_back(cell);
    if (!line.empty() && line.back() == '\t') cells.emplace_back();
    while (cells.size() < aMinCells) cells.emplace_back();
    rows.push_back(cells);
  }
  return rows;
}

}  // namespace bsn::mac::test
