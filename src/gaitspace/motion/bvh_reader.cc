#include "gaitspace/motion/bvh_reader.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>

namespace gaitspace::motion {

namespace {

bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; }
bool IsBlank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

// Shows a token in an error message; binary garbage becomes '?' and long tokens are cut.
std::string Printable(std::string_view token) {
  std::string out;
  for (char c : token.substr(0, 24)) out += (c >= 32 && c < 127) ? c : '?';
  if (token.size() > 24) out += "...";
  return out;
}

// Parses a whole token as a finite double ('+' prefix allowed).
bool ParseDouble(std::string_view token, double* value) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  const char* end = token.data() + token.size();
  auto [ptr, ec] = std::from_chars(token.data(), end, *value);
  return ec == std::errc() && ptr == end;
}

// A forward-only scanner over the text that knows the current line number.
class Scanner {
 public:
  Scanner(std::string_view text, std::string_view name)
      : p_(text.data()), end_(text.data() + text.size()), name_(name) {}

  // Next whitespace-delimited token, or empty at end of input.
  std::string_view Token() {
    SkipSpace();
    const char* start = p_;
    while (p_ < end_ && !IsSpace(*p_)) ++p_;
    return {start, static_cast<size_t>(p_ - start)};
  }

  // The rest of the current line with surrounding blanks removed; consumes the newline.
  std::string_view RestOfLine() {
    while (p_ < end_ && IsBlank(*p_)) ++p_;
    const char* start = p_;
    while (p_ < end_ && *p_ != '\n') ++p_;
    const char* stop = p_;
    while (stop > start && IsBlank(stop[-1])) --stop;
    if (p_ < end_) {
      ++p_;
      ++line_;
    }
    return {start, static_cast<size_t>(stop - start)};
  }

  // Like RestOfLine() but without consuming anything when the line is empty.
  bool AtEndOfLine() {
    while (p_ < end_ && IsBlank(*p_)) ++p_;
    return p_ >= end_ || *p_ == '\n';
  }

  bool AtEnd() const { return p_ >= end_; }
  int line() const { return line_; }
  const char* pos() const { return p_; }
  size_t remaining() const { return static_cast<size_t>(end_ - p_); }
  const char* end() const { return end_; }
  void Advance(const char* p, int lines) {
    p_ = p;
    line_ += lines;
  }

  Error Fail(const std::string& what) const { return FailAt(line_, what); }
  Error FailAt(int line, const std::string& what) const {
    return Error{std::string(name_) + ":" + std::to_string(line) + ": " + what};
  }

 private:
  void SkipSpace() {
    while (p_ < end_ && IsSpace(*p_)) {
      if (*p_ == '\n') ++line_;
      ++p_;
    }
  }

  const char* p_;
  const char* end_;
  std::string_view name_;
  int line_ = 1;
};

// Reads "x y z" after OFFSET.
Status ReadVector(Scanner& s, Eigen::Vector3d* v) {
  for (int k = 0; k < 3; ++k) {
    const std::string_view t = s.Token();
    if (t.empty()) return s.Fail("unexpected end of file in OFFSET");
    if (!ParseDouble(t, &(*v)[k])) return s.Fail("OFFSET value '" + Printable(t) + "' is not a number");
    if (!std::isfinite((*v)[k])) return s.Fail("OFFSET value '" + Printable(t) + "' is not finite");
  }
  return Status::Ok();
}

Status Expect(Scanner& s, std::string_view keyword) {
  const std::string_view t = s.Token();
  if (t == keyword) return Status::Ok();
  if (t.empty()) return s.Fail("unexpected end of file, expected '" + std::string(keyword) + "'");
  return s.Fail("expected '" + std::string(keyword) + "', found '" + Printable(t) + "'");
}

