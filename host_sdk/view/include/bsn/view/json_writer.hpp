// A small streaming JSON writer for the view's WebSocket and HTTP messages:
// objects and arrays nest, commas are placed for the caller, strings are
// escaped (RFC 8259 section 7), non-finite numbers become null (JSON has no
// NaN; a lost sample slot's values are NaN).
#pragma once

#include <cstdint>
#include <string>

namespace bsn::view {

class JsonWriter {
 public:
  JsonWriter& BeginObject();
  JsonWriter& EndObject();
  JsonWriter& BeginArray();
  JsonWriter& EndArray();
  // The key of the next value inside an object.
  JsonWriter& Key(const char* aKey);

  JsonWriter& String(const std::string& aValue);
  JsonWriter& Number(double aValue, int aDecimals = 6);
  JsonWriter& Integer(int64_t aValue);
  JsonWriter& Unsigned(uint64_t aValue);
  JsonWriter& Bool(bool aValue);
  JsonWriter& Null();
  // A value already serialised (e.g. a document from stats_json.hpp).
  JsonWriter& Raw(const std::string& aJson);

  const std::string& Text() const { return mText; }
  std::string Take() { return std::move(mText); }

 private:
  void BeforeValue();

  std::string mText;
  bool mNeedComma = false;
  bool mAfterKey = false;
};

}  // namespace bsn::view
