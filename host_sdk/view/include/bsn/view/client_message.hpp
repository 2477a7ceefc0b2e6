// Messages from the page: one flat JSON object per WebSocket text message,
// e.g. {"cmd":"identify","node":"0x0003","value":5}. The parser accepts
// exactly that shape (string, number, true/false/null values; no nesting) and
// says what was wrong otherwise, so a bad message is answered with an error
// and never reaches a node. The commands are listed in docs/view.md.
#pragma once

#include <map>
#include <optional>
#include <stdexcept>
#include <string>

namespace bsn::view {

class ClientMessageError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct ClientMessage {
  struct Value {
    enum class Kind { kString, kNumber, kBool, kNull };
    Kind kind = Kind::kNull;
    std::string text;
    double number = 0.0;
    bool boolean = false;
  };

  std::map<std::string, Value> fields;

  // Throws ClientMessageError naming the offset and what was expected.
  static ClientMessage Parse(const std::string& aText);

  bool Has(const std::string& aKey) const { return fields.count(aKey) != 0; }
  // The field as a string; throws ClientMessageError when absent or not a string.
  std::string GetString(const std::string& aKey) const;
  std::string GetString(const std::string& aKey, const std::string& aDefault) const;
  // The field as a number; throws when present but not a number.
  double GetNumber(const std::string& aKey, double aDefault) const;
  double GetNumber(const std::string& aKey) const;
};

// "0x0003", "3" or "all" (-> 0xFFFF): a node's short address as the page
// sends it. Throws ClientMessageError otherwise.
uint16_t ParseShortAddress(const std::string& aText);

}  // namespace bsn::view
