// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "motif/motif/motif_event.h"
#include "motif/util/result.h"

namespace motif::stream {

class UdpSender;

// One event as a JSON object on one line (no newline), the format of `motif mine --events` and
// `motif listen --jsonl`: type, frame, t (= frame / fps, s), group, then per type
//   onset:    start, end, match_start, match_end, cycle, new_group
//   instance: start, end, match_start, match_end, instance, cycle
//   groups:   groups, changed
// Appends to *out (no allocation once *out has grown).
void AppendEventJson(const MotifEvent& event, double fps, std::string* out);
std::string EventToJson(const MotifEvent& event, double fps);

// Receives the detector's events in stream order. The live runner calls every sink on its
// detector thread, so a sink needs no locking unless it shares state with other threads; a
// sink must not block for long (it delays the next frame). `fps` is the detector's frame rate.
class EventSink {
 public:
  virtual ~EventSink() = default;
  virtual void OnEvent(const MotifEvent& event, double fps) = 0;
  virtual void Flush() {}
};

// Calls a function per event (on the caller's thread of OnEvent, i.e. the detector thread).
class CallbackSink final : public EventSink {
 public:
  using Callback = std::function<void(const MotifEvent& event, double fps)>;
  explicit CallbackSink(Callback callback) : callback_(std::move(callback)) {}
  void OnEvent(const MotifEvent& event, double fps) override { callback_(event, fps); }

 private:
  Callback callback_;
};

// JSON lines (AppendEventJson + '\n'), flushed after every event so a reader sees each event
// the moment it fires. Write errors are counted, not fatal (the live run goes on).
class JsonLinesSink final : public EventSink {
 public:
  // "-" = stdout; otherwise the file is created (truncated). Error: cannot open.
  static Result<std::unique_ptr<JsonLinesSink>> Open(const std::string& path);
  ~JsonLinesSink() override;
  void OnEvent(const MotifEvent& event, double fps) override;
  void Flush() override;
  std::int64_t lines() const { return lines_; }
  std::int64_t write_errors() const { return write_errors_; }

 private:
  JsonLinesSink(std::FILE* file, bool owned) : file_(file), owned_(owned) {}
  std::FILE* file_;
  bool owned_;
  std::string line_;
  std::int64_t lines_ = 0;
  std::int64_t write_errors_ = 0;
};

// OSC out, one bare message per event (no bundles: TouchDesigner's OSC In DAT and Max's
// udpreceive + route dispatch plain messages), argument types i, f and s only, times in seconds
// (float) from the stream start, group ids as int. Under `prefix` (default "/motif"):
//   /motif/onset    ,isfffiiii  group label score t duration occurrences frame cycle new_group
//   /motif/instance ,isfffffiii group label t start_t end_t match_start_t match_end_t
//                               instance cycle frame
//   /motif/groups   ,ifii       groups t changed frame
// label = "motif-<group>"; score = 1 (matches are not graded yet); duration = length of the
// earlier occurrence (the expected length of the move now playing); occurrences = onsets of
// this group so far in the run, this one included; new_group = 1 on a motif's first
// recurrence. Send errors are counted, not fatal.
class OscSink final : public EventSink {
 public:
  // "HOST:PORT" (see ParseEndpoint). Errors: bad address, cannot resolve, cannot open a socket.
  static Result<std::unique_ptr<OscSink>> Open(const std::string& endpoint,
                                               const std::string& prefix = "/motif");
  ~OscSink() override;
  void OnEvent(const MotifEvent& event, double fps) override;
  std::int64_t sent() const { return sent_; }
  std::int64_t send_errors() const;

 private:
  OscSink(std::unique_ptr<UdpSender> sender, std::string prefix);
  std::unique_ptr<UdpSender> sender_;
  std::string onset_address_, instance_address_, groups_address_, retract_address_;
  std::vector<std::uint8_t> packet_;
  std::vector<int> group_onsets_;  // per group id: onsets so far
  std::string label_;
  std::int64_t sent_ = 0;
};

}  // namespace motif::stream
