// Lower-envelope line fit of host time over network time (clock_mapper.hpp).
#include "bsn/host/clock_mapper.hpp"

#include <cmath>

namespace bsn::host {

namespace {
int64_t FloorDiv(int64_t aA, int64_t aB) {
  const int64_t q = aA / aB;
  return (aA % aB != 0 && ((aA < 0) != (aB < 0))) ? q - 1 : q;
}
}  // namespace

double ClockMapper::Predict(int64_t aNetworkUs) const {
  return mInterceptUs + mSlope * static_cast<double>(aNetworkUs - mRefNetworkUs);
}

void ClockMapper::AddObservation(int64_t aNetworkUs, int64_t aHostUs) {
  const int64_t delta = aHostUs - aNetworkUs;
  if (mHaveFit) {
    const bool backwards = aNetworkUs + mSettings.resetThresholdUs < mLastNetworkUs;
    const bool offLine = std::fabs(static_cast<double>(delta) - Predict(aNetworkUs)) >
                         static_cast<double>(mSettings.resetThresholdUs);
    if (backwards || offLine) {
      mBins.clear();
      mHaveFit = false;
      ++mResets;
    }
  }
  mLastNetworkUs = aNetworkUs;
  const int64_t index = FloorDiv(aNetworkUs, mSettings.binUs);
  if (!mBins.empty() && mBins.back().index == index) {
    if (delta < mBins.back().deltaUs) {
      mBins.back().deltaUs = delta;
      mBins.back().networkUs = aNetworkUs;
      if (mBins.size() == 1) {
        Refit();  // the filling bin is in the fit only while it is the only one
      }
    }
    return;
  }
  if (!mBins.empty() && index < mBins.back().index) {
    // Slightly out of order within the reset threshold: fold into its bin.
    for (Bin& bin : mBins) {
      if (bin.index == index && delta < bin.deltaUs) {
        bin.deltaUs = delta;
        bin.networkUs = aNetworkUs;
        Refit();
      }
    }
    return;
  }
  mBins.push_back(Bin{index, aNetworkUs, delta});
  while (!mBins.empty() && (index - mBins.front().index) * mSettings.binUs > mSettings.windowUs) {
    mBins.pop_front();
  }
  Refit();
}

void ClockMapper::Refit() {
  if (mBins.empty()) {
    mHaveFit = false;
    return;
  }
  // The newest bin is still filling: its minimum is not yet a lower-envelope
  // point, so once there are complete bins it stays out of the fit.
  const size_t used = mBins.size() >= 2 ? mBins.size() - 1 : 1;
  mRefNetworkUs = mBins[used - 1].networkUs;
  const double n = static_cast<double>(used);
  double meanX = 0.0;
  double meanY = 0.0;
  for (size_t i = 0; i < used; ++i) {
    const Bin& bin = mBins[i];
    meanX += static_cast<double>(bin.networkUs - mRefNetworkUs);
    meanY += static_cast<double>(bin.deltaUs);
  }
  meanX /= n;
  meanY /= n;
  double sxx = 0.0;
  double sxy = 0.0;
  for (size_t i = 0; i < used; ++i) {
    const Bin& bin = mBins[i];
    const double dx = static_cast<double>(bin.networkUs - mRefNetworkUs) - meanX;
    sxx += dx * dx;
    sxy += dx * (static_cast<double>(bin.deltaUs) - meanY);
  }
  // Drift needs at least two bins some seconds apart; until then, offset only.
  const bool canFitSlope = used >= 3 && sxx > 0.0;
  mSlope = canFitSlope ? sxy / sxx : 0.0;
  mInterceptUs = meanY - mSlope * meanX;
  mHaveFit = true;
}

int64_t ClockMapper::ToHostUs(int64_t aNetworkUs) const {
  if (!mHaveFit) {
    return aNetworkUs;
  }
  // Round half away from zero, as llround, without the library call (this
  // runs once per decoded sample).
  const double offset = Predict(aNetworkUs);
  return aNetworkUs + static_cast<int64_t>(offset < 0.0 ? offset - 0.5 : offset + 0.5);
}

}  // namespace bsn::host
