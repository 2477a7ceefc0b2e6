// libFuzzer target for the coordinator's slot-batch restorer (the bytes of
// a slot frame's MSDU come off the air). Input: 2 octets choosing the
// stream's period, then frames as [length octet, bit 7 = the coordinator
// reported a loss before it][that many octets]. Invariants: no crash or
// read past a frame; a restored batch never needs more than
// kBsnSlotBatchRestoredOctets over its slot form (the buffer is exactly
// that large); what it writes decodes, whenever nanopb can hold it, to the
// header the restorer reports; a refused frame changes nothing.
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "bsn/app/messages.hpp"
#include "bsn/mac/beacon/bsn_slot_batch.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* aData, size_t aSize) {
  if (aSize < 2) return 0;
  const uint32_t period = 5000 + (static_cast<uint32_t>(aData[0]) << 8 | aData[1]) % 95001;
  bsn::mac::BsnSlotBatchRestorer restorer;
  restorer.Configure(period, 0x12345678);
  size_t at = 2;
  while (at < aSize) {
    const uint8_t control = aData[at++];
    const size_t length = control & 0x7f;
    if (length > aSize - at) return 0;
    if ((control & 0x80) != 0) restorer.MarkLost();
    // Exact-size copies so ASan catches any access past either buffer.
    const std::vector<uint8_t> msdu(aData + at, aData + at + length);
    at += length;
    std::vector<uint8_t> out(length + bsn::mac::kBsnSlotBatchRestoredOctets);
    uint16_t outLength = 0;
    bsn::mac::BsnSlotBatchHeader header;
    const uint32_t nextBefore = restorer.NextIndex();
    const bool syncedBefore = restorer.IsSynced();
    const bsn::Error status = restorer.Restore(bsn::ByteView(msdu.data(), msdu.size()),
                                               bsn::MutableByteView(out.data(), out.size()), outLength, header);
    if (status == bsn::Error::kNoBufs) std::abort();  // the documented bound was too small
    if (status != bsn::Error::kNone) {
      if (restorer.NextIndex() != nextBefore || restorer.IsSynced() != syncedBefore) std::abort();
      continue;
    }
    if (outLength > out.size() || restorer.NextIndex() != header.firstSampleIndex + header.samples) std::abort();
    bsn_OrientationDeltaBatch batch = bsn_OrientationDeltaBatch_init_zero;
    // nanopb refuses values beyond its int16 array or over 96 of them: then
    // there is nothing to compare (the host would refuse the batch too).
    if (bsn::app::DecodeFields(bsn_OrientationDeltaBatch_fields, bsn::ByteView(out.data(), outLength), &batch) !=
        bsn::Error::kNone) {
      continue;
    }
    if (batch.first_sample_index != header.firstSampleIndex || batch.sample_period_us != period ||
        batch.first_sample_time_us != header.firstSampleTimeUs || batch.flags != header.flags ||
        batch.dropped_component != header.droppedComponent || batch.values_count != 3u * header.samples) {
      std::abort();
    }
  }
  return 0;
}
