// The `bsn sim star` scenario rebuilt on ns-3's lr-wpan model (ns-3 3.37),
// so bench-ns3.sh can print both simulators' delivery and speed side by side
// from one run. Same geometry, traffic and channel as the star preset
// (sim/src/presets.cpp): N end devices evenly on a circle of radius D around
// a PAN coordinator, each sending a P-octet MSDU with ACK request every 1/R s
// from a uniform random start offset in [0, 1/R), nonbeacon unslotted CSMA-CA
// with ns-3's (= the standard's) default MAC PIB, log-distance path loss with
// exponent 3 and 46.6777 dB at 1 m (free space at 2.45 GHz), 0 dBm, channel 11.
//
// Usage: bench_ns3_star NODES RATE_HZ PAYLOAD DISTANCE_M DURATION_S SEED
// Prints one JSON object: sent, confirmed (McpsDataConfirm SUCCESS),
// delivered (distinct MSDUs indicated at the coordinator), delivery_ratio,
// sim_seconds, wall_seconds (setup, Simulator::Run and teardown, as `bsn sim`
// times its run) and run_seconds (Simulator::Run alone).

#include <ns3/core-module.h>
#include <ns3/lr-wpan-module.h>
#include <ns3/mobility-module.h>
#include <ns3/network-module.h>
#include <ns3/propagation-module.h>
#include <ns3/spectrum-module.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <utility>
#include <vector>

using namespace ns3;

namespace {

constexpr double kPathLossExponent = 3.0;
constexpr double kReferenceLossDb  = 46.6777; // 20 log10(4 pi 1 m / lambda), 2.45 GHz
constexpr uint16_t kPanId          = 0x1234;
constexpr uint16_t kCoordinatorShort = 0x0000;

struct Counters
{
    uint64_t mSent      = 0;
    uint64_t mConfirmed = 0;
    uint64_t mNoAck     = 0;
    uint64_t mAccessFailures = 0;
    std::set<std::pair<uint32_t, uint32_t>> mDelivered; // (node, msdu counter): duplicates from lost ACKs count once
};

Counters gCounters; // ns-3 callbacks are free functions; this is a host bench program

struct NodeTraffic
{
    Ptr<LrWpanMac> mMac;
    uint32_t       mIndex   = 0;
    uint32_t       mCounter = 0;
    uint32_t       mPayload = 0;
    Time           mPeriod;
    Time           mStop;
};

void OnDataConfirm(McpsDataConfirmParams aParams)
{
    switch (aParams.m_status)
    {
    case IEEE_802_15_4_SUCCESS:
        gCounters.mConfirmed++;
        break;
    case IEEE_802_15_4_NO_ACK:
        gCounters.mNoAck++;
        break;
    case IEEE_802_15_4_CHANNEL_ACCESS_FAILURE:
        gCounters.mAccessFailures++;
        break;
    default:
        break;
    }
}

void OnDataIndication(McpsDataIndicationParams aParams, Ptr<Packet> aPacket)
{
    (void)aParams;
    uint8_t head[8] = {};
    if (aPacket->GetSize() < sizeof(head))
    {
        return;
    }
    aPacket->CopyData(head, sizeof(head));
    uint32_t node = 0;
    uint32_t counter = 0;
    for (int i = 0; i < 4; i++)
    {
        node |= static_cast<uint32_t>(head[i]) << (8 * i);
        counter |= static_cast<uint32_t>(head[4 + i]) << (8 * i);
    }
    gCounters.mDelivered.insert({node, counter});
}

Mac16Address ShortAddress(uint16_t aValue)
{
    uint8_t bytes[2] = {static_cast<uint8_t>(aValue >> 8), static_cast<uint8_t>(aValue)};
    Mac16Address address;
    address.CopyFrom(bytes);
    return address;
}

void SendOne(NodeTraffic *aTraffic)
{
    if (Simulator::Now() >= aTraffic->mStop)
    {
        return;
    }
    std::vector<uint8_t> msdu(aTraffic->mPayload, 0);
    for (int i = 0; i < 4 && static_cast<uint32_t>(i) < aTraffic->mPayload; i++)
    {
        msdu[i] = static_cast<uint8_t>(aTraffic->mIndex >> (8 * i));
    }
    for (int i = 0; i < 4 && static_cast<uint32_t>(4 + i) < aTraffic->mPayload; i++)
    {
        msdu[4 + i] = static_cast<uint8_t>(aTraffic->mCounter >> (8 * i));
    }
    Ptr<Packet> packet = Create<Packet>(msdu.data(), static_cast<uint32_t>(msdu.size()));

    McpsDataRequestParams params;
    params.m_srcAddrMode = SHORT_ADDR;
    params.m_dstAddrMode = SHORT_ADDR;
    params.m_dstPanId    = kPanId;
    params.m_dstAddr     = ShortAddress(kCoordinatorShort);
    params.m_msduHandle  = static_cast<uint8_t>(aTraffic->mCounter);
    params.m_txOptions   = TX_OPTION_ACK;
    aTraffic->mMac->McpsDataRequest(params, packet);

    gCounters.mSent++;
    aTraffic->mCounter++;
    Simulator::Schedule(aTraffic->mPeriod, &SendOne, aTraffic);
}

} // namespace

