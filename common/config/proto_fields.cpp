#include "common/config/proto_fields.h"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "common/config/config_error.h"

namespace copo {
namespace {

using google::protobuf::Descriptor;
using google::protobuf::FieldDescriptor;
using google::protobuf::Message;

void collect_paths(const Descriptor& type, const std::string& prefix,
                   std::vector<std::string>& out) {
  for (int i = 0; i < type.field_count(); ++i) {
    const FieldDescriptor* f = type.field(i);
    if (f->is_repeated()) continue;
    if (f->cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE)
      collect_paths(*f->message_type(), prefix + f->name() + ".", out);
    else
      out.push_back(prefix + f->name());
  }
}

// The leaf field at `path` below `type`, or null; `sections` receives the message fields on the
// way down.
const FieldDescriptor* find_path(const Descriptor& type, const std::string& path,
                                 std::vector<const FieldDescriptor*>& sections) {
  sections.clear();
  const Descriptor* d = &type;
  size_t start = 0;
  while (true) {
    const size_t dot = path.find('.', start);
    const FieldDescriptor* f = d->FindFieldByName(path.substr(start, dot - start));
    if (!f || f->is_repeated()) return nullptr;
    if (dot == std::string::npos)
      return f->cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE ? nullptr : f;
    if (f->cpp_type() != FieldDescriptor::CPPTYPE_MESSAGE) return nullptr;
    sections.push_back(f);
    d = f->message_type();
    start = dot + 1;
  }
}

template <typename T>
T parse_whole(const std::string& field, const std::string& text) {
  T v{};
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (ec == std::errc::result_out_of_range)
    throw ConfigError(field, "'" + text + "' is out of range for this field");
  if (ec != std::errc() || ptr != end || text.empty())
    throw ConfigError(field, std::string("expected a whole number") +
                                 (std::numeric_limits<T>::is_signed ? "" : " (not negative)") +
                                 ", got '" + text + "'");
  return v;
}

double parse_real(const std::string& field, const std::string& text) {
  char* end = nullptr;
  const double v = text.empty() ? 0.0 : std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || std::isspace(text.front()))
    throw ConfigError(field, "expected a number, got '" + text + "'");
  if (!std::isfinite(v)) throw ConfigError(field, "must be a finite number, got '" + text + "'");
  return v;
}

}  // namespace

std::vector<std::string> field_paths(const Descriptor& type) {
  std::vector<std::string> out;
  collect_paths(type, "", out);
  return out;
}

std::string set_field(Message& root, const std::string& key_value,
                      const std::vector<std::string>& shorthands) {
  const auto eq = key_value.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError(key_value, "a setting is written key=value");
  const std::string key = key_value.substr(0, eq);
  std::string value = key_value.substr(eq + 1);
  const Descriptor& type = *root.GetDescriptor();
  std::vector<const FieldDescriptor*> sections;
  const FieldDescriptor* field = find_path(type, key, sections);
  std::string path = key;
  for (size_t i = 0; !field && i < shorthands.size(); ++i) {
    path = shorthands[i] + key;
    field = find_path(type, path, sections);
  }
  if (!field) {
    std::string known;
    for (const std::string& p : field_paths(type)) known += (known.empty() ? "" : ", ") + p;
    throw ConfigError(key, "unknown setting (settable: " + known + ")");
  }
  Message* msg = &root;
  for (const FieldDescriptor* s : sections) msg = msg->GetReflection()->MutableMessage(msg, s);
  const auto* r = msg->GetReflection();
  switch (field->cpp_type()) {
    case FieldDescriptor::CPPTYPE_INT32:
      r->SetInt32(msg, field, parse_whole<int32_t>(path, value));
      break;
    case FieldDescriptor::CPPTYPE_INT64:
      r->SetInt64(msg, field, parse_whole<int64_t>(path, value));
      break;
    case FieldDescriptor::CPPTYPE_UINT32:
      r->SetUInt32(msg, field, parse_whole<uint32_t>(path, value));
      break;
    case FieldDescriptor::CPPTYPE_UINT64:
      r->SetUInt64(msg, field, parse_whole<uint64_t>(path, value));
      break;
    case FieldDescriptor::CPPTYPE_DOUBLE:
      r->SetDouble(msg, field, parse_real(path, value));
      break;
    case FieldDescriptor::CPPTYPE_FLOAT:
      r->SetFloat(msg, field, static_cast<float>(parse_real(path, value)));
      break;
    case FieldDescriptor::CPPTYPE_BOOL:
      if (value != "true" && value != "false")
        throw ConfigError(path, "expected true or false, got '" + value + "'");
      r->SetBool(msg, field, value == "true");
      break;
    case FieldDescriptor::CPPTYPE_STRING:
      if (value.size() >= 2 && value.front() == '"' && value.back() == '"')
        value = value.substr(1, value.size() - 2);
      r->SetString(msg, field, value);
      break;
    case FieldDescriptor::CPPTYPE_ENUM: {
      const auto* v = field->enum_type()->FindValueByName(value);
      if (!v) throw ConfigError(path, "no value named '" + value + "'");
      r->SetEnum(msg, field, v);
      break;
    }
    case FieldDescriptor::CPPTYPE_MESSAGE:
      throw ConfigError(path, "is a section; set one of its fields");
  }
  return path;
}

}  // namespace copo
