// JSON -> tinygltf::Value (the other way is curvify::value_to_json, lib/scene), and the rule that
// keeps extras and extensions verbatim.
//
// tinygltf::Value cannot hold everything JSON can: it drops nulls and empty objects or
// arrays and narrows integers to int. tinygltf keeps the original text of every extras and
// extensions object when asked (SetStoreOriginalJSONForExtrasAndExtensions), so the writer
// emits that text whenever the value still equals what was read from it, and the value
// itself only where code changed it.
#include "io_internal.h"

namespace curvify::io {

using nlohmann::json;

tinygltf::Value json_to_value(const json& j) {
  switch (j.type()) {
    case json::value_t::object: {
      tinygltf::Value::Object o;
      for (auto it = j.begin(); it != j.end(); ++it) {
        auto e = json_to_value(it.value());
        if (e.Type() != tinygltf::NULL_TYPE) o.emplace(it.key(), std::move(e));
      }
      return o.empty() ? tinygltf::Value() : tinygltf::Value(std::move(o));
    }
    case json::value_t::array: {
      tinygltf::Value::Array a;
      for (const auto& x : j) {
        auto e = json_to_value(x);
        if (e.Type() != tinygltf::NULL_TYPE) a.push_back(std::move(e));
      }
      return a.empty() ? tinygltf::Value() : tinygltf::Value(std::move(a));
    }
    case json::value_t::string:
      return tinygltf::Value(j.get<std::string>());
    case json::value_t::boolean:
      return tinygltf::Value(j.get<bool>());
    case json::value_t::number_integer:
    case json::value_t::number_unsigned:
      return tinygltf::Value(static_cast<int>(j.get<std::int64_t>()));
    case json::value_t::number_float:
      return tinygltf::Value(j.get<double>());
    default:
      return tinygltf::Value();
  }
}

namespace {

// The length of the UTF-8 sequence at s[i] (RFC 3629: no overlong forms, no surrogates,
// nothing above U+10FFFF), or 0 when it is not one.
std::size_t utf8_sequence(std::string_view s, std::size_t i) {
  const auto b = [&](std::size_t k) { return std::uint8_t(s[k]); };
  const auto cont = [&](std::size_t k) { return k < s.size() && (b(k) & 0xC0) == 0x80; };
  const std::uint8_t c = b(i);
  if (c < 0x80) return 1;
  if (c >= 0xC2 && c <= 0xDF) return cont(i + 1) ? 2 : 0;
  if (c >= 0xE0 && c <= 0xEF) {
    if (!cont(i + 1) || !cont(i + 2)) return 0;
    if (c == 0xE0 && b(i + 1) < 0xA0) return 0;   // overlong
    if (c == 0xED && b(i + 1) >= 0xA0) return 0;  // surrogate
    return 3;
  }
  if (c >= 0xF0 && c <= 0xF4) {
    if (!cont(i + 1) || !cont(i + 2) || !cont(i + 3)) return 0;
    if (c == 0xF0 && b(i + 1) < 0x90) return 0;   // overlong
    if (c == 0xF4 && b(i + 1) >= 0x90) return 0;  // above U+10FFFF
    return 4;
  }
  return 0;
}

}  // namespace

std::string to_utf8(std::string_view text) {
  bool valid = true;
  for (std::size_t i = 0; i < text.size() && valid;) {
    const std::size_t n = utf8_sequence(text, i);
    valid = n > 0;
    i += n;
  }
  if (valid) return std::string(text);
  std::string out;
  out.reserve(text.size() * 2);
  for (const char ch : text) {
    const auto c = std::uint8_t(ch);
    if (c < 0x80) {
      out.push_back(ch);
    } else {
      out.push_back(char(0xC0 | (c >> 6)));
      out.push_back(char(0x80 | (c & 0x3F)));
    }
  }
  return out;
}

std::string printable(std::string_view text, std::size_t max_length) {
  static const char* hex = "0123456789abcdef";
  std::string out;
  for (std::size_t i = 0; i < text.size() && i < max_length; ++i) {
    const auto c = std::uint8_t(text[i]);
    if (c < 0x20 || c == 0x7F) {
      out += {'\\', 'x', hex[c >> 4], hex[c & 15]};
    } else {
      out.push_back(char(c));
    }
  }
  if (text.size() > max_length) out += "...";
  return out;
}

namespace {

json parse_or_discard(const std::string& text) {
  if (text.empty()) return json(json::value_t::discarded);
  return json::parse(text, nullptr, /*allow_exceptions=*/false);
}

// What tinygltf makes of one extension object (an empty object stays an empty object).
tinygltf::Value extension_value(const json& j) {
  auto v = json_to_value(j);
  if (v.Type() == tinygltf::NULL_TYPE) return tinygltf::Value(tinygltf::Value::Object{});
  return v;
}

}  // namespace

void put_extras_and_extensions(json& out, const tinygltf::Value& extras,
                               const std::string& extras_json,
                               const tinygltf::ExtensionMap& extensions,
                               const std::string& extensions_json) {
  if (!out.is_object()) out = json::object();
  out.erase("extras");
  const json original_extras = parse_or_discard(extras_json);
  if (!original_extras.is_discarded() && !original_extras.is_null() &&
      json_to_value(original_extras) == extras) {
    out["extras"] = original_extras;
  } else if (extras.Type() != tinygltf::NULL_TYPE) {
    out["extras"] = value_to_json(extras);
  }

  out.erase("extensions");
  if (extensions.empty()) return;
  const json original = parse_or_discard(extensions_json);
  json ext = json::object();
  for (const auto& [key, value] : extensions) {
    if (original.is_object() && original.contains(key) && original[key].is_object() &&
        extension_value(original[key]) == value) {
      ext[key] = original[key];
    } else {
      json v = value_to_json(value);
      ext[key] = v.is_null() ? json::object() : std::move(v);
    }
  }
  out["extensions"] = std::move(ext);
}

}  // namespace curvify::io