// Parses "{ OFFSET x y z CHANNELS n ..." of a ROOT or JOINT whose name has been read.
Status ReadJointHeader(Scanner& s, Joint* joint) {
  if (Status st = Expect(s, "{"); !st) return st;
  if (Status st = Expect(s, "OFFSET"); !st) return st;
  if (Status st = ReadVector(s, &joint->offset); !st) return st;
  if (Status st = Expect(s, "CHANNELS"); !st) return st;
  const std::string_view count_token = s.Token();
  int count = -1;
  auto [ptr, ec] = std::from_chars(count_token.data(), count_token.data() + count_token.size(), count);
  if (ec != std::errc() || ptr != count_token.data() + count_token.size() || count < 0 || count > 6) {
    return s.Fail("CHANNELS count '" + Printable(count_token) + "' is not a number from 0 to 6");
  }
  for (int k = 0; k < count; ++k) {
    const std::string_view t = s.Token();
    Channel c;
    if (!ParseChannelName(t, &c)) {
      if (t.empty()) return s.Fail("unexpected end of file in CHANNELS");
      return s.Fail("unknown channel '" + Printable(t) + "' (joint '" + joint->name + "')");
    }
    joint->channels.push_back(c);
  }
  return Status::Ok();
}

Status ParseHierarchy(Scanner& s, std::vector<Joint>* joints) {
  const std::string_view first = s.Token();
  if (first != "HIERARCHY") {
    if (first.empty()) return s.Fail("empty file, expected 'HIERARCHY'");
    return s.Fail("not a BVH file: expected 'HIERARCHY', found '" + Printable(first) + "'");
  }
  std::vector<int> open;  // stack of open joint indices
  for (;;) {
    const int line = s.line();
    const std::string_view t = s.Token();
    if (t.empty()) {
      return s.Fail(open.empty() ? "unexpected end of file: no MOTION section"
                                 : "unexpected end of file: unbalanced braces in HIERARCHY");
    }
    if (t == "ROOT" || t == "JOINT") {
      if (t == "ROOT" && !open.empty()) return s.Fail("ROOT inside another joint (missing '}')");
      if (t == "JOINT" && open.empty()) return s.Fail("JOINT outside any ROOT (unbalanced braces)");
      if (static_cast<int>(joints->size()) >= kMaxBvhJoints) {
        return s.Fail("more than " + std::to_string(kMaxBvhJoints) + " joints");
      }
      Joint joint;
      joint.name = std::string(s.RestOfLine());
      if (joint.name.empty()) return s.FailAt(line, std::string(t) + " without a name");
      joint.parent = open.empty() ? -1 : open.back();
      if (Status st = ReadJointHeader(s, &joint); !st) return st;
      open.push_back(static_cast<int>(joints->size()));
      joints->push_back(std::move(joint));
    } else if (t == "End") {
      if (open.empty()) return s.Fail("End Site outside any joint");
      if (Status st = Expect(s, "Site"); !st) return st;
      if (Status st = Expect(s, "{"); !st) return st;
      Joint site;
      site.end_site = true;
      site.parent = open.back();
      site.name = (*joints)[static_cast<size_t>(open.back())].name + "_End";
      if (Status st = Expect(s, "OFFSET"); !st) return st;
      if (Status st = ReadVector(s, &site.offset); !st) return st;
      if (Status st = Expect(s, "}"); !st) return st;
      if (static_cast<int>(joints->size()) >= kMaxBvhJoints) {
        return s.Fail("more than " + std::to_string(kMaxBvhJoints) + " joints");
      }
      joints->push_back(std::move(site));
    } else if (t == "}") {
      if (open.empty()) return s.Fail("unbalanced braces: '}' without an open joint");
      open.pop_back();
    } else if (t == "MOTION") {
      if (!open.empty()) {
        return s.Fail("unbalanced braces: " + std::to_string(open.size()) + " joint(s) not closed before MOTION");
      }
      if (joints->empty()) return s.Fail("empty HIERARCHY");
      return Status::Ok();
    } else {
      return s.Fail("unexpected '" + Printable(t) + "' in HIERARCHY");
    }
  }
}

