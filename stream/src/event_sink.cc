// SPDX-License-Identifier: MIT
#include "motif/stream/event_sink.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <system_error>

namespace motif::stream {
namespace {

void AppendInt(std::int64_t v, std::string* out) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out->append(buf, r.ptr);
}

// Shortest round-trip form, as nlohmann::json prints doubles (so `motif mine --events` output
// is unchanged): integral values keep a ".0", non-finite values become null.
void AppendDouble(double v, std::string* out) {
  if (!std::isfinite(v)) {
    out->append("null");
    return;
  }
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out->append(buf, r.ptr);
  bool has_mark = false;
  for (const char* p = buf; p != r.ptr; ++p) has_mark |= (*p == '.' || *p == 'e');
  if (!has_mark) out->append(".0");
}

void Key(const char* key, std::string* out) {
  out->push_back(',');
  out->push_back('"');
  out->append(key);
  out->append("\":");
}

}  // namespace

void AppendEventJson(const MotifEvent& e, [[maybe_unused]] double fps, std::string* out) {
  out->append("{\"type\":\"");
  out->append(ToString(e.type));
  out->push_back('"');
  Key("frame", out);
  AppendInt(e.frame, out);
  Key("t", out);
  AppendDouble(e.t, out);
  Key("group", out);
  AppendInt(e.group, out);
  if (e.type == MotifEvent::Type::kGroupsUpdated) {
    Key("groups", out);
    AppendInt(e.group, out);
    Key("changed", out);
    AppendInt(e.changed, out);
    out->push_back('}');
    return;
  }
  Key("start", out);
  AppendInt(e.start, out);
  Key("end", out);
  AppendInt(e.end, out);
  Key("match_start", out);
  AppendInt(e.match_start, out);
  Key("match_end", out);
  AppendInt(e.match_end, out);
  if (e.type == MotifEvent::Type::kInstance || e.type == MotifEvent::Type::kRetracted) {
    Key("instance", out);
    AppendInt(e.instance, out);
  }
  Key("cycle", out);
  AppendInt(e.cycle, out);
  if (e.type != MotifEvent::Type::kRetracted) {
    Key("score", out);
    AppendDouble(static_cast<double>(e.score), out);
    Key("distance", out);
    AppendDouble(static_cast<double>(e.distance), out);
  }
  if (e.type == MotifEvent::Type::kOnset) {
    Key("new_group", out);
    out->append(e.new_group ? "true" : "false");
  }
  out->push_back('}');
}

std::string EventToJson(const MotifEvent& event, double fps) {
  std::string out;
  AppendEventJson(event, fps, &out);
  return out;
}

Result<std::unique_ptr<JsonLinesSink>> JsonLinesSink::Open(const std::string& path) {
  if (path == "-") return std::unique_ptr<JsonLinesSink>(new JsonLinesSink(stdout, false));
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) {
    return Error{ErrorCode::kIo, std::string("cannot open for writing: ") + std::strerror(errno), path, 0};
  }
  return std::unique_ptr<JsonLinesSink>(new JsonLinesSink(f, true));
}

JsonLinesSink::~JsonLinesSink() {
  if (owned_) {
    std::fclose(file_);
  } else {
    std::fflush(file_);
  }
}

void JsonLinesSink::OnEvent(const MotifEvent& event, double fps) {
  line_.clear();
  AppendEventJson(event, fps, &line_);
  line_.push_back('\n');
  if (std::fwrite(line_.data(), 1, line_.size(), file_) != line_.size() || std::fflush(file_) != 0) {
    ++write_errors_;
    std::clearerr(file_);
    return;
  }
  ++lines_;
}

void JsonLinesSink::Flush() {
  if (std::fflush(file_) != 0) ++write_errors_;
}

}  // namespace motif::stream
