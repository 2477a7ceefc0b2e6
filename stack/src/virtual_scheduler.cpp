// Binary min-heap of timers keyed by (fire time, start sequence): the start
// sequence breaks ties so simultaneous events run in the order scheduled.
#include "bsn/stack/virtual_scheduler.hpp"

namespace bsn {

bool VirtualScheduler::Before(Timer* aA, Timer* aB) {
  if (aA->FireTime() != aB->FireTime()) return aA->FireTime() < aB->FireTime();
  return aA->Sequence() < aB->Sequence();
}

void VirtualScheduler::Place(size_t aIndex, Timer* aTimer) {
  mHeap[aIndex] = aTimer;
  aTimer->HeapIndex() = aIndex;
}

void VirtualScheduler::SiftUp(size_t aIndex) {
  Timer* timer = mHeap[aIndex];
  while (aIndex > 0) {
    const size_t parent = (aIndex - 1) / 2;
    if (!Before(timer, mHeap[parent])) break;
    Place(aIndex, mHeap[parent]);
    aIndex = parent;
  }
  Place(aIndex, timer);
}

void VirtualScheduler::SiftDown(size_t aIndex) {
  Timer* timer = mHeap[aIndex];
  const size_t count = mHeap.size();
  for (;;) {
    size_t child = 2 * aIndex + 1;
    if (child >= count) break;
    if (child + 1 < count && Before(mHeap[child + 1], mHeap[child])) ++child;
    if (!Before(mHeap[child], timer)) break;
    Place(aIndex, mHeap[child]);
    aIndex = child;
  }
  Place(aIndex, timer);
}

void VirtualScheduler::Add(Timer& aTimer) {
  aTimer.SetSequence(mNextSequence++);
  mHeap.push_back(&aTimer);
  aTimer.HeapIndex() = mHeap.size() - 1;
  SiftUp(mHeap.size() - 1);
}

void VirtualScheduler::Remove(Timer& aTimer) {
  const size_t index = aTimer.HeapIndex();
  Timer* last = mHeap.back();
  mHeap.pop_back();
  if (index == mHeap.size()) return;  // it was the last one
  Place(index, last);
  if (index > 0 && Before(last, mHeap[(index - 1) / 2])) {
    SiftUp(index);
  } else {
    SiftDown(index);
  }
}

Timer* VirtualScheduler::PopFront() {
  Timer* front = mHeap.front();
  Timer* last = mHeap.back();
  mHeap.pop_back();
  if (mHeap.empty()) return front;
  // Bottom-up: the hole at the root goes down along the earlier child to a
  // leaf (one comparison a level), then the last timer fills it and sifts
  // up, which is short: it came from the bottom. Half the comparisons of
  // sifting the last timer down from the root, and the same order.
  size_t hole = 0;
  const size_t count = mHeap.size();
  for (;;) {
    size_t child = 2 * hole + 1;
    if (child >= count) break;
    if (child + 1 < count && Before(mHeap[child + 1], mHeap[child])) ++child;
    Place(hole, mHeap[child]);
    hole = child;
  }
  Place(hole, last);
  SiftUp(hole);
  return front;
}

bool VirtualScheduler::RunOne() {
  if (mHeap.empty()) return false;
  Timer* timer = PopFront();
  if (timer->FireTime() > mNow) mNow = timer->FireTime();
  ++mEventsRun;
  timer->Fire();
  return true;
}

void VirtualScheduler::RunUntil(TimeUs aTime) {
  while (!mHeap.empty() && mHeap.front()->FireTime() <= aTime) {
    RunOne();
  }
  if (aTime > mNow) mNow = aTime;
}

uint64_t VirtualScheduler::RunAll(uint64_t aLimit) {
  uint64_t count = 0;
  while (count < aLimit && RunOne()) ++count;
  return count;
}

}  // namespace bsn
