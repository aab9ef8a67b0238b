// BVH writer. The layout is the common one (tabs, one frame per line), so that
// every tool that reads BVH reads ours, including our own strict reader.
//
// Numbers are written like printf's "%.10g" (std::to_chars with 10 significant
// digits, which is locale-independent and fast): 10 digits reproduce every
// value to better than 1e-9 relative, and keep files the size exporters make.

#include <charconv>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "poise/io/bvh.h"

namespace poise {
namespace {

constexpr int kSignificantDigits = 10;

// Above this, rounding to 10 digits can round past the largest double
// (1.797693135e+308 overflows), so such values get the shortest exact form.
constexpr double kRoundingLimit = 1e308;

void AppendNumber(double v, std::string* out) {
  char buffer[32];
  const auto r = std::abs(v) < kRoundingLimit
                     ? std::to_chars(buffer, buffer + sizeof buffer, v, std::chars_format::general,
                                     kSignificantDigits)
                     : std::to_chars(buffer, buffer + sizeof buffer, v);
  out->append(buffer, r.ptr);
}

void AppendVector(const Eigen::Vector3d& v, std::string* out) {
  for (int i = 0; i < 3; ++i) {
    *out += ' ';
    AppendNumber(v[i], out);
  }
}

bool IsValidName(const std::string& name) {
  if (name.empty()) return false;
  for (char c : name) {
    if (c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f' || c == '{' ||
        c == '}') {
      return false;
    }
  }
  return true;
}

// Throws std::invalid_argument unless `doc` can be written so that it reads
// back as the same document.
void Validate(const BvhDocument& doc) {
  if (doc.joints.empty()) {
    throw std::invalid_argument("WriteBvh: expected at least one joint, got 0");
  }
  for (std::size_t j = 0; j < doc.joints.size(); ++j) {
    const BvhJoint& joint = doc.joints[j];
    if (!IsValidName(joint.name)) {
      throw std::invalid_argument(
          "WriteBvh: expected joint names without whitespace or braces, got '" + joint.name +
          "' (joint " + std::to_string(j) + ")");
    }
    if (joint.parent < -1 || joint.parent >= static_cast<int>(j)) {
      throw std::invalid_argument("WriteBvh: expected every parent before its child, got parent " +
                                  std::to_string(joint.parent) + " for joint " + std::to_string(j) +
                                  " '" + joint.name + "'");
    }
    if (!joint.offset.allFinite() || (joint.end_site && !joint.end_site->allFinite())) {
      throw std::invalid_argument("WriteBvh: expected finite OFFSETs, got a NaN or infinity on '" +
                                  joint.name + "'");
    }
    if (joint.channels.size() > 6) {
      throw std::invalid_argument("WriteBvh: expected at most 6 channels per joint, got " +
                                  std::to_string(joint.channels.size()) + " on '" + joint.name +
                                  "'");
    }
  }
  if (!(doc.frame_time > 0)) {
    throw std::invalid_argument("WriteBvh: expected frame_time > 0, got " +
                                std::to_string(doc.frame_time));
  }
  if (doc.frames.empty()) {
    throw std::invalid_argument("WriteBvh: expected at least one frame, got 0");
  }
  const std::size_t channels = doc.ChannelCount();
  for (std::size_t f = 0; f < doc.frames.size(); ++f) {
    if (doc.frames[f].size() != channels) {
      throw std::invalid_argument(
          "WriteBvh: expected " + std::to_string(channels) + " values in every frame, got " +
          std::to_string(doc.frames[f].size()) + " in frame " + std::to_string(f));
    }
    for (std::size_t c = 0; c < channels; ++c) {
      if (!std::isfinite(doc.frames[f][c])) {
        throw std::invalid_argument("WriteBvh: expected finite values, got " +
                                    std::to_string(doc.frames[f][c]) + " in frame " +
                                    std::to_string(f) + ", value " + std::to_string(c));
      }
    }
  }
}

class Writer {
 public:
  explicit Writer(const BvhDocument& doc) : doc_(doc) {
    children_.resize(doc.joints.size());
    for (std::size_t j = 0; j < doc.joints.size(); ++j) {
      if (doc.joints[j].parent >= 0) children_[doc.joints[j].parent].push_back(static_cast<int>(j));
    }
  }

  std::string Write() {
    // Roughly 10 bytes per value; one allocation for typical documents.
    out_.reserve(doc_.frames.size() * doc_.ChannelCount() * 10 + doc_.joints.size() * 96 + 64);
    out_ += "HIERARCHY\n";
    for (std::size_t j = 0; j < doc_.joints.size(); ++j) {
      if (doc_.joints[j].parent < 0) WriteJoint(static_cast<int>(j));
    }
    out_ += "MOTION\nFrames: ";
    out_ += std::to_string(doc_.frames.size());
    out_ += "\nFrame Time: ";
    AppendNumber(doc_.frame_time, &out_);
    out_ += '\n';
    // The file lists joints depth first; a document built in code may store
    // them in another parent-first order, so write each row in file order.
    std::vector<std::size_t> first(doc_.joints.size());
    for (std::size_t j = 0; j < doc_.joints.size(); ++j) {
      first[j] = doc_.FirstChannelOf(static_cast<int>(j));
    }
    for (const std::vector<double>& row : doc_.frames) {
      bool first_value = true;
      for (int j : order_) {
        const std::size_t n = doc_.joints[j].channels.size();
        for (std::size_t c = 0; c < n; ++c) {
          if (!first_value) out_ += ' ';
          first_value = false;
          AppendNumber(row[first[j] + c], &out_);
        }
      }
      out_ += '\n';
    }
    return std::move(out_);
  }

 private:
  // Iterative depth-first walk: a deep chain must not overflow the stack.
  void WriteJoint(int root) {
    struct Item {
      int joint;
      std::size_t next_child;
    };
    std::vector<Item> stack;
    Open(root, 0);
    stack.push_back({root, 0});
    while (!stack.empty()) {
      Item& top = stack.back();
      const std::vector<int>& kids = children_[top.joint];
      const int depth = static_cast<int>(stack.size());
      if (top.next_child < kids.size()) {
        const int child = kids[top.next_child++];
        Open(child, depth);
        stack.push_back({child, 0});
        continue;
      }
      const BvhJoint& joint = doc_.joints[top.joint];
      if (joint.end_site) {
        Indent(depth);
        out_ += "End Site\n";
        Indent(depth);
        out_ += "{\n";
        Indent(depth + 1);
        out_ += "OFFSET";
        AppendVector(*joint.end_site, &out_);
        out_ += '\n';
        Indent(depth);
        out_ += "}\n";
      }
      Indent(depth - 1);
      out_ += "}\n";
      stack.pop_back();
    }
  }

  void Open(int j, int depth) {
    const BvhJoint& joint = doc_.joints[j];
    order_.push_back(j);
    Indent(depth);
    out_ += joint.parent < 0 ? "ROOT " : "JOINT ";
    out_ += joint.name;
    out_ += '\n';
    Indent(depth);
    out_ += "{\n";
    Indent(depth + 1);
    out_ += "OFFSET";
    AppendVector(joint.offset, &out_);
    out_ += '\n';
    Indent(depth + 1);
    out_ += "CHANNELS ";
    out_ += std::to_string(joint.channels.size());
    for (BvhChannel c : joint.channels) {
      out_ += ' ';
      out_ += BvhChannelName(c);
    }
    out_ += '\n';
  }

  void Indent(int depth) { out_.append(static_cast<std::size_t>(depth), '\t'); }

  const BvhDocument& doc_;
  std::vector<std::vector<int>> children_;
  std::vector<int> order_;  // joints in the order they are written
  std::string out_;
};

}  // namespace

std::string WriteBvhText(const BvhDocument& doc) {
  Validate(doc);
  return Writer(doc).Write();
}

void WriteBvh(const BvhDocument& doc, const std::string& path) {
  const std::string text = WriteBvhText(doc);
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) {
    throw std::runtime_error("cannot write " + path + ": cannot open the file");
  }
  const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  const bool closed = std::fclose(f) == 0;
  if (!ok || !closed) {
    throw std::runtime_error("cannot write " + path + ": write failed");
  }
}

}  // namespace poise
