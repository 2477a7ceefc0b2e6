// Internal: protobuf varint arithmetic for the size models of the batch
// messages (messages.cpp, delta_batch.cpp): the stack's wire helpers, which
// the slot-form writer and the MAC's restorer use too.
#pragma once

#include "bsn/stack/protobuf_wire.hpp"

namespace bsn {
namespace app {

using wire::VarintLength;
using wire::ZigZag;

}  // namespace app
}  // namespace bsn
