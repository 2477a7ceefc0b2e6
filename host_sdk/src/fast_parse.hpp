// Internal: the decoder's hot path. NodeFrame and OrientationBatch make up
// nearly every record of a stream; nanopb's table-driven decoder spends
// most of the host's decode time on them. These parsers read the canonical
// encoding of exactly these two messages (every field once, packed
// samples, no unknown fields, values within their int_size) straight into
// the nanopb structs, and hand anything else to nanopb, which stays the
// authority on what is valid. Same result as app::ParseMessage (checked by
// tests/host_sdk/fast_parse_test.cpp on valid and mutated messages).
#pragma once

#include "bsn/app/messages.hpp"

namespace bsn::host::detail {

[[nodiscard]] Error ParseNodeFrame(ByteView aBytes, bsn_NodeFrame& aFrame);
[[nodiscard]] Error ParseOrientationBatch(ByteView aBytes, bsn_OrientationBatch& aBatch);

}  // namespace bsn::host::detail
