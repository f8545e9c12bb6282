#include "gaitspace/motion/bvh_writer.h"

#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <fstream>

namespace gaitspace::motion {

namespace {

void AppendNumber(std::string* out, double v) {
  char buf[32];
  if (v == 0.0) v = 0.0;  // no "-0"
  auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 12);
  (void)ec;
  out->append(buf, ptr);
}

void Indent(std::string* out, int depth) { out->append(static_cast<size_t>(depth), '\t'); }

}  // namespace

std::string FormatBvh(const BvhDocument& doc) {
  const Skeleton& sk = doc.skeleton;
  std::string out = "HIERARCHY\n";
  std::vector<int> open;  // stack of joints whose braces are open
  auto close_until = [&](int parent) {
    while (!open.empty() && open.back() != parent) {
      open.pop_back();
      Indent(&out, static_cast<int>(open.size()));
      out += "}\n";
    }
  };
  for (int i = 0; i < sk.num_joints(); ++i) {
    const Joint& j = sk.joint(i);
    close_until(j.parent);
    const int depth = static_cast<int>(open.size());
    Indent(&out, depth);
    if (j.end_site) {
      out += "End Site\n";
    } else {
      out += j.parent < 0 ? "ROOT " : "JOINT ";
      out += j.name;
      out += '\n';
    }
    Indent(&out, depth);
    out += "{\n";
    Indent(&out, depth + 1);
    out += "OFFSET";
    for (int k = 0; k < 3; ++k) {
      out += ' ';
      AppendNumber(&out, j.offset[k]);
    }
    out += '\n';
    if (j.end_site) {
      Indent(&out, depth);
      out += "}\n";
      continue;
    }
    Indent(&out, depth + 1);
    out += "CHANNELS " + std::to_string(j.channels.size());
    for (Channel c : j.channels) {
      out += ' ';
      out += ChannelName(c);
    }
    out += '\n';
    open.push_back(i);
  }
  close_until(-1);

  const Clip& clip = doc.clip;
  out += "MOTION\nFrames: " + std::to_string(clip.num_frames) + "\nFrame Time: ";
  {
    // Shortest exact form: the frame time never passes through a unit change.
    char buf[32];
    auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, clip.frame_time);
    (void)ec;
    out.append(buf, ptr);
    out += '\n';
  }
  out.reserve(out.size() + static_cast<size_t>(clip.num_frames) * static_cast<size_t>(clip.num_channels) * 10);
  for (int f = 0; f < clip.num_frames; ++f) {
    for (int c = 0; c < clip.num_channels; ++c) {
      if (c > 0) out += ' ';
      AppendNumber(&out, clip.at(f, c));
    }
    out += '\n';
  }
  return out;
}

Status WriteBvhFile(const std::string& path, const BvhDocument& doc) {
  return base::WriteTextFile(path, FormatBvh(doc));
}

}  // namespace gaitspace::motion
