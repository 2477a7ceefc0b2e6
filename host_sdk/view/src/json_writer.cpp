// JSON text building (json_writer.hpp).
#include "bsn/view/json_writer.hpp"

#include <cmath>
#include <cstdio>

namespace bsn::view {

void JsonWriter::BeforeValue() {
  if (mAfterKey) {
    mAfterKey = false;
    return;
  }
  if (mNeedComma) {
    mText += ',';
  }
}

JsonWriter& JsonWriter::BeginObject() {
  BeforeValue();
  mText += '{';
  mNeedComma = false;
  return *this;
}

JsonWriter& JsonWriter::EndObject() {
  mText += '}';
  mNeedComma = true;
  return *this;
}

JsonWriter& JsonWriter::BeginArray() {
  BeforeValue();
  mText += '[';
  mNeedComma = false;
  return *this;
}

JsonWriter& JsonWriter::EndArray() {
  mText += ']';
  mNeedComma = true;
  return *this;
}

JsonWriter& JsonWriter::Key(const char* aKey) {
  if (mNeedComma) {
    mText += ',';
  }
  mNeedComma = false;
  String(aKey);
  mText += ':';
  mAfterKey = true;
  mNeedComma = false;
  return *this;
}

JsonWriter& JsonWriter::String(const std::string& aValue) {
  BeforeValue();
  mText += '"';
  for (const char c : aValue) {
    const unsigned char u = static_cast<unsigned char>(c);
    switch (c) {
      case '"':
        mText += "\\\"";
        break;
      case '\\':
        mText += "\\\\";
        break;
      case '\n':
        mText += "\\n";
        break;
      case '\r':
        mText += "\\r";
        break;
      case '\t':
        mText += "\\t";
        break;
      default:
        if (u < 0x20) {
          char escaped[8];
          std::snprintf(escaped, sizeof(escaped), "\\u%04x", u);
          mText += escaped;
        } else {
          mText += c;
        }
    }
  }
  mText += '"';
  mNeedComma = true;
  return *this;
}

JsonWriter& JsonWriter::Number(double aValue, int aDecimals) {
  if (!std::isfinite(aValue)) {
    return Null();
  }
  BeforeValue();
  char text[40];
  std::snprintf(text, sizeof(text), "%.*f", aDecimals, aValue);
  // Trim trailing zeros of the fraction: a 30 Hz frame of 24 nodes is
  // mostly numbers.
  std::string value(text);
  if (value.find('.') != std::string::npos) {
    while (value.back() == '0') {
      value.pop_back();
    }
    if (value.back() == '.') {
      value.pop_back();
    }
  }
  if (value == "-0") {
    value = "0";
  }
  mText += value;
  mNeedComma = true;
  return *this;
}

JsonWriter& JsonWriter::Integer(int64_t aValue) {
  BeforeValue();
  mText += std::to_string(aValue);
  mNeedComma = true;
  return *this;
}

JsonWriter& JsonWriter::Unsigned(uint64_t aValue) {
  BeforeValue();
  mText += std::to_string(aValue);
  mNeedComma = true;
  return *this;
}

JsonWriter& JsonWriter::Bool(bool aValue) {
  BeforeValue();
  mText += aValue ? "true" : "false";
  mNeedComma = true;
  return *this;
}

JsonWriter& JsonWriter::Null() {
  BeforeValue();
  mText += "null";
  mNeedComma = true;
  return *this;
}

JsonWriter& JsonWriter::Raw(const std::string& aJson) {
  BeforeValue();
  mText += aJson;
  mNeedComma = true;
  return *this;
}

}  // namespace bsn::view
