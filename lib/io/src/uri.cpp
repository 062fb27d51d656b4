// URIs in glTF files: data: URIs (RFC 2397) and relative references (RFC 3986), resolved
// inside the asset's own folder only, so that a file cannot make us read /etc/passwd or
// ../../secrets by naming them.
#include <algorithm>
#include <array>
#include <cctype>
#include <cstring>

#include "io_internal.h"

namespace curvify::io {

namespace fs = std::filesystem;

namespace {

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

std::string percent_decode(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%' && i + 2 < s.size()) {
      const int hi = hex_value(s[i + 1]), lo = hex_value(s[i + 2]);
      if (hi >= 0 && lo >= 0) {
        out.push_back(char(hi * 16 + lo));
        i += 2;
        continue;
      }
    }
    out.push_back(s[i]);
  }
  return out;
}

constexpr std::array<std::int8_t, 256> make_base64_table() {
  std::array<std::int8_t, 256> t{};
  for (auto& v : t) v = -1;
  const char* alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  for (int i = 0; i < 64; ++i) t[std::uint8_t(alphabet[i])] = std::int8_t(i);
  t[std::uint8_t('-')] = 62;  // base64url, seen in the wild
  t[std::uint8_t('_')] = 63;
  return t;
}
constexpr auto kBase64 = make_base64_table();

std::vector<std::uint8_t> base64_decode(std::string_view s, const std::string& where) {
  std::vector<std::uint8_t> out;
  out.reserve(s.size() / 4 * 3 + 3);
  std::uint32_t acc = 0;
  int bits = 0;
  std::size_t padding = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto c = std::uint8_t(s[i]);
    if (c == '=') {
      ++padding;
      continue;
    }
    if (c == ' ' || c == '\n' || c == '\r' || c == '\t') continue;
    const int v = kBase64[c];
    if (v < 0 || padding > 0)
      throw Error(where + ": data URI has an invalid base64 character at offset " +
                  std::to_string(i));
    acc = (acc << 6) | std::uint32_t(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(std::uint8_t(acc >> bits));
    }
  }
  return out;
}

// The scheme of an absolute URI ("http" for "http://x"), or "" for a relative reference.
std::string_view uri_scheme(std::string_view uri) {
  if (uri.empty() || !std::isalpha(static_cast<unsigned char>(uri[0]))) return {};
  for (std::size_t i = 1; i < uri.size(); ++i) {
    const char c = uri[i];
    if (c == ':') return uri.substr(0, i);
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '+' && c != '-' && c != '.') return {};
  }
  return {};
}

bool is_inside(const fs::path& path, const fs::path& folder) {
  auto p = path.begin();
  for (auto f = folder.begin(); f != folder.end(); ++f, ++p) {
    if (f->empty()) continue;  // a trailing separator
    if (p == path.end() || *p != *f) return false;
  }
  return true;
}

}  // namespace

bool is_data_uri(std::string_view uri) {
  return uri.size() >= 5 && uri.substr(0, 5) == "data:";
}

std::vector<std::uint8_t> decode_data_uri(std::string_view uri, std::string& mime_type,
                                          const std::string& where) {
  const auto comma = uri.find(',');
  if (!is_data_uri(uri) || comma == std::string_view::npos)
    throw Error(where + ": malformed data URI (no ',' after the media type)");
  std::string_view header = uri.substr(5, comma - 5);
  const std::string_view payload = uri.substr(comma + 1);
  bool base64 = false;
  if (header.size() >= 7 && header.substr(header.size() - 7) == ";base64") {
    base64 = true;
    header.remove_suffix(7);
  }
  mime_type = std::string(header.substr(0, header.find(';')));
  if (base64) return base64_decode(payload, where);
  const std::string text = percent_decode(payload);
  return {text.begin(), text.end()};
}