int main(int argc, char **argv)
{
    if (argc != 7)
    {
        std::fprintf(stderr, "usage: %s NODES RATE_HZ PAYLOAD DISTANCE_M DURATION_S SEED\n", argv[0]);
        return 2;
    }
    const uint32_t nodes    = static_cast<uint32_t>(std::strtoul(argv[1], nullptr, 10));
    const double   rate     = std::strtod(argv[2], nullptr);
    const uint32_t payload  = static_cast<uint32_t>(std::strtoul(argv[3], nullptr, 10));
    const double   distance = std::strtod(argv[4], nullptr);
    const double   duration = std::strtod(argv[5], nullptr);
    const uint32_t seed     = static_cast<uint32_t>(std::strtoul(argv[6], nullptr, 10));
    if (nodes == 0 || rate <= 0.0 || payload < 8 || payload > 102 || distance <= 0.0 || duration <= 0.0 || seed == 0)
    {
        std::fprintf(stderr, "bench_ns3_star: need NODES >= 1, RATE_HZ > 0, 8 <= PAYLOAD <= 102, DISTANCE_M > 0, "
                             "DURATION_S > 0, SEED >= 1\n");
        return 2;
    }

    // Timed like `bsn sim` times RunStar: building the network, the run and
    // tearing it down (argument parsing and printing excluded).
    const auto start = std::chrono::steady_clock::now();
    RngSeedManager::SetSeed(seed);
    RngSeedManager::SetRun(1);

    Ptr<SingleModelSpectrumChannel> channel = CreateObject<SingleModelSpectrumChannel>();
    Ptr<LogDistancePropagationLossModel> loss = CreateObject<LogDistancePropagationLossModel>();
    loss->SetPathLossExponent(kPathLossExponent);
    loss->SetReference(1.0, kReferenceLossDb);
    channel->AddPropagationLossModel(loss);
    channel->SetPropagationDelayModel(CreateObject<ConstantSpeedPropagationDelayModel>());

    NodeContainer all;
    all.Create(nodes + 1);
    std::vector<Ptr<LrWpanNetDevice>> devices;
    for (uint32_t i = 0; i <= nodes; i++)
    {
        Ptr<LrWpanNetDevice> device = CreateObject<LrWpanNetDevice>();
        device->SetAddress(ShortAddress(static_cast<uint16_t>(i)));
        device->SetChannel(channel);
        device->GetMac()->SetPanId(kPanId);
        all.Get(i)->AddDevice(device);

        Ptr<ConstantPositionMobilityModel> mobility = CreateObject<ConstantPositionMobilityModel>();
        if (i == 0)
        {
            mobility->SetPosition(Vector(0.0, 0.0, 0.0));
        }
        else
        {
            const double angle = 2.0 * M_PI * (i - 1) / nodes;
            mobility->SetPosition(Vector(distance * std::cos(angle), distance * std::sin(angle), 0.0));
        }
        device->GetPhy()->SetMobility(mobility);
        device->GetMac()->SetMcpsDataConfirmCallback(MakeCallback(&OnDataConfirm));
        devices.push_back(device);
    }
    devices[0]->GetMac()->SetMcpsDataIndicationCallback(MakeCallback(&OnDataIndication));

    const Time period = Seconds(1.0 / rate);
    const Time stop   = Seconds(duration);
    Ptr<UniformRandomVariable> offset = CreateObject<UniformRandomVariable>();
    std::vector<NodeTraffic> traffic(nodes);
    for (uint32_t i = 0; i < nodes; i++)
    {
        traffic[i].mMac     = devices[i + 1]->GetMac();
        traffic[i].mIndex   = i + 1;
        traffic[i].mPayload = payload;
        traffic[i].mPeriod  = period;
        traffic[i].mStop    = stop;
        Simulator::Schedule(Seconds(offset->GetValue(0.0, 1.0 / rate)), &SendOne, &traffic[i]);
    }

    // Let the frames in flight at `duration` finish (backoffs + retries < 0.1 s).
    Simulator::Stop(stop + Seconds(0.1));
    const auto runStart = std::chrono::steady_clock::now();
    Simulator::Run();
    const double run = std::chrono::duration<double>(std::chrono::steady_clock::now() - runStart).count();
    Simulator::Destroy();
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

    const uint64_t delivered = gCounters.mDelivered.size();
    std::printf("{\"simulator\":\"ns-3 lr-wpan\",\"nodes\":%u,\"rate\":%g,\"payload\":%u,\"distance\":%g,"
                "\"sent\":%llu,\"confirmed\":%llu,\"no_ack\":%llu,\"channel_access_failures\":%llu,"
                "\"delivered\":%llu,\"delivery_ratio\":%.6f,\"sim_seconds\":%g,\"wall_seconds\":%.6f,"
                "\"run_seconds\":%.6f}\n",
                nodes, rate, payload, distance, static_cast<unsigned long long>(gCounters.mSent),
                static_cast<unsigned long long>(gCounters.mConfirmed),
                static_cast<unsigned long long>(gCounters.mNoAck),
                static_cast<unsigned long long>(gCounters.mAccessFailures),
                static_cast<unsigned long long>(delivered),
                gCounters.mSent == 0 ? 0.0 : static_cast<double>(delivered) / gCounters.mSent, duration, wall, run);
    return 0;
}
