// Transport -> decoder -> display model, plus recording and commands (view_source.hpp).
#include "bsn/view/view_source.hpp"

#include <cstdlib>
#include <stdexcept>

#include "bsn/host/uri.hpp"

namespace bsn::view {

ViewSource::ViewSource(const std::string& aUri, DisplayModel& aModel, const host::DecoderSettings& aSettings)
    : mUri(aUri), mModel(aModel), mSettings(aSettings) {
  const host::Uri uri = host::Uri::Parse(aUri);
  if (uri.scheme == "file") {
    if (uri.Get("pace", "recorded") != "recorded") {
      throw host::UriError("view: a file: URI replays at the recorded pace (use ?speed=F to go faster), not pace=" +
                           uri.Get("pace"));
    }
    const std::string speedText = uri.Get("speed", "1");
    char* end = nullptr;
    const double speed = std::strtod(speedText.c_str(), &end);
    if (end == speedText.c_str() || *end != '\0' || !(speed > 0.0)) {
      throw host::UriError("view: speed must be a number > 0, got \"" + speedText + "\"");
    }
    if (!uri.authority.empty() || uri.path.empty()) {
      throw host::UriError("'" + aUri + "': expected file:REC.bsnrec or file:///ABSOLUTE/REC.bsnrec");
    }
    const std::string& path = uri.path;
    auto player = std::make_unique<ReplayPlayer>(path, speed, uri.Get("paused", "0") == "1");
    player->SetResetHandler([this] { ResetDecoder(); });
    mPlayer = player.get();
    mTransport = std::move(player);
  } else {
    mTransport = host::TransportRegistry::Default().Open(aUri);
  }
  mDecoder = std::make_unique<host::HostLinkDecoder>([this](const host::Event& aEvent) { mModel.OnEvent(aEvent); },
                                                     mSettings);
}

ViewSource::~ViewSource() { Close(); }

void ViewSource::Start() {
  mStarted = true;
  mTransport->Start([this](int64_t aHostTimeUs, ByteView aBytes) { OnBytes(aHostTimeUs, aBytes); },
                    [this](std::error_code aError, const std::string& aWhat) { OnClosed(aError, aWhat); });
}

void ViewSource::Close() {
  if (mClosed) {
    return;
  }
  mClosed = true;
  mTransport->Close();
  std::lock_guard<std::mutex> lock(mMutex);
  if (mRecorder) {
    mRecorder->Close();
    mRecorder.reset();
  }
}

void ViewSource::OnBytes(int64_t aHostTimeUs, ByteView aBytes) {
  std::lock_guard<std::mutex> lock(mMutex);
  if (mRecorder) {
    // Every byte, whatever the pages are doing: the recorder sits before
    // the display and nothing on the display side can hold it back.
    mRecorder->Write(aHostTimeUs, aBytes);
    mRecorder->FlushIfDue(host::HostNowUs());
  }
  mDecoder->Feed(aHostTimeUs, aBytes);
}

void ViewSource::OnClosed(std::error_code aError, const std::string& aWhat) {
  std::lock_guard<std::mutex> lock(mMutex);
  if (mRecorder) {
    mRecorder->Flush();
  }
  mEndReason = aError ? "error: " + aWhat : aWhat;
  mEnded = true;
}

void ViewSource::ResetDecoder() {
  std::lock_guard<std::mutex> lock(mMutex);
  mDecoder = std::make_unique<host::HostLinkDecoder>([this](const host::Event& aEvent) { mModel.OnEvent(aEvent); },
                                                     mSettings);
  mModel.Reset();
}

std::vector<host::NodeSummary> ViewSource::Nodes() const {
  std::lock_guard<std::mutex> lock(mMutex);
  return mDecoder->Nodes();
}

host::DecoderCounters ViewSource::Counters() const {
  std::lock_guard<std::mutex> lock(mMutex);
  return mDecoder->Counters();
}

std::string ViewSource::Describe() const { return mTransport->Describe(); }

bool ViewSource::Ended() const {
  if (mPlayer != nullptr && mPlayer->Position().ended) {
    return true;
  }
  return mEnded;
}

std::string ViewSource::EndReason() const {
  if (mPlayer != nullptr && mPlayer->Position().ended) {
    return "end of recording";
  }
  std::lock_guard<std::mutex> lock(mMutex);
  return mEndReason;
}

void ViewSource::StartReferenceFrame(uint16_t aShortAddress, size_t aSamples) {
  std::lock_guard<std::mutex> lock(mMutex);
  if (aShortAddress != host::NodeCommand::kAllNodes) {
    mDecoder->StartReferenceFrame(aShortAddress, aSamples);
    return;
  }
  for (const host::NodeSummary& node : mDecoder->Nodes()) {
    mDecoder->StartReferenceFrame(node.shortAddress, aSamples);
  }
}

uint16_t ViewSource::SendCommand(const host::NodeCommand& aCommand) {
  const uint16_t sequence = mNextSequence++;
  const std::vector<uint8_t> frame = host::EncodeNodeCommand(aCommand, sequence, mFrameSequence++);
  mTransport->Write(ByteView(frame.data(), frame.size()));
  return sequence;
}

void ViewSource::StartRecording(const std::string& aPath) {
  std::lock_guard<std::mutex> lock(mMutex);
  if (mRecorder) {
    throw std::logic_error("a recording is already running (" + mRecordingPath + ")");
  }
  mRecorder = std::make_unique<host::RecordingWriter>(aPath);
  mRecordingPath = aPath;
}

RecordingStatus ViewSource::StopRecording() {
  std::lock_guard<std::mutex> lock(mMutex);
  RecordingStatus status;
  status.path = mRecordingPath;
  if (mRecorder) {
    mRecorder->Close();
    status.records = mRecorder->Records();
    status.bytes = mRecorder->Bytes();
    mRecorder.reset();
  }
  return status;
}

RecordingStatus ViewSource::Recording() const {
  std::lock_guard<std::mutex> lock(mMutex);
  RecordingStatus status;
  status.path = mRecordingPath;
  if (mRecorder) {
    status.active = true;
    status.records = mRecorder->Records();
    status.bytes = mRecorder->Bytes();
  }
  return status;
}

void ViewSource::FlushRecording() {
  std::lock_guard<std::mutex> lock(mMutex);
  if (mRecorder) {
    mRecorder->FlushIfDue(host::HostNowUs());
  }
}

std::optional<ReplayPosition> ViewSource::Position() const {
  if (mPlayer == nullptr) {
    return std::nullopt;
  }
  return mPlayer->Position();
}

void ViewSource::SetPaused(bool aPaused) {
  if (mPlayer == nullptr) {
    throw std::logic_error("pause: only a file: replay can pause");
  }
  mPlayer->SetPaused(aPaused);
}

void ViewSource::Seek(double aSeconds) {
  if (mPlayer == nullptr) {
    throw std::logic_error("seek: only a file: replay can seek");
  }
  mPlayer->Seek(aSeconds);
}

}  // namespace bsn::view