fs::path resolve_uri(std::string_view uri, const fs::path& folder, bool allow_external,
                     const std::string& where) {
  const std::string quoted = "uri '" + printable(uri) + "'";
  const std::string unless = " (refused; external URIs must be allowed explicitly)";
  if (uri.empty()) throw Error(where + ": empty uri");
  std::string path_text;
  const bool windows_drive = uri.size() >= 3 && std::isalpha(static_cast<unsigned char>(uri[0])) &&
                             uri[1] == ':' && (uri[2] == '/' || uri[2] == '\\');
  const std::string_view scheme = windows_drive ? std::string_view{} : uri_scheme(uri);
  if (!scheme.empty()) {
    std::string lower(scheme);
    for (auto& c : lower) c = char(std::tolower(static_cast<unsigned char>(c)));
    if (lower != "file")
      throw Error(where + ": " + quoted + " has scheme '" + lower +
                  ":', which is not read (only data: URIs and relative paths)");
    if (!allow_external) throw Error(where + ": " + quoted + " is a file: URI" + unless);
    std::string_view rest = uri.substr(scheme.size() + 1);
    if (rest.substr(0, 2) == "//") {
      rest.remove_prefix(2);
      const auto slash = rest.find('/');
      const std::string_view host = rest.substr(0, slash);
      if (!host.empty() && host != "localhost")
        throw Error(where + ": " + quoted + " names host '" + printable(host) + "', not read");
      rest = slash == std::string_view::npos ? std::string_view{} : rest.substr(slash);
    }
    return fs::path(percent_decode(rest));
  }
  path_text = percent_decode(uri);
  for (auto& c : path_text)
    if (c == '\\') c = '/';
  if (path_text.find('\0') != std::string::npos)
    throw Error(where + ": " + quoted + " contains a NUL character");
  const fs::path relative(path_text);
  if (windows_drive || relative.is_absolute()) {
    if (!allow_external) throw Error(where + ": " + quoted + " is an absolute path" + unless);
    return relative;
  }
  // Lexical check first: `a/../b` stays inside, `../b` does not.
  int depth = 0;
  for (const auto& part : relative) {
    if (part == "..") {
      if (--depth < 0 && !allow_external)
        throw Error(where + ": " + quoted + " leaves the asset's folder" + unless);
    } else if (part != "." && !part.empty()) {
      ++depth;
    }
  }
  const fs::path resolved = (folder.empty() ? fs::path(".") : folder) / relative;
  if (!allow_external) {
    // And through symbolic links: the real file must lie in the real folder.
    std::error_code ec1, ec2;
    const fs::path real = fs::canonical(resolved, ec1);
    const fs::path real_folder = fs::canonical(folder.empty() ? fs::path(".") : folder, ec2);
    if (!ec1 && !ec2 && !is_inside(real, real_folder))
      throw Error(where + ": " + quoted + " resolves to " + printable(real.string(), 400) +
                  ", outside the asset's folder" + unless);
  }
  return resolved;
}

std::string encode_uri_file_name(std::string_view name) {
  static const char* hex = "0123456789ABCDEF";
  // UTF-8 stays as it is; a name that is not UTF-8 (a Latin-1 file name) is percent-encoded
  // byte by byte, which the JSON can hold and the reader decodes back to the same bytes.
  const bool utf8 = to_utf8(name) == name;
  std::string out;
  for (const char ch : name) {
    const auto c = static_cast<unsigned char>(ch);
    if (std::isalnum(c) || c == '-' || c == '.' || c == '_' || c == '~' || (c >= 0x80 && utf8)) {
      out.push_back(ch);
    } else {
      out.push_back('%');
      out.push_back(hex[c >> 4]);
      out.push_back(hex[c & 15]);
    }
  }
  return out;
}

std::string sniff_image_mime_type(std::span<const std::uint8_t> b) {
  auto starts = [&](std::initializer_list<std::uint8_t> magic, std::size_t at = 0) {
    if (b.size() < at + magic.size()) return false;
    return std::equal(magic.begin(), magic.end(), b.begin() + std::ptrdiff_t(at));
  };
  if (starts({0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A})) return "image/png";
  if (starts({0xFF, 0xD8, 0xFF})) return "image/jpeg";
  if (starts({'R', 'I', 'F', 'F'}) && starts({'W', 'E', 'B', 'P'}, 8)) return "image/webp";
  if (starts({0xAB, 'K', 'T', 'X', ' ', '2', '0', 0xBB})) return "image/ktx2";
  if (starts({'G', 'I', 'F', '8'})) return "image/gif";
  if (starts({'B', 'M'})) return "image/bmp";
  if (starts({'D', 'D', 'S', ' '})) return "image/vnd-ms.dds";
  return {};
}

std::string extension_for_mime_type(std::string_view mime) {
  if (mime == "image/png") return "png";
  if (mime == "image/jpeg") return "jpg";
  if (mime == "image/webp") return "webp";
  if (mime == "image/ktx2") return "ktx2";
  if (mime == "image/gif") return "gif";
  if (mime == "image/bmp") return "bmp";
  if (mime == "image/vnd-ms.dds") return "dds";
  return "bin";
}

}  // namespace curvify::io
