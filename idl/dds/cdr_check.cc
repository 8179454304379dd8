#include "dds/cdr_check.h"

#include <cstring>

namespace vpr::dds {

namespace {

// Bytes of a scalar; CDR aligns it to its size, counted from the end of the encapsulation header.
size_t SizeOf(WireKind kind) {
  switch (kind) {
    case WireKind::kBool:
    case WireKind::kUint8:
      return 1;
    case WireKind::kUint16:
      return 2;
    case WireKind::kUint32:
    case WireKind::kInt32:
    case WireKind::kFloat32:
    case WireKind::kString:  // its length
      return 4;
    case WireKind::kUint64:
    case WireKind::kInt64:
      return 8;
    case WireKind::kStruct:
      return 0;
  }
  return 0;
}

class Walker {
 public:
  Walker(const uint8_t* body, size_t length, bool little_endian)
      : body_(body), length_(length), little_endian_(little_endian) {}

  size_t position() const { return pos_; }
  size_t remaining() const { return length_ - pos_; }
  bool short_read() const { return short_; }
  const std::string& error() const { return error_; }

  bool Struct(const WireStruct& s) {
    for (const WireField& f : s.fields)
      if (!Field(f)) return false;
    return true;
  }

  bool Field(const WireField& f) {
    if (!f.sequence) return Within(f.name, Value(f.type));
    uint32_t count = 0;
    if (!Within(f.name, U32(&count))) return false;
    if (f.sequence_bound != 0 && count > f.sequence_bound)
      return Fail(f.name, std::to_string(count) + " entries, over the bound of " + std::to_string(f.sequence_bound));
    if (f.type.kind != WireKind::kString && f.type.kind != WireKind::kStruct) {
      // Scalars: one aligned block, skipped at once.
      const size_t size = SizeOf(f.type.kind);
      if (count > 0 && !Align(size)) return Short(f.name, "");
      if (static_cast<uint64_t>(count) * size > remaining())
        return Short(f.name, std::to_string(count) + " entries of " + std::to_string(size) + " bytes, " +
                                 std::to_string(remaining()) + " bytes left in the sample");
      pos_ += static_cast<size_t>(count) * size;
      return true;
    }
    for (uint32_t i = 0; i < count; ++i)
      if (!Within(f.name + "[" + std::to_string(i) + "]", Value(f.type))) return false;
    return true;
  }

  bool U32(uint32_t* v) {
    if (!Align(4) || remaining() < 4) return Short("", "");
    uint8_t b[4];
    std::memcpy(b, body_ + pos_, 4);
    *v = little_endian_ ? (uint32_t{b[0]} | uint32_t{b[1]} << 8 | uint32_t{b[2]} << 16 | uint32_t{b[3]} << 24)
                        : (uint32_t{b[3]} | uint32_t{b[2]} << 8 | uint32_t{b[1]} << 16 | uint32_t{b[0]} << 24);
    pos_ += 4;
    return true;
  }

 private:
  bool Value(const WireType& t) {
    if (t.kind == WireKind::kStruct) return Struct(*t.nested);
    if (t.kind == WireKind::kString) {
      uint32_t length = 0;
      if (!U32(&length)) return false;
      if (length > remaining())
        return Short("", "a string of " + std::to_string(length) + " bytes, " + std::to_string(remaining()) +
                             " bytes left in the sample");
      // The length counts the terminating NUL, when there is one.
      const uint32_t content = length > 0 && body_[pos_ + length - 1] == 0 ? length - 1 : length;
      if (t.bound != 0 && content > t.bound)
        return Fail("", std::to_string(content) + " bytes, over the bound of " + std::to_string(t.bound));
      pos_ += length;
      return true;
    }
    const size_t size = SizeOf(t.kind);
    if (!Align(size) || remaining() < size) return Short("", "");
    pos_ += size;
    return true;
  }

  bool Align(size_t size) {
    const size_t pad = (size - pos_ % size) % size;
    if (pad > remaining()) return false;
    pos_ += pad;
    return true;
  }

  // Adds the field's name to a failure of `ok == false` (innermost first: "matches[3].metadata").
  bool Within(const std::string& name, bool ok) {
    if (ok || name.empty()) return ok;
    path_ = path_.empty() ? name : name + "." + path_;
    return false;
  }
  bool Fail(const std::string& name, const std::string& what) {
    error_ = what;
    if (!name.empty()) path_ = name;
    return false;
  }
  bool Short(const std::string& name, const std::string& what) {
    short_ = true;
    return Fail(name, what.empty() ? "the sample ends inside it" : what);
  }

 public:
  std::string Reason() const { return "field '" + path_ + "': " + error_; }

 private:
  const uint8_t* body_;
  size_t length_;
  bool little_endian_;
  size_t pos_ = 0;
  bool short_ = false;
  std::string error_;
  std::string path_;
};

CdrCheck Refused(std::string reason, const CdrCheck& so_far) {
  CdrCheck c = so_far;
  c.outcome = CdrCheck::Outcome::kRefused;
  c.reason = std::move(reason);
  return c;
}

}  // namespace

CdrCheck CheckCdr(const WireStruct& layout, const uint8_t* data, size_t length, uint32_t reader_version) {
  CdrCheck c;
  if (length < 4) return Refused("the sample has no CDR encapsulation header (" + std::to_string(length) + " bytes)", c);
  // Representation identifier: 0x0000 CDR big endian, 0x0001 CDR little endian (XCDR1, final types).
  if (data[0] != 0 || data[1] > 1)
    return Refused("unsupported CDR representation " + std::to_string(data[0] << 8 | data[1]) +
                       " (only plain CDR, 0 = big and 1 = little endian, is read)",
                   c);
  Walker w(data + 4, length - 4, data[1] == 1);
  const bool versioned = !layout.fields.empty() && layout.fields.front().name == "wire_version";
  for (size_t i = 0; i < layout.fields.size(); ++i) {
    const WireField& f = layout.fields[i];
    const size_t left = w.remaining();
    bool ok = false;
    if (versioned && i == 0) {
      ok = w.U32(&c.wire_version);
    } else {
      ok = w.Field(f);
    }
    if (ok) {
      c.fields = i + 1;
      c.valid_bytes = w.position();
      continue;
    }
    // Nothing left but padding (fewer than 4 bytes): the sample ends before this field.
    const bool ends_here = w.short_read() && left < 4;
    if (!ends_here) return Refused(w.Reason(), c);
    if (i == 0) return Refused("the sample is empty (no wire_version)", c);
    if (versioned && c.wire_version < reader_version) {
      c.outcome = CdrCheck::Outcome::kOlder;
      return c;
    }
    return Refused("the sample ends before field '" + f.name + "'" +
                       (versioned ? " although its wire_version " + std::to_string(c.wire_version) +
                                        " is not older than this reader's " + std::to_string(reader_version)
                                  : ""),
                   c);
  }
  // A newer writer appends fields; anything else beyond padding does not belong to this layout.
  const size_t trailing = w.remaining();
  if (trailing > 3 && !(versioned && c.wire_version > reader_version))
    return Refused(std::to_string(trailing) + " bytes after the last field of a " +
                       (versioned ? "version-" + std::to_string(c.wire_version) + " " : "") + layout.name + " sample",
                   c);
  c.outcome = CdrCheck::Outcome::kWhole;
  return c;
}

}  // namespace vpr::dds
