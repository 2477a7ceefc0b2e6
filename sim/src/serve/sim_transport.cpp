// The sim: transport: see sim_transport.hpp. A PacedRun's thread is the
// transport's I/O thread, so handlers run there one at a time, as the
// Transport contract asks.
#include "bsn/sim/serve/sim_transport.hpp"

#include <cstdio>
#include <cstdlib>
#include <mutex>

#include "bsn/sim/body/body_scenario.hpp"
#include "bsn/sim/scenario.hpp"
#include "bsn/sim/serve/paced_run.hpp"

namespace bsn::sim {

namespace {

class SimTransport final : public host::Transport {
 public:
  SimTransport(const std::string& aName, std::unique_ptr<BodyNetwork> aNetwork, const PacedRunOptions& aOptions,
               double aSeconds)
      : mName(aName), mRealTime(aOptions.realTime), mSeconds(aSeconds), mRun(std::move(aNetwork), aOptions) {}
  ~SimTransport() override { Close(); }

  void Start(DataHandler aOnData, ClosedHandler aOnClosed) override {
    mRun.Start(
        [onData = std::move(aOnData)](TimeUs, ByteView aBytes) {
          if (onData) onData(host::HostNowUs(), aBytes);
        },
        [aOnClosed](const BodyNetworkResult&) {
          if (aOnClosed) aOnClosed({}, "end of simulation");
        },
        [aOnClosed](const std::string& aWhat) {
          if (aOnClosed) aOnClosed(std::make_error_code(std::errc::io_error), "simulation failed: " + aWhat);
        });
  }
  void Write(ByteView aBytes) override { mRun.Inject(aBytes); }
  void Close() override { mRun.Stop(); }
  std::string Describe() const override {
    char text[160];
    std::snprintf(text, sizeof(text), "simulated %s (%s, %.0f s)", mName.c_str(),
                  mRealTime ? "real time" : "as fast as possible", mSeconds);
    return text;
  }

 private:
  std::string mName;
  bool mRealTime;
  double mSeconds;
  PacedRun mRun;
};

double GetDouble(const host::Uri& aUri, const std::string& aKey, double aDefault) {
  const std::string text = aUri.Get(aKey);
  if (text.empty()) return aDefault;
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || !(value > 0.0)) {
    throw host::UriError("sim: " + aKey + " must be a number > 0, got '" + text + "'");
  }
  return value;
}

}  // namespace

BodyRun LoadBodyRun(const std::string& aNameOrPath, const std::vector<std::string>& aOverrides) {
  const Scenario scenario = LoadScenario(aNameOrPath, aOverrides);
  if (scenario.kind != "body") {
    throw ScenarioError("scenario '" + scenario.name + "' is a " + scenario.kind +
                        " scenario: only body scenarios have a coordinator host link to stream");
  }
  BodyRun run;
  run.name = scenario.name;
  run.config = BodyNetworkConfigFromScenario(scenario);
  run.options.faults = scenario.faults;
  run.options.interference = scenario.interference;
  return run;
}

std::unique_ptr<host::Transport> OpenSimTransport(const host::Uri& aUri) {
  std::string name = aUri.path.empty() ? aUri.authority : aUri.path;
  if (name.empty()) throw host::UriError("sim: expected sim:SCENARIO (e.g. sim:lower-body-7)");
  for (const auto& [key, value] : aUri.query) {
    if (key != "realtime" && key != "seconds" && key != "seed" && key != "speed") {
      throw host::UriError("sim: unknown query key '" + key + "' (expected realtime, seconds, seed, speed)");
    }
  }
  std::vector<std::string> overrides;
  if (!aUri.Get("seconds").empty()) overrides.push_back("duration=" + std::to_string(GetDouble(aUri, "seconds", 1.0)));
  if (!aUri.Get("seed").empty()) overrides.push_back("seed=" + std::to_string(aUri.GetUnsigned("seed", 1)));
  PacedRunOptions options;
  const unsigned long realTime = aUri.GetUnsigned("realtime", 1);
  if (realTime > 1) throw host::UriError("sim: realtime must be 0 or 1");
  options.realTime = realTime == 1;
  options.speed = GetDouble(aUri, "speed", 1.0);
  try {
    BodyRun run = LoadBodyRun(name, overrides);
    auto network = std::make_unique<BodyNetwork>(run.config, run.options);
    return std::make_unique<SimTransport>(run.name, std::move(network), options, run.config.seconds);
  } catch (const ScenarioError& error) {
    throw host::TransportError(std::string("sim: ") + error.what());
  } catch (const std::invalid_argument& error) {
    throw host::TransportError(std::string("sim: ") + error.what());
  }
}

void RegisterSimTransport(host::TransportRegistry& aRegistry) {
  aRegistry.Register("sim", [](const host::Uri& aUri) { return OpenSimTransport(aUri); });
}

}  // namespace bsn::sim