Status ParseMotion(Scanner& s, Clip* clip) {
  if (Status st = Expect(s, "Frames:"); !st) return st;
  const std::string_view frames_token = s.Token();
  long long frames = -1;
  auto [fp, fec] = std::from_chars(frames_token.data(), frames_token.data() + frames_token.size(), frames);
  if (fec != std::errc() || fp != frames_token.data() + frames_token.size() || frames < 0) {
    return s.Fail("Frames: '" + Printable(frames_token) + "' is not a non-negative whole number");
  }
  if (Status st = Expect(s, "Frame"); !st) return st;
  if (Status st = Expect(s, "Time:"); !st) return st;
  const std::string_view time_token = s.Token();
  double frame_time = 0.0;
  if (!ParseDouble(time_token, &frame_time) || !std::isfinite(frame_time)) {
    return s.Fail("Frame Time '" + Printable(time_token) + "' is not a number");
  }
  if (frame_time <= 0.0) return s.Fail("Frame Time must be positive, found " + std::string(time_token));
  if (!s.AtEndOfLine()) return s.Fail("unexpected text after Frame Time");
  s.RestOfLine();

  const long long nch = clip->num_channels;
  // Every value takes at least two bytes ("0 "), so a larger count cannot be in the file.
  if (nch == 0 && frames > 0) return s.Fail("the skeleton has no channels but MOTION has frames");
  if (frames > 0 && (frames > std::numeric_limits<int>::max() ||
                     frames * nch * 2 - 1 > static_cast<long long>(s.remaining()))) {
    return s.Fail("Frames: " + std::to_string(frames) + " is more than the rest of the file can hold");
  }
  clip->frame_time = frame_time;
  clip->num_frames = static_cast<int>(frames);
  clip->values.resize(static_cast<size_t>(frames * nch));

  // Rows, one per line; blank lines are skipped.
  const char* p = s.pos();
  const char* end = s.end();
  int line = s.line();
  long long row = 0;
  double* out = clip->values.data();
  while (p < end) {
    while (p < end && IsBlank(*p)) ++p;
    if (p < end && *p == '\n') {
      ++p;
      ++line;
      continue;
    }
    if (p >= end) break;
    if (row >= frames) return s.FailAt(line, "more rows than Frames: " + std::to_string(frames));
    long long count = 0;
    while (p < end && *p != '\n') {
      const char* start = p;
      if (*p == '+') ++p;
      double v;
      auto [ptr, ec] = std::from_chars(p, end, v);
      const char* stop = ptr;
      if (ec != std::errc() || (stop < end && !IsSpace(*stop))) {
        const char* tok_end = start;
        while (tok_end < end && !IsSpace(*tok_end)) ++tok_end;
        if (ec == std::errc::result_out_of_range) {
          return s.FailAt(line, "value '" + Printable({start, static_cast<size_t>(tok_end - start)}) + "' is out of range");
        }
        return s.FailAt(line, "value '" + Printable({start, static_cast<size_t>(tok_end - start)}) + "' is not a number");
      }
      if (!std::isfinite(v)) {
        return s.FailAt(line, "value '" + Printable({start, static_cast<size_t>(stop - start)}) + "' is not finite");
      }
      if (count < nch) out[row * nch + count] = v;
      ++count;
      p = stop;
      while (p < end && IsBlank(*p)) ++p;
    }
    if (count != nch) {
      return s.FailAt(line, "row has " + std::to_string(count) + " values, expected " + std::to_string(nch));
    }
    ++row;
  }
  if (row != frames) {
    return s.FailAt(line, "Frames: " + std::to_string(frames) + " declared but the file has " +
                              std::to_string(row) + " rows (truncated?)");
  }
  s.Advance(p, line - s.line());
  return Status::Ok();
}

}  // namespace

Expected<BvhDocument> ParseBvh(std::string_view text, std::string_view source_name) {
  Scanner s(text, source_name);
  std::vector<Joint> joints;
  if (Status st = ParseHierarchy(s, &joints); !st) return Error{st.error()};
  const int motion_line = s.line();
  Expected<Skeleton> skeleton = Skeleton::Create(std::move(joints));
  if (!skeleton) return s.FailAt(motion_line, skeleton.error());
  BvhDocument doc;
  doc.skeleton = std::move(skeleton).value();
  doc.clip.num_channels = doc.skeleton.num_channels();
  if (Status st = ParseMotion(s, &doc.clip); !st) return Error{st.error()};
  return doc;
}

Expected<BvhDocument> ReadBvhFile(const std::string& path) {
  Expected<std::string> text = base::ReadTextFile(path, kMaxBvhFileBytes);
  if (!text) return std::move(text).take_error();
  return ParseBvh(*text, path);
}

}  // namespace gaitspace::motion
