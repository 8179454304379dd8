// Two small parsers written for the wire definition test, independent of fastddsgen and rosidl: one
// for the IDL subset of idl/ (modules, constants, structs; bounded strings and sequences; scoped
// type names) and one for ROS 2 .msg files. Both reduce a field's type to the same description, so
// a .msg file and an IDL struct can be compared field by field.
#pragma once

#include <cctype>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace vpr::idl_testing {

// A field's type in a form both languages map to: "uint32", "float32", "bool", "string",
// "std_msgs/Header", "vpr_msgs/Match"; bounds 0 = unbounded.
struct FieldType {
  std::string base;
  uint64_t string_bound = 0;
  bool sequence = false;
  uint64_t sequence_bound = 0;
  bool operator==(const FieldType& o) const {
    return base == o.base && string_bound == o.string_bound && sequence == o.sequence &&
           sequence_bound == o.sequence_bound;
  }
  std::string Describe() const {
    std::string s = base + (string_bound ? "<=" + std::to_string(string_bound) : "");
    if (sequence) s += "[" + (sequence_bound ? "<=" + std::to_string(sequence_bound) : std::string()) + "]";
    return s;
  }
};

struct Field {
  std::string name;
  FieldType type;
  std::string idl_text;  // IDL only: the type as written, spaces removed ("sequence<string<256>,64>")
};

struct Constant {
  std::string type;  // "uint8"
  std::string value;
};

struct Definitions {
  std::map<std::string, std::vector<Field>> structs;  // "vpr_msgs::msg::Descriptor" (IDL) or "Descriptor" (.msg)
  std::map<std::string, Constant> constants;          // by name
};

inline std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// IDL primitive names -> the common names (ROS 2's .msg spelling).
inline std::string CommonPrimitive(const std::string& idl) {
  if (idl == "boolean") return "bool";
  if (idl == "float") return "float32";
  if (idl == "double") return "float64";
  if (idl == "octet") return "byte";
  return idl;
}

// --- IDL ---------------------------------------------------------------------------------------

class IdlParser {
 public:
  explicit IdlParser(const std::string& text) { Tokenize(text); }

  Definitions Parse() {
    Definitions d;
    std::vector<std::string> modules;
    while (pos_ < tokens_.size()) {
      const std::string t = Next();
      if (t == "module") {
        modules.push_back(Next());
        Expect("{");
      } else if (t == "}") {
        Expect(";");
        if (modules.empty()) throw std::runtime_error("unbalanced '}'");
        modules.pop_back();
      } else if (t == "const") {
        Constant c;
        c.type = CommonPrimitive(Next());
        const std::string name = Next();
        Expect("=");
        c.value = Next();
        Expect(";");
        d.constants[name] = c;
      } else if (t == "struct") {
        std::string name;
        for (const std::string& m : modules) name += m + "::";
        name += Next();
        Expect("{");
        std::vector<Field> fields;
        while (Peek() != "}") fields.push_back(ParseField());
        Expect("}");
        Expect(";");
        d.structs[name] = fields;
      } else {
        throw std::runtime_error("unexpected IDL token '" + t + "'");
      }
    }
    return d;
  }

 private:
  Field ParseField() {
    Field f;
    size_t start = pos_;
    f.type = ParseType();
    for (size_t i = start; i < pos_; ++i) f.idl_text += tokens_[i];
    f.name = Next();
    Expect(";");
    return f;
  }

  FieldType ParseType() {
    FieldType t;
    const std::string head = Next();
    if (head == "sequence") {
      Expect("<");
      const FieldType element = ParseType();
      t = element;
      t.sequence = true;
      if (Peek() == ",") {
        Next();
        t.sequence_bound = std::stoull(Next());
      }
      Expect(">");
      return t;
    }
    if (head == "string") {
      t.base = "string";
      if (Peek() == "<") {
        Next();
        t.string_bound = std::stoull(Next());
        Expect(">");
      }
      return t;
    }
    // A scoped name a::msg::B (the struct's package and name), or a primitive.
    std::string name = head;
    while (Peek() == "::") {
      Next();
      name += "::" + Next();
    }
    const size_t first = name.find("::"), last = name.rfind("::");
    t.base = first == std::string::npos ? CommonPrimitive(name)
                                        : name.substr(0, first) + "/" + name.substr(last + 2);
    return t;
  }

