// SPDX-License-Identifier: MIT
// OscSink: motif events as bare OSC messages (the address space is documented in event_sink.h).
#include <charconv>

#include "motif/stream/event_sink.h"
#include "motif/stream/osc.h"
#include "motif/stream/udp.h"
#include "motif/stream/utf8.h"

namespace motif::stream {

Result<std::unique_ptr<OscSink>> OscSink::Open(const std::string& endpoint, const std::string& prefix) {
  if (prefix.empty() || prefix.front() != '/' || prefix.back() == '/' ||
      prefix.find_first_of(" #*,?[]{}") != std::string::npos) {
    return InvalidArgument("OSC prefix '" + prefix + "' must start with '/', not end with '/', and hold no spaces or OSC pattern characters");
  }
  auto ep = ParseEndpoint(endpoint, "127.0.0.1", false);
  if (!ep.ok()) return ep.error();
  auto sender = UdpSender::Open(*ep);
  if (!sender.ok()) return sender.error();
  // OSC strings must be valid UTF-8 on the wire, whatever bytes the prefix was given as.
  return std::unique_ptr<OscSink>(new OscSink(std::move(sender).value(), ToValidUtf8(prefix)));
}

OscSink::OscSink(std::unique_ptr<UdpSender> sender, std::string prefix)
    : sender_(std::move(sender)),
      onset_address_(prefix + "/onset"),
      instance_address_(prefix + "/instance"),
      groups_address_(prefix + "/groups"),
      retract_address_(prefix + "/retract") {
  packet_.reserve(256);
  label_.reserve(32);
  group_onsets_.reserve(64);
}

OscSink::~OscSink() = default;

std::int64_t OscSink::send_errors() const { return sender_->errors(); }

void OscSink::OnEvent(const MotifEvent& e, double fps) {
  const auto sec = [fps](FrameId f) { return static_cast<float>(static_cast<double>(f) / fps); };
  const float t = static_cast<float>(e.t);
  const auto i32 = [](std::int64_t v) { return static_cast<std::int32_t>(v); };
  label_.assign("motif-");
  char num[16];
  const auto r = std::to_chars(num, num + sizeof num, e.group);
  label_.append(num, r.ptr);
  packet_.clear();
  osc::Writer w(&packet_);
  switch (e.type) {
    case MotifEvent::Type::kOnset: {
      int occurrences = 0;
      if (e.group >= 0) {
        const auto g = static_cast<std::size_t>(e.group);
        if (g >= group_onsets_.size()) group_onsets_.resize(g + 1, 0);  // once per new group
        occurrences = ++group_onsets_[g];
      }
      w.BeginMessage(onset_address_)
          .Int(e.group)
          .String(label_)
          .Float(e.score)
          .Float(t)
          .Float(sec(e.match_end - e.match_start))
          .Int(occurrences)
          .Int(i32(e.frame))
          .Int(e.cycle)
          .Int(e.new_group ? 1 : 0)
          .EndMessage();
      break;
    }
    case MotifEvent::Type::kInstance:
      w.BeginMessage(instance_address_)
          .Int(e.group)
          .String(label_)
          .Float(t)
          .Float(sec(e.start))
          .Float(sec(e.end))
          .Float(sec(e.match_start))
          .Float(sec(e.match_end))
          .Int(i32(e.instance))
          .Int(e.cycle)
          .Int(i32(e.frame))
          .Float(e.score)
          .Float(e.distance)
          .EndMessage();
      break;
    case MotifEvent::Type::kRetracted:
      w.BeginMessage(retract_address_).Int(e.group).Int(i32(e.instance)).Float(t).Int(i32(e.frame)).EndMessage();
      break;
    case MotifEvent::Type::kGroupsUpdated:
      w.BeginMessage(groups_address_).Int(e.group).Float(t).Int(e.changed).Int(i32(e.frame)).EndMessage();
      break;
  }
  if (sender_->Send(packet_)) ++sent_;
}

}  // namespace motif::stream
