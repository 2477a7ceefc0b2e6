// Standalone runner: bench_streaming_capacity [--json] [--seconds S] [--seed N]
//                    [--compact | --typical | --full-header | --worst-case] (the docs' compact size model, the
//                    synthetic slot-form model with 1 batch in 30 at the worst case, the typical delta batch with
//                    its full header, or every batch at the full delta batch's worst case, instead of the measured
//                    full-body walking trace) [--lower-body] (the lower-body-7 trace) [--admit p50|p90|p99]
//                    [--mode bsn|nonbeacon|gts --rate HZ --fer P --nodes N [--bo 1|2] [--lifs] [--retx R]
//                    [--secured]]  (one run; --retx: the bsn schedule's retransmission slots, default 2 or 4)
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>

#include "capacity_bench.hpp"

int main(int aArgc, char** aArgv) {
  bsn::bench::CapacityBenchOptions options;
  bsn::bench::CapacityRun one;
  bool json = false;
  bool single = false;
  for (int i = 1; i < aArgc; ++i) {
    const std::string arg = aArgv[i];
    const bool hasValue = i + 1 < aArgc;
    if (arg == "--json") {
      json = true;
    } else if (arg == "--seconds" && hasValue) {
      options.seconds = std::atof(aArgv[++i]);
      one.seconds = options.seconds;
    } else if (arg == "--seed" && hasValue) {
      options.seed = std::strtoull(aArgv[++i], nullptr, 10);
      one.seed = options.seed;
    } else if (arg == "--rate" && hasValue) {
      one.rateHz = static_cast<uint32_t>(std::atoi(aArgv[++i]));
      single = true;
    } else if (arg == "--fer" && hasValue) {
      one.frameErrorRate = std::atof(aArgv[++i]);
    } else if (arg == "--nodes" && hasValue) {
      one.nodes = static_cast<uint32_t>(std::atoi(aArgv[++i]));
      single = true;
    } else if (arg == "--typical") {
      options.size = bsn::bench::DeltaBatchTypical();
      one.size = options.size;
    } else if (arg == "--lower-body") {
      bsn::bench::TraceSpec spec;
      spec.body = bsn::bench::TraceBody::kLowerBody7;
      options.size = bsn::bench::DeltaBatchMeasured(spec);
      one.size = options.size;
    } else if (arg == "--admit" && hasValue) {
      const std::string quantile = aArgv[++i];
      options.size.admitQuantile = quantile == "p50" ? 0.5 : quantile == "p99" ? 0.99 : 0.9;
      one.size.admitQuantile = options.size.admitQuantile;
    } else if (arg == "--compact") {
      options.size = bsn::bench::CompactModel();
      one.size = options.size;
    } else if (arg == "--burst-every" && hasValue) {
      // Set after the size model flag: 1 batch in N at the worst case, 0 none.
      options.size.burstEvery = static_cast<uint8_t>(std::atoi(aArgv[++i]));
      one.size.burstEvery = options.size.burstEvery;
    } else if (arg == "--full-header") {
      options.size = bsn::bench::DeltaBatchTypicalFullHeader();
      one.size = options.size;
    } else if (arg == "--worst-case") {
      options.size = bsn::bench::DeltaBatchWorstCase();
      one.size = options.size;
    } else if (arg == "--lifs") {
      one.standardIfs = true;
    } else if (arg == "--tuned-csma") {
      one.tunedCsma = true;
    } else if (arg == "--turnaround-gap") {
      one.standardIfs = false;
    } else if (arg == "--retx" && hasValue) {
      one.retxSlots = std::atoi(aArgv[++i]);
    } else if (arg == "--bo" && hasValue) {
      one.beaconOrder = static_cast<uint8_t>(std::atoi(aArgv[++i]));
    } else if (arg == "--secured") {
      one.secured = true;
    } else if (arg == "--mode" && hasValue) {
      const std::string mode = aArgv[++i];
      one.mode = mode == "nonbeacon" ? bsn::bench::StreamMacMode::kNonbeacon
                 : mode == "gts"     ? bsn::bench::StreamMacMode::kGts
                                     : bsn::bench::StreamMacMode::kBsn;
    } else {
      std::cerr << "usage: bench_streaming_capacity [--json] [--seconds S] [--seed N] [--compact|--typical|--full-header|--worst-case] [--lower-body] [--admit p50|p90|p99] [--burst-every N] [--mode M --rate HZ --fer P --nodes N [--bo 1|2] [--lifs] [--retx R] [--secured]]\n";
      return 2;
    }
  }
  if (options.seconds <= 0 || one.rateHz == 0) {
    std::cerr << "bench_streaming_capacity: --seconds and --rate must be positive\n";
    return 2;
  }
  if (single) {
    const bsn::bench::CapacityRunResult r = bsn::bench::RunCapacity(one);
    std::cout << bsn::bench::StreamMacModeName(one.mode) << " nodes " << one.nodes << " rate " << one.rateHz << " fer "
              << one.frameErrorRate << (one.secured ? " secured" : "") << ": admission " << r.admission << " shortfall "
              << r.shortfallMs << " ms, samples " << r.samples << " delivered " << r.delivered << " ratio "
              << r.deliveryRatio << " p99 " << r.p99LatencyMs << " ms util " << r.channelUtilisation << " retx "
              << r.retransmissions << " dup " << r.duplicates << " no_ack " << r.noAck << " channel_access "
              << r.channelAccessFailures << " queue_full " << r.queueOverflows << " security_failures " << r.securityFailures << (bsn::bench::MeetsTarget(r) ? " PASS" : " FAIL") << "\n";
    return 0;
  }
  return bsn::bench::PrintCapacityBench(options, json, std::cout);
}