  void Tokenize(const std::string& text) {
    std::string clean;
    for (size_t i = 0; i < text.size(); ++i) {
      if (text.compare(i, 2, "//") == 0 || (text[i] == '#' && (i == 0 || text[i - 1] == '\n'))) {
        while (i < text.size() && text[i] != '\n') ++i;  // comments and preprocessor lines
      } else if (text.compare(i, 2, "/*") == 0) {
        i = text.find("*/", i) + 1;
      } else {
        clean += text[i];
      }
    }
    for (size_t i = 0; i < clean.size();) {
      const char c = clean[i];
      if (std::isspace(static_cast<unsigned char>(c))) {
        ++i;
      } else if (clean.compare(i, 2, "::") == 0) {
        tokens_.push_back("::");
        i += 2;
      } else if (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-') {
        size_t j = i;
        while (j < clean.size() && (std::isalnum(static_cast<unsigned char>(clean[j])) || clean[j] == '_' ||
                                    clean[j] == '-'))
          ++j;
        tokens_.push_back(clean.substr(i, j - i));
        i = j;
      } else {
        tokens_.push_back(std::string(1, c));
        ++i;
      }
    }
  }

  std::string Next() {
    if (pos_ >= tokens_.size()) throw std::runtime_error("unexpected end of IDL");
    return tokens_[pos_++];
  }
  std::string Peek() const { return pos_ < tokens_.size() ? tokens_[pos_] : ""; }
  void Expect(const std::string& t) {
    const std::string got = Next();
    if (got != t) throw std::runtime_error("expected '" + t + "', found '" + got + "'");
  }

  std::vector<std::string> tokens_;
  size_t pos_ = 0;
};

// --- ROS 2 .msg ----------------------------------------------------------------------------------

// `package`: the package the file belongs to (a bare type name is one of its own messages).
inline Definitions ParseMsg(const std::string& text, const std::string& name, const std::string& package) {
  Definitions d;
  std::vector<Field> fields;
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    line = line.substr(0, line.find('#'));
    std::istringstream words(line);
    std::string type, rest;
    if (!(words >> type)) continue;
    std::getline(words, rest);
    rest.erase(0, rest.find_first_not_of(" \t"));
    rest.erase(rest.find_last_not_of(" \t\r") + 1);
    const size_t eq = rest.find('=');
    if (eq != std::string::npos) {  // a constant: TYPE NAME=VALUE
      std::string cname = rest.substr(0, eq), value = rest.substr(eq + 1);
      cname.erase(cname.find_last_not_of(' ') + 1);
      value.erase(0, value.find_first_not_of(' '));
      d.constants[cname] = Constant{type, value};
      continue;
    }
    if (rest.find(' ') != std::string::npos) throw std::runtime_error("field default values are not expected: " + line);
    Field f;
    f.name = rest;
    FieldType& t = f.type;
    const size_t bracket = type.find('[');
    if (bracket != std::string::npos) {
      t.sequence = true;
      const std::string inside = type.substr(bracket + 1, type.size() - bracket - 2);
      if (inside.rfind("<=", 0) == 0) t.sequence_bound = std::stoull(inside.substr(2));
      else if (!inside.empty()) throw std::runtime_error("fixed-size arrays are not expected: " + line);
      type = type.substr(0, bracket);
    }
    const size_t le = type.find("<=");
    if (le != std::string::npos) {
      t.string_bound = std::stoull(type.substr(le + 2));
      type = type.substr(0, le);
    }
    const bool primitive = type.find('/') == std::string::npos && !std::isupper(static_cast<unsigned char>(type[0]));
    t.base = primitive ? type : (type.find('/') == std::string::npos ? package + "/" + type : type);
    fields.push_back(f);
  }
  d.structs[name] = fields;
  return d;
}

}  // namespace vpr::idl_testing
