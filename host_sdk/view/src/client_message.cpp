// Flat JSON object parsing for page commands (client_message.hpp).
#include "bsn/view/client_message.hpp"

#include <cctype>
#include <cstdlib>

namespace bsn::view {

namespace {

class Parser {
 public:
  explicit Parser(const std::string& aText) : mText(aText) {}

  ClientMessage ParseObject() {
    ClientMessage message;
    SkipSpace();
    Expect('{');
    SkipSpace();
    if (Peek() == '}') {
      ++mPos;
    } else {
      for (;;) {
        SkipSpace();
        std::string key = ParseString();
        SkipSpace();
        Expect(':');
        SkipSpace();
        message.fields[key] = ParseValue();
        SkipSpace();
        if (Peek() == ',') {
          ++mPos;
          continue;
        }
        Expect('}');
        break;
      }
    }
    SkipSpace();
    if (mPos != mText.size()) {
      Fail("end of message");
    }
    return message;
  }

 private:
  [[noreturn]] void Fail(const char* aExpected) const {
    throw ClientMessageError("message: expected " + std::string(aExpected) + " at offset " + std::to_string(mPos));
  }

  char Peek() const { return mPos < mText.size() ? mText[mPos] : '\0'; }

  void SkipSpace() {
    while (mPos < mText.size() && std::isspace(static_cast<unsigned char>(mText[mPos]))) {
      ++mPos;
    }
  }

  void Expect(char aChar) {
    if (Peek() != aChar) {
      const char expected[4] = {'\'', aChar, '\'', '\0'};
      Fail(expected);
    }
    ++mPos;
  }

  bool Consume(const char* aWord) {
    const std::string word(aWord);
    if (mText.compare(mPos, word.size(), word) == 0) {
      mPos += word.size();
      return true;
    }
    return false;
  }

  std::string ParseString() {
    Expect('"');
    std::string out;
    while (mPos < mText.size() && mText[mPos] != '"') {
      char c = mText[mPos++];
      if (static_cast<unsigned char>(c) < 0x20) {
        Fail("no control character inside a string");
      }
      if (c == '\\') {
        const char e = Peek();
        ++mPos;
        switch (e) {
          case '"':
          case '\\':
          case '/':
            c = e;
            break;
          case 'n':
            c = '\n';
            break;
          case 't':
            c = '\t';
            break;
          default:
            // \uXXXX and the rest are not needed by any command.
            Fail("one of the escapes \\\" \\\\ \\/ \\n \\t");
        }
      }
      out += c;
    }
    Expect('"');
    return out;
  }

  ClientMessage::Value ParseValue() {
    ClientMessage::Value value;
    const char c = Peek();
    if (c == '"') {
      value.kind = ClientMessage::Value::Kind::kString;
      value.text = ParseString();
    } else if (c == '-' || std::isdigit(static_cast<unsigned char>(c))) {
      const char* begin = mText.c_str() + mPos;
      char* end = nullptr;
      value.number = std::strtod(begin, &end);
      if (end == begin) {
        Fail("a number");
      }
      mPos += static_cast<size_t>(end - begin);
      value.kind = ClientMessage::Value::Kind::kNumber;
    } else if (Consume("true")) {
      value.kind = ClientMessage::Value::Kind::kBool;
      value.boolean = true;
    } else if (Consume("false")) {
      value.kind = ClientMessage::Value::Kind::kBool;
    } else if (Consume("null")) {
      value.kind = ClientMessage::Value::Kind::kNull;
    } else {
      Fail("a string, number, true, false or null (objects and arrays are not commands)");
    }
    return value;
  }

  const std::string& mText;
  size_t mPos = 0;
};

}  // namespace

ClientMessage ClientMessage::Parse(const std::string& aText) { return Parser(aText).ParseObject(); }

std::string ClientMessage::GetString(const std::string& aKey) const {
  const auto it = fields.find(aKey);
  if (it == fields.end()) {
    throw ClientMessageError("message: missing \"" + aKey + "\"");
  }
  if (it->second.kind != Value::Kind::kString) {
    throw ClientMessageError("message: \"" + aKey + "\" must be a string");
  }
  return it->second.text;
}

std::string ClientMessage::GetString(const std::string& aKey, const std::string& aDefault) const {
  return Has(aKey) ? GetString(aKey) : aDefault;
}

double ClientMessage::GetNumber(const std::string& aKey) const {
  const auto it = fields.find(aKey);
  if (it == fields.end()) {
    throw ClientMessageError("message: missing \"" + aKey + "\"");
  }
  if (it->second.kind != Value::Kind::kNumber) {
    throw ClientMessageError("message: \"" + aKey + "\" must be a number");
  }
  return it->second.number;
}

double ClientMessage::GetNumber(const std::string& aKey, double aDefault) const {
  return Has(aKey) ? GetNumber(aKey) : aDefault;
}

uint16_t ParseShortAddress(const std::string& aText) {
  if (aText == "all") {
    return 0xFFFF;
  }
  const bool hex = aText.size() > 2 && aText[0] == '0' && (aText[1] == 'x' || aText[1] == 'X');
  const char* begin = aText.c_str();
  char* end = nullptr;
  const unsigned long value = std::strtoul(begin, &end, hex ? 16 : 10);
  if (aText.empty() || end != begin + aText.size() || value > 0xFFFF) {
    throw ClientMessageError("message: node must be \"all\", a short address like \"0x0003\" or a number 0..65535, got \"" +
                             aText + "\"");
  }
  return static_cast<uint16_t>(value);
}

}  // namespace bsn::view
