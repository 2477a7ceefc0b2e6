// Frames handed to Wireshark's dissectors (tests only): a pcap of
// 802.15.4 PSDUs (FCS included), tshark's JSON of it, and octets written
// the way its JSON writes them. Shared by the attack suite and the fault
// suite's router tests.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "bsn/phy/pcap_sniffer.hpp"

namespace bsn::tshark {

inline bool Available() { return std::system("command -v tshark > /dev/null 2>&1") == 0; }

// "aa:bb:..." as tshark prints keys and EUI-64s.
inline std::string HexColons(const uint8_t* aBytes, size_t aLength) {
  std::string out;
  char octet[4];
  for (size_t i = 0; i < aLength; ++i) {
    std::snprintf(octet, sizeof(octet), i ? ":%02x" : "%02x", aBytes[i]);
    out += octet;
  }
  return out;
}

inline std::string Run(const std::string& aPcap, const std::string& aOptions) {
  const std::string command = "tshark -r " + aPcap + " " + aOptions + " -T json 2>/dev/null";
  std::string out;
  FILE* pipe = popen(command.c_str(), "r");
  char buffer[4096];
  size_t n = 0;
  while (pipe != nullptr && (n = fread(buffer, 1, sizeof(buffer), pipe)) > 0) out.append(buffer, n);
  if (pipe != nullptr) pclose(pipe);
  return out;
}

inline void WritePcap(const std::string& aPath, const std::vector<std::vector<uint8_t>>& aFrames) {
  FILE* file = std::fopen(aPath.c_str(), "wb");
  ASSERT_NE(file, nullptr);
  uint8_t header[24];
  phy::WritePcapGlobalHeader(header, phy::PcapLinkType::kIeee802154WithFcs);
  std::fwrite(header, 1, sizeof(header), file);
  uint32_t second = 1;
  for (const auto& frame : aFrames) {
    const uint32_t record[4] = {second++, 0, static_cast<uint32_t>(frame.size()), static_cast<uint32_t>(frame.size())};
    std::fwrite(record, 1, sizeof(record), file);  // Little-endian host, as the global header's magic says.
    std::fwrite(frame.data(), 1, frame.size(), file);
  }
  std::fclose(file);
}

// True if tshark's JSON has the field with this value.
inline bool HasField(const std::string& aJson, const std::string& aName, const std::string& aValue) {
  return aJson.find("\"" + aName + "\": \"" + aValue + "\"") != std::string::npos;
}

}  // namespace bsn::tshark
